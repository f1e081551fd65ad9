#include "backend/output/output_options_yaml.h"

#include "frontend/io/input_error.h"

#include <cmath>
#include <set>
#include <stdexcept>
#include <type_traits>

namespace stripeslam {
namespace {

int LineOf(const YAML::Node& node) { return node.Mark().line + 1; }

void CheckKeys(const YAML::Node& node,
               const std::set<std::string>& known,
               const std::string& prefix,
               const std::string& source) {
  if (!node.IsMap()) {
    throw InputError(source,
                     LineOf(node),
                     "'" + prefix + "' must be a mapping of option: value");
  }
  for (const auto& item : node) {
    const std::string key = item.first.Scalar();
    if (!known.count(key)) {
      throw InputError(source,
                       LineOf(item.first),
                       "unknown option '" + prefix + "." + key +
                           "' (see stripeslam config --defaults)");
    }
  }
}

// node[key] read as T when present; wrong types and non-finite numbers
// are InputErrors.
template <typename T>
void Read(const YAML::Node& node,
          const char* key,
          const std::string& prefix,
          const std::string& source,
          T* value) {
  const YAML::Node item = node[key];
  if (!item) return;
  bool ok = item.IsScalar();
  T parsed{};
  if (ok) {
    try {
      parsed = item.as<T>();
    } catch (const YAML::Exception&) {
      ok = false;
    }
  }
  if constexpr (std::is_floating_point_v<T>) ok = ok && std::isfinite(parsed);
  if (!ok) {
    throw InputError(source,
                     LineOf(item),
                     "option '" + prefix + "." + key +
                         "' has the wrong type or is not finite");
  }
  *value = parsed;
}

}  // namespace

OutputOptions LoadOutputOptions(const YAML::Node& output,
                                const std::string& source) {
  OutputOptions options;
  if (!output || output.IsNull()) return options;
  CheckKeys(output,
            {"resolution_meters",
             "max_range_meters",
             "formats",
             "write_saved_state",
             "png_min_size_pixels",
             "grid"},
            "output",
            source);
  Read(output,
       "resolution_meters",
       "output",
       source,
       &options.resolution_meters);
  Read(output, "max_range_meters", "output", source, &options.max_range_meters);
  Read(output, "formats", "output", source, &options.formats);
  Read(output,
       "write_saved_state",
       "output",
       source,
       &options.write_saved_state);
  Read(output,
       "png_min_size_pixels",
       "output",
       source,
       &options.png_min_size_pixels);
  if (const YAML::Node grid = output["grid"]; grid && !grid.IsNull()) {
    CheckKeys(grid,
              {"hit_probability",
               "miss_probability",
               "min_probability",
               "max_probability",
               "growth_margin_meters",
               "max_cells"},
              "output.grid",
              source);
    OccupancyGridOptions& g = options.grid;
    const std::string prefix = "output.grid";
    Read(grid, "hit_probability", prefix, source, &g.hit_probability);
    Read(grid, "miss_probability", prefix, source, &g.miss_probability);
    Read(grid, "min_probability", prefix, source, &g.min_probability);
    Read(grid, "max_probability", prefix, source, &g.max_probability);
    Read(grid, "growth_margin_meters", prefix, source, &g.growth_margin_meters);
    Read(grid, "max_cells", prefix, source, &g.max_cells);
  }
  if (options.png_min_size_pixels < 1) {
    throw InputError(source,
                     LineOf(output["png_min_size_pixels"]),
                     "output.png_min_size_pixels must be >= 1");
  }
  try {
    options.Check();
  } catch (const std::invalid_argument& error) {
    throw InputError(
        source, LineOf(output), std::string("output: ") + error.what());
  }
  return options;
}

}  // namespace stripeslam
