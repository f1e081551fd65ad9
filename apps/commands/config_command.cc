// stripeslam config: prints every option of every component with its
// default as one YAML document (--defaults), and validates a config file
// against it (--check FILE): the defaults document is the schema, so an
// option that is not listed there is a typo and an error.
#include "apps/command_registry.h"
#include "backend/laser_slam/laser_slam_options.h"
#include "backend/output/output_writer.h"
#include "backend/stripe_slam/stripe_slam_options.h"
#include "frontend/io/input_error.h"

#include <yaml-cpp/yaml.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <memory>
#include <sstream>
#include <stdexcept>
#include <string>
#include <type_traits>

namespace stripeslam {
namespace {

// The shortest decimal that reads back as the same double.
std::string ShortestDecimal(double value) {
  for (int precision = 6; precision <= 17; ++precision) {
    std::ostringstream out;
    out.precision(precision);
    out << value;
    if (std::strtod(out.str().c_str(), nullptr) == value) return out.str();
  }
  return std::to_string(value);
}

// One "key: value" line of a YAML mapping at `indent` spaces.
class YamlLines {
 public:
  explicit YamlLines(int indent) : indent_(indent) {}
  template <typename T>
  void Add(const std::string& key, const T& value) {
    std::string text;
    if constexpr (std::is_same_v<T, bool>) {
      text = value ? "true" : "false";
    } else if constexpr (std::is_same_v<T, std::string>) {
      text = "\"" + value + "\"";
    } else if constexpr (std::is_floating_point_v<T>) {
      text = ShortestDecimal(value);
    } else {
      text = std::to_string(value);
    }
    out_ += std::string(indent_, ' ') + key + ": " + text + "\n";
  }
  void Section(const std::string& key) {
    out_ += std::string(indent_, ' ') + key + ":\n";
  }
  void Indent(int delta) { indent_ += delta; }
  const std::string& text() const { return out_; }

