#include "calibration/disparity_table.h"

#include "frontend/io/input_error.h"

#include <yaml-cpp/yaml.h>

#include <cmath>
#include <cstdio>
#include <sstream>

namespace stripeslam {

double DisparityCurve::DisparityAt(double range_m) const {
  return a_px + b_px_m / (range_m + c_m);
}

std::optional<double> DisparityCurve::RangeAt(double disparity_px) const {
  const double offset = disparity_px - a_px;
  if (offset == 0 || b_px_m / offset <= 0) return std::nullopt;
  const double range = b_px_m / offset - c_m;
  if (!std::isfinite(range) || range <= 0) return std::nullopt;
  return range;
}

double DisparityCurve::RangePerPixelAt(double range_m) const {
  // d disparity / d range = -b / (r + c)^2.
  const double depth = range_m + c_m;
  return depth * depth / std::abs(b_px_m);
}

namespace {

double ReadNumber(const YAML::Node& parent,
                  const char* key,
                  const std::string& path) {
  const YAML::Node node = parent[key];
  if (!node) {
    throw InputError(
        path, parent.Mark().line + 1, std::string("missing key '") + key + "'");
  }
  try {
    const double value = node.as<double>();
    if (std::isfinite(value)) return value;
  } catch (const YAML::Exception&) {
  }
  throw InputError(path,
                   node.Mark().line + 1,
                   std::string("'") + key + "' must be a finite number");
}

std::string Num(double value) {
  char buffer[64];
  std::snprintf(buffer, sizeof(buffer), "%.9g", value);
  return buffer;
}

}  // namespace

DisparityCurve ReadDisparityTable(const std::string& path) {
  YAML::Node root;
  try {
    root = YAML::LoadFile(path);
  } catch (const YAML::BadFile&) {
    throw InputError(path, 0, "cannot open the disparity table");
  } catch (const YAML::Exception& e) {
    throw InputError(path, e.mark.line + 1, "not valid YAML: " + e.msg);
  }
  if (!root.IsMap()) throw InputError(path, 0, "expected a YAML mapping");
  if (root["format"] &&
      root["format"].as<std::string>("") != "stripe-disparity/1") {
    throw InputError(path,
                     root["format"].Mark().line + 1,
                     "format must be stripe-disparity/1");
  }
  const YAML::Node model = root["model"];
  if (!model || !model.IsMap()) {
    throw InputError(path, 0, "missing mapping 'model' (a_px, b_px_m, c_m)");
  }
  if (model["type"] && model["type"].as<std::string>("") != "inverse_range") {
    throw InputError(path,
                     model["type"].Mark().line + 1,
                     "model.type must be inverse_range");
  }
  DisparityCurve curve;
  curve.a_px = ReadNumber(model, "a_px", path);
  curve.b_px_m = ReadNumber(model, "b_px_m", path);
  curve.c_m = ReadNumber(model, "c_m", path);
  if (curve.b_px_m == 0) {
    throw InputError(path, model.Mark().line + 1, "b_px_m must not be 0");
  }
  if (const YAML::Node valid = root["valid_range_m"]) {
    if (!valid.IsSequence() || valid.size() != 2) {
      throw InputError(
          path, valid.Mark().line + 1, "valid_range_m must be [min, max]");
    }
    curve.min_range_m = valid[0].as<double>();
    curve.max_range_m = valid[1].as<double>();
  }
  if (root["disparity_std_px"]) {
    curve.disparity_std_px = ReadNumber(root, "disparity_std_px", path);
  }
  if (const YAML::Node lookup = root["lookup"]) {
    for (const YAML::Node& entry : lookup) {
      if (!entry.IsSequence() || entry.size() != 2) {
        throw InputError(
            path, entry.Mark().line + 1, "lookup entries are [pixel, range_m]");
      }
      curve.lookup.emplace_back(entry[0].as<double>(), entry[1].as<double>());
    }
  }
  return curve;
}

std::string FormatDisparityTable(const DisparityCurve& curve,
                                 const std::string& source) {
  std::ostringstream out;
  out << "# Stripe disparity curve, fitted by `stripeslam calibrate table`\n"
      << "# from " << source << " (schema: docs/calibration.md).\n"
      << "# disparity_px = a_px + b_px_m / (range_m + c_m)\n"
      << "format: stripe-disparity/1\n"
      << "model:\n"
      << "  type: inverse_range\n"
      << "  a_px: " << Num(curve.a_px) << "\n"
      << "  b_px_m: " << Num(curve.b_px_m) << "\n"
      << "  c_m: " << Num(curve.c_m) << "\n"
      << "valid_range_m: [" << Num(curve.min_range_m) << ", "
      << Num(curve.max_range_m) << "]\n"
      << "disparity_std_px: " << Num(curve.disparity_std_px) << "\n";
  if (!curve.lookup.empty()) {
    out << "# The thesis's method, for comparison: whole pixel -> range.\n"
        << "lookup:\n";
    for (const auto& [pixel, range] : curve.lookup) {
      out << "  - [" << Num(pixel) << ", " << Num(range) << "]\n";
    }
  }
  return out.str();
}

}  // namespace stripeslam
