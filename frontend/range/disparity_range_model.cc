#include "frontend/range/disparity_range_model.h"

#include "frontend/io/input_error.h"
#include "frontend/range/horizon.h"

#include <Eigen/Dense>
#include <yaml-cpp/yaml.h>

#include <cmath>
#include <filesystem>
#include <limits>
#include <utility>

namespace stripeslam {

double DisparityRangeCurve::DisparityAt(double range_m) const {
  return a_px + b_px_m / (range_m + c_m);
}

double DisparityRangeCurve::Slope(double range_m) const {
  const double depth = range_m + c_m;
  return -b_px_m / (depth * depth);
}

bool DisparityRangeCurve::RangeOf(double disparity_px, double* range_m) const {
  const double offset = disparity_px - a_px;
  if (!std::isfinite(disparity_px) || std::abs(offset) < 1e-12) return false;
  const double range = b_px_m / offset - c_m;
  if (!(range + c_m > 0) || range < min_range_m || range > max_range_m) {
    return false;
  }
  *range_m = range;
  return true;
}

namespace {

// Best (a, b) for a fixed c, and the residual sum of squares.
double FitLinearPart(const std::vector<Eigen::Vector2d>& samples,
                     double c_m,
                     DisparityRangeCurve* curve) {
  Eigen::MatrixXd a(samples.size(), 2);
  Eigen::VectorXd b(samples.size());
  for (size_t i = 0; i < samples.size(); ++i) {
    a.row(i) << 1.0, 1.0 / (samples[i].x() + c_m);
    b(i) = samples[i].y();
  }
  const Eigen::Vector2d x = a.colPivHouseholderQr().solve(b);
  curve->a_px = x(0);
  curve->b_px_m = x(1);
  curve->c_m = c_m;
  return (a * x - b).squaredNorm();
}

}  // namespace

DisparityRangeCurve FitDisparityRangeCurve(
    const std::vector<Eigen::Vector2d>& samples) {
  DisparityRangeCurve curve;
  if (samples.size() < 3) return curve;
  curve.min_range_m = samples.front().x();
  curve.max_range_m = samples.front().x();
  for (const Eigen::Vector2d& sample : samples) {
    curve.min_range_m = std::min(curve.min_range_m, sample.x());
    curve.max_range_m = std::max(curve.max_range_m, sample.x());
  }
  // c from a coarse scan, then golden-section refinement; keep r + c > 0.
  const double low_limit = -0.95 * curve.min_range_m;
  double best_c = 0, best_cost = std::numeric_limits<double>::infinity();
  for (int i = 0; i <= 200; ++i) {
    const double c = low_limit + (2.0 - low_limit) * i / 200.0;
    DisparityRangeCurve trial;
    const double cost = FitLinearPart(samples, c, &trial);
    if (cost < best_cost) {
      best_cost = cost;
      best_c = c;
    }
  }
  const double step = (2.0 - low_limit) / 200.0;
  double lo = std::max(low_limit, best_c - step), hi = best_c + step;
  const double ratio = 0.5 * (std::sqrt(5.0) - 1.0);
  for (int i = 0; i < 60; ++i) {
    const double c1 = hi - ratio * (hi - lo), c2 = lo + ratio * (hi - lo);
    DisparityRangeCurve t1, t2;
    if (FitLinearPart(samples, c1, &t1) < FitLinearPart(samples, c2, &t2)) {
      hi = c2;
    } else {
      lo = c1;
    }
  }
  const double cost = FitLinearPart(samples, 0.5 * (lo + hi), &curve);
  curve.sigma_px =
      std::max(0.3, std::sqrt(cost / std::max<double>(1, samples.size() - 3)));
  return curve;
}

DisparityRangeCurve ThesisDisparityCurve() {
  // Appendix C means: range [m], pixels below the estimated horizon.
  static const double kTable[][2] = {
      {0.2500, 0.500},  {0.2600, 2.500},  {0.2700, 4.250},  {0.2800, 6.250},
      {0.2900, 9.000},  {0.3048, 10.125}, {0.3148, 11.250}, {0.3248, 13.625},
      {0.3348, 14.750}, {0.3448, 15.875}, {0.3548, 17.125}, {0.3648, 17.000},
      {0.3748, 18.375}, {0.3848, 19.250}, {0.3948, 19.750}, {0.4048, 20.500},
      {0.4148, 21.375}, {0.4248, 21.875}, {0.4348, 21.875}, {0.4448, 22.500},
      {0.4548, 22.625}, {0.4648, 22.000}, {0.4748, 23.000}, {0.4848, 23.375},
      {0.4948, 24.000}, {0.5048, 23.875}, {0.5148, 24.625}, {0.5248, 24.750},
      {0.5348, 24.625}, {0.5448, 24.750}, {0.5548, 25.250}, {0.5648, 25.250},
      {0.5748, 25.500}, {0.5848, 26.125}, {0.5948, 26.250}, {0.6096, 26.375}};
  std::vector<Eigen::Vector2d> samples;
  for (const auto& row : kTable) samples.emplace_back(row[0], row[1]);
  DisparityRangeCurve curve = FitDisparityRangeCurve(samples);
  curve.reference_fy_px = 200.333;
  return curve;
}

DisparityRangeModel::DisparityRangeModel(PinholeCamera camera,
                                         KinematicChain chain,
                                         DisparityRangeCurve curve,
                                         RangeModelOptions options)
    : camera_(std::move(camera)),
      chain_(std::move(chain)),
      curve_(curve),
      options_(options) {}

DisparityRangeCurve DisparityRangeModel::CurveFromYaml(
    const std::string& path) {
  if (!std::filesystem::exists(path)) {
    throw InputError(path, 0, "disparity table file is missing");
  }
  YAML::Node root;
  try {
    root = YAML::LoadFile(path);
  } catch (const YAML::Exception& e) {
    throw InputError(path, e.mark.line + 1, "YAML error: " + e.msg);
  }
  if (!root.IsMap()) throw InputError(path, 1, "expected a YAML mapping");
  const auto number = [&](const YAML::Node& parent, const char* key) {
    const YAML::Node node = parent[key];
    if (!node) {
      throw InputError(path,
                       parent.Mark().line + 1,
                       std::string("missing key '") + key + "'");
    }
    double value = 0;
    try {
      value = node.as<double>();
    } catch (const YAML::Exception&) {
      value = std::numeric_limits<double>::quiet_NaN();
    }
    if (!std::isfinite(value)) {
      throw InputError(path,
                       node.Mark().line + 1,
                       std::string("'") + key + "' must be a finite number");
    }
    return value;
  };
  const YAML::Node model = root["model"];
  if (!model || !model.IsMap()) {
    throw InputError(path,
                     1,
                     "expected 'model: {type: inverse_range, a_px, b_px_m, "
                     "c_m}' (stripe-disparity/1; `stripeslam calibrate "
                     "table` writes it)");
  }
  DisparityRangeCurve curve;
  curve.a_px = number(model, "a_px");
  curve.b_px_m = number(model, "b_px_m");
  curve.c_m = number(model, "c_m");
  if (curve.b_px_m == 0) {
    throw InputError(path, model.Mark().line + 1, "b_px_m must not be 0");
  }
  curve.min_range_m = 0;
  curve.max_range_m = std::numeric_limits<double>::infinity();
  if (const YAML::Node valid = root["valid_range_m"]) {
    std::vector<double> range;
    try {
      range = valid.as<std::vector<double>>();
    } catch (const YAML::Exception&) {
    }
    if (range.size() != 2 || !(range[0] >= 0) || !(range[1] > range[0])) {
      throw InputError(path,
                       valid.Mark().line + 1,
                       "valid_range_m must be [min, max] metres, min < max");
    }
    curve.min_range_m = range[0];
    curve.max_range_m = range[1];
  }
  if (root["disparity_std_px"]) {
    curve.sigma_px = std::max(0.05, number(root, "disparity_std_px"));
  }
  if (root["reference_fy_px"]) {
    curve.reference_fy_px = number(root, "reference_fy_px");
  }
  return curve;
}

DisparityRangeModel DisparityRangeModel::FromYaml(const std::string& path,
                                                  PinholeCamera camera,
                                                  KinematicChain chain,
                                                  RangeModelOptions options) {
  return DisparityRangeModel(
      std::move(camera), std::move(chain), CurveFromYaml(path), options);
}

bool DisparityRangeModel::Measure(const std::vector<double>& joints,
                                  const BodyAttitude<double>& reported_ground,
                                  const Eigen::Vector2d& pixel,
                                  RangeMeasurement* measurement) const {
  const auto ray = camera_.PixelRay(pixel);
  if (!ray) return false;
  const Rigid3d base_from_camera =
      BaseFromBody(reported_ground) * chain_.BodyFromCamera(joints);
  const Eigen::Vector3d up_in_cam =
      base_from_camera.rotation.transpose() * Eigen::Vector3d::UnitZ();
  const double in_plane = std::hypot(up_in_cam.x(), up_in_cam.y());
  if (in_plane < 1e-6) return false;
  // De-rotated distance below the horizon: along the horizon's normal, so a
  // rolled head gives the same disparity as a level one.
  const Eigen::Vector3d normalized = *ray / ray->z();
  const double scale =
      curve_.reference_fy_px > 0 ? curve_.reference_fy_px / camera_.fy : 1.0;
  const double disparity =
      -camera_.fy * up_in_cam.dot(normalized) / in_plane * scale;
  double range_m = 0;
  if (!curve_.RangeOf(disparity, &range_m)) return false;

  // The wall point on the ray's vertical plane whose horizontal distance
  // from the base origin is the range: |o + t a| = r, t > 0.
  const Eigen::Vector3d direction = base_from_camera.rotation * *ray;
  const double horizontal = direction.head<2>().norm();
  if (horizontal < 1e-9) return false;
  const Eigen::Vector2d azimuth = direction.head<2>() / horizontal;
  const Eigen::Vector2d across(-azimuth.y(), azimuth.x());
  const Eigen::Vector3d& origin = base_from_camera.translation;
  const double along = origin.head<2>().dot(azimuth);
  const double discriminant =
      along * along - origin.head<2>().squaredNorm() + range_m * range_m;
  if (discriminant < 0) return false;
  const double t = -along + std::sqrt(discriminant);
  if (!(t > 0)) return false;
  measurement->ray_in_cam = *ray;
  measurement->xy_in_base = origin.head<2>() + t * azimuth;
  measurement->z_in_base = origin.z() + t * direction.z() / horizontal;
  const double sigma_d =
      std::hypot(options_.sigma_v_px * scale, curve_.sigma_px);
  const double sigma_range = sigma_d / std::abs(curve_.Slope(range_m));
  const double sigma_across = options_.sigma_u_px * t / camera_.fx;
  measurement->covariance =
      sigma_range * sigma_range * azimuth * azimuth.transpose() +
      sigma_across * sigma_across * across * across.transpose() +
      Eigen::Matrix2d::Identity() * options_.sigma_floor_m *
          options_.sigma_floor_m;
  measurement->floor_hit =
      std::abs(measurement->z_in_base) < options_.floor_hit_max_height_m;
  return true;
}

}  // namespace stripeslam