 private:
  int indent_;
  std::string out_;
};

// The keys LoadLaserSlamOptions reads, with the struct's defaults. The
// reader has no listing of its own; keep this in step with it.
std::string LaserSlamDefaultsYaml() {
  const LaserSlamOptions o;
  YamlLines y(0);
  y.Section("laser_slam");
  y.Indent(2);
  y.Add("min_range_meters", o.min_range_meters);
  y.Add("max_usable_range_meters", o.max_usable_range_meters);
  y.Add("free_ray_range_meters", o.free_ray_range_meters);
  y.Add("voxel_filter_meters", o.voxel_filter_meters);
  y.Add("keyframe_distance_meters", o.keyframe_distance_meters);
  y.Add("keyframe_rotation_radians", o.keyframe_rotation_radians);
  y.Add("local_map_keyframes", o.local_map_keyframes);
  y.Section("grid");
  y.Indent(2);
  y.Add("resolution_meters", o.grid.resolution_meters);
  y.Add("sigma_meters", o.grid.sigma_meters);
  y.Add("padding_meters", o.grid.padding_meters);
  y.Indent(-2);
  y.Section("sequential");
  y.Indent(2);
  y.Add("min_score", o.sequential.min_score);
  y.Add("linear_window_meters", o.sequential.correlative.linear_window_meters);
  y.Add("angular_window_radians",
        o.sequential.correlative.angular_window_radians);
  y.Add("max_angular_step_radians",
        o.sequential.correlative.max_angular_step_radians);
  y.Add("translation_weight", o.sequential.ceres.translation_weight);
  y.Add("rotation_weight", o.sequential.ceres.rotation_weight);
  y.Add("max_iterations", o.sequential.ceres.max_iterations);
  y.Add("residual_sigma", o.sequential.ceres.residual_sigma);
  y.Add("min_sigma_meters", o.sequential.ceres.min_sigma_meters);
  y.Add("min_sigma_radians", o.sequential.ceres.min_sigma_radians);
  y.Indent(-2);
  y.Add("odometry_sigma_meters", o.odometry_sigma_meters);
  y.Add("odometry_sigma_per_meter", o.odometry_sigma_per_meter);
  y.Add("odometry_sigma_radians", o.odometry_sigma_radians);
  y.Add("odometry_sigma_radians_per_radian",
        o.odometry_sigma_radians_per_radian);
  y.Add("loop_closure", o.loop_closure);
  y.Add("loop_closure_every_n_keyframes", o.loop_closure_every_n_keyframes);
  y.Add("submap_stride", o.submap_stride);
  y.Add("submap_half_keyframes", o.submap_half_keyframes);
  y.Add("loop_min_keyframe_gap", o.loop_min_keyframe_gap);
  y.Add("loop_min_travel_gap_meters", o.loop_min_travel_gap_meters);
  y.Add("loop_search_radius_meters", o.loop_search_radius_meters);
  y.Add("loop_drift_per_meter", o.loop_drift_per_meter);
  y.Add("loop_max_search_radius_meters", o.loop_max_search_radius_meters);
  y.Add("loop_angular_window_radians", o.loop_angular_window_radians);
  y.Add("loop_max_candidates", o.loop_max_candidates);
  y.Add("loop_min_score", o.loop_min_score);
  y.Add("loop_consistency_keyframes", o.loop_consistency_keyframes);
  y.Add("loop_consistency_meters", o.loop_consistency_meters);
  y.Add("loop_consistency_radians", o.loop_consistency_radians);
  y.Add("loop_information_scale", o.loop_information_scale);
  y.Add("loop_loss_scale", o.loop_loss_scale);
  y.Add("rejection_chi2", o.rejection_chi2);
  y.Add("optimize_every_n_loop_closures", o.optimize_every_n_loop_closures);
  y.Add("max_iterations", o.max_iterations);
  y.Add("num_threads", o.num_threads);
  y.Add("refine_all_scans", o.refine_all_scans);
  return y.text();
}

// OutputOptions (backend/output/output_writer.h) with its grid model.
std::string OutputDefaultsYaml() {
  const OutputOptions o;
  YamlLines y(0);
  y.Section("output");
  y.Indent(2);
  y.Add("resolution_meters", o.resolution_meters);
  y.Add("max_range_meters", o.max_range_meters);
  y.Add("formats", o.formats);
  y.Add("write_saved_state", o.write_saved_state);
  y.Add("png_min_size_pixels", o.png_min_size_pixels);
  y.Section("grid");
  y.Indent(2);
  y.Add("hit_probability", o.grid.hit_probability);
  y.Add("miss_probability", o.grid.miss_probability);
  y.Add("min_probability", o.grid.min_probability);
  y.Add("max_probability", o.grid.max_probability);
  y.Add("growth_margin_meters", o.grid.growth_margin_meters);
  y.Add("max_cells", o.grid.max_cells);
  return y.text();
}

std::string DefaultsYaml() {
  return "# stripeslam options and their defaults (docs/config.md).\n"
         "# Pass a file with any subset of them: stripeslam --config FILE "
         "...\n" +
         StripeSmoothingDefaultsYaml() + LaserSlamDefaultsYaml() +
         OutputDefaultsYaml();
}

enum class ScalarKind { kBool, kInt, kDouble, kString };

// The type of a default from its YAML text: quoted is a string.
ScalarKind KindOf(const YAML::Node& scalar) {
  if (scalar.Tag() == "!") return ScalarKind::kString;
  const std::string text = scalar.Scalar();
  if (text == "true" || text == "false") return ScalarKind::kBool;
  char* end = nullptr;
  std::strtoll(text.c_str(), &end, 10);
  if (!text.empty() && *end == '\0') return ScalarKind::kInt;
  std::strtod(text.c_str(), &end);
  if (!text.empty() && *end == '\0') return ScalarKind::kDouble;
  return ScalarKind::kString;
}

// Whether `value` can be read as the type of `schema`'s default.
bool SameKind(const YAML::Node& schema, const YAML::Node& value) {
  if (!value.IsScalar()) return false;
  YAML::Node copy = value;
  try {
    switch (KindOf(schema)) {
      case ScalarKind::kBool:
        copy.as<bool>();
        return true;
      case ScalarKind::kInt:
        copy.as<long long>();
        return true;
      case ScalarKind::kDouble:
        return std::isfinite(copy.as<double>());
      case ScalarKind::kString:
        return true;
    }
  } catch (const YAML::Exception&) {
  }
  return false;
}

// Every key of `config` must be in `schema`, with a value of the same shape.
void CheckAgainstSchema(const YAML::Node& schema,
                        const YAML::Node& config,
                        const std::string& prefix,
                        const std::string& path) {
  for (const auto& item : config) {
    const std::string key = item.first.Scalar();
    const std::string name = prefix.empty() ? key : prefix + "." + key;
    const YAML::Node expected = schema[key];
    if (!expected) {
      throw InputError(
          path,
          item.first.Mark().line + 1,
          "unknown option '" + name + "' (see stripeslam config --defaults)");
    }
    if (expected.IsMap()) {
      if (item.second.IsNull()) continue;  // an empty section
      if (!item.second.IsMap()) {
        throw InputError(path,
                         item.second.Mark().line + 1,
                         "'" + name + "' must be a mapping of option: value");
      }
      CheckAgainstSchema(expected, item.second, name, path);
    } else if (!SameKind(expected, item.second)) {
      throw InputError(path,
                       item.second.Mark().line + 1,
                       "option '" + name +
                           "' has the wrong type or is not finite (default: " +
                           expected.Scalar() + ")");
    }
  }
}

// Parses and validates a config file; throws InputError naming it.
void CheckConfigFile(const std::string& path) {
  std::error_code error;
  if (!std::filesystem::is_regular_file(path, error)) {
    throw InputError(path,
                     0,
                     std::filesystem::exists(path, error)
                         ? "is not a regular file; pass a YAML config file"
                         : "does not exist; pass a YAML config file");
  }
  YAML::Node config;
  try {
    config = YAML::LoadFile(path);
  } catch (const YAML::BadFile&) {
    throw InputError(path, 0, "cannot be read (check its permissions)");
  } catch (const YAML::Exception& e) {
    throw InputError(path, e.mark.line + 1, "not valid YAML: " + e.msg);
  }
  if (config.IsNull()) return;  // an empty file keeps every default
  if (!config.IsMap()) {
    throw InputError(path,
                     config.Mark().line + 1,
                     "must be a mapping with sections stripe_slam, "
                     "laser_slam, output");
  }
  const YAML::Node schema = YAML::Load(DefaultsYaml());
  CheckAgainstSchema(schema, config, "", path);
  // The components' own checks of ranges and choices.
  LoadStripeSmoothingOptions(config["stripe_slam"], path);
  if (config["laser_slam"]) LoadLaserSlamOptions(config, path);
  if (const YAML::Node output = config["output"]; output && output.IsMap()) {
    OutputOptions options;
    options.resolution_meters =
        output["resolution_meters"].as<double>(options.resolution_meters);
    options.max_range_meters =
        output["max_range_meters"].as<double>(options.max_range_meters);
    options.formats = output["formats"].as<std::string>(options.formats);
    if (const YAML::Node grid = output["grid"]; grid && grid.IsMap()) {
      OccupancyGridOptions& g = options.grid;
      g.hit_probability = grid["hit_probability"].as<double>(g.hit_probability);
      g.miss_probability =
          grid["miss_probability"].as<double>(g.miss_probability);
      g.min_probability = grid["min_probability"].as<double>(g.min_probability);
      g.max_probability = grid["max_probability"].as<double>(g.max_probability);
      g.growth_margin_meters =
          grid["growth_margin_meters"].as<double>(g.growth_margin_meters);
      g.max_cells = grid["max_cells"].as<int64_t>(g.max_cells);
    }
    try {
      options.Check();
      options.grid.resolution_meters = options.resolution_meters;
      options.grid.max_range_meters = options.max_range_meters;
      options.grid.Check();
    } catch (const std::invalid_argument& e) {
      throw InputError(
          path, output.Mark().line + 1, std::string("output: ") + e.what());
    }
  }
}

struct ConfigArgs {
  bool defaults = false;
  std::string check_file;
};

CommandRunner AddConfig(CLI::App* parent) {
  auto* sub = parent->add_subcommand(
      "config",
      "Print every option with its default as one YAML document, or check a "
      "config file (unknown keys and wrong types are errors with file:line).\n"
      "Examples: stripeslam config --defaults > my.yaml\n"
      "          stripeslam config --check my.yaml");
  auto args = std::make_shared<ConfigArgs>();
  auto* defaults = sub->add_flag(
      "--defaults", args->defaults, "Print every option and its default");
  auto* check = sub->add_option("--check",
                                args->check_file,
                                "Validate this config file (default: the "
                                "global --config FILE)");
  defaults->excludes(check);
  return [args]() {
    if (args->defaults) {
      std::printf("%s", DefaultsYaml().c_str());
      return int{kExitOk};
    }
    const std::string path =
        args->check_file.empty() ? Globals().config_file : args->check_file;
    if (path.empty()) {
      std::fprintf(stderr,
                   "stripeslam config: pass --defaults or --check FILE "
                   "(see stripeslam config --help)\n");
      return int{kExitUsage};
    }
    CheckConfigFile(path);
    if (!Globals().quiet) std::printf("%s: ok\n", path.c_str());
    return int{kExitOk};
  };
}

const CommandRegistration kRegistration("config", AddConfig);

}  // namespace
}  // namespace stripeslam
