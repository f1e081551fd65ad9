#include "frontend/odometry/walk_motion_model.h"

#include "frontend/io/input_error.h"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <utility>

namespace stripeslam {
namespace {

constexpr int64_t kMaxStepNs = 100000000;   // 0.1 s
constexpr double kCovarianceFloor = 1e-10;  // keeps it invertible at rest

}  // namespace

WalkMotionParameters ReadWalkMotionParameters(const std::string& path) {
  if (!std::filesystem::exists(path)) {
    throw InputError(path, 0, "motion model file is missing");
  }
  YAML::Node root;
  try {
    root = YAML::LoadFile(path);
  } catch (const YAML::Exception& e) {
    throw InputError(path, e.mark.line + 1, "YAML error: " + e.msg);
  }
  const YAML::Node model = root["motion_model"];
  if (!model || !model.IsMap()) {
    throw InputError(path,
                     1,
                     "expected a 'motion_model:' mapping (stripe-motion/1, "
                     "written by `stripeslam calibrate motion`)");
  }
  WalkMotionParameters p;
  const auto read = [&](const char* key, double* value, bool non_negative) {
    const YAML::Node node = model[key];
    if (!node) return;
    double parsed = 0;
    bool ok = true;
    try {
      parsed = node.as<double>();
    } catch (const YAML::Exception&) {
      ok = false;
    }
    if (!ok || !std::isfinite(parsed) || (non_negative && parsed < 0)) {
      throw InputError(path,
                       node.Mark().line + 1,
                       std::string("motion_model.") + key + " must be a " +
                           (non_negative ? "non-negative " : "") +
                           "finite number");
    }
    *value = parsed;
  };
  read("speed_scale", &p.speed_scale, true);
  read("drift_rad_per_m", &p.drift_rad_per_m, false);
  read("lateral_drift_m_per_m", &p.lateral_drift_m_per_m, false);
  read("sigma_along_m_per_sqrt_m", &p.sigma_along_m_per_sqrt_m, true);
  read("sigma_lateral_m_per_sqrt_m", &p.sigma_lateral_m_per_sqrt_m, true);
  read("sigma_theta_rad_per_sqrt_m", &p.sigma_theta_rad_per_sqrt_m, true);
  read("sigma_theta_per_rad_turn", &p.sigma_theta_per_rad_turn, true);
  return p;
}

WalkCommandMotionModel::WalkCommandMotionModel(TimeSeries commands,
                                               WalkMotionParameters parameters)
    : commands_(std::move(commands)), parameters_(parameters) {}

RelativeMotion WalkCommandMotionModel::MotionBetween(int64_t t0_ns,
                                                     int64_t t1_ns) const {
  if (t1_ns < t0_ns) return Invert(MotionBetween(t1_ns, t0_ns));
  RelativeMotion motion;
  // d pose / d epsilon for a turn-rate scale error omega (1 + epsilon).
  Eigen::Vector3d turn_jacobian = Eigen::Vector3d::Zero();
  const WalkMotionParameters& p = parameters_;
  int64_t t = t0_ns;
  while (t < t1_ns && !commands_.empty()) {
    // The command in force at t and when it ends.
    double v = 0, omega = 0;
    int64_t next = t1_ns;
    if (t < commands_.timestamps_ns.front()) {
      next = std::min(next, commands_.timestamps_ns.front());
    } else {
      const size_t row = commands_.IndexAtOrBefore(t);
      v = commands_.values(row, 0);
      omega = commands_.values(row, 1);
      if (row + 1 < commands_.size()) {
        next = std::min(next, commands_.timestamps_ns[row + 1]);
      }
    }
    next = std::min(next, t + kMaxStepNs);
    const double dt = (next - t) * 1e-9;
    const double speed = p.speed_scale * v;
    const double distance = std::abs(speed) * dt;
    const double commanded_turn = omega * dt;
    const auto step_pose = [&](double turn_scale) {
      return SE2d::Exp(Eigen::Vector3d(
          speed * dt,
          p.lateral_drift_m_per_m * distance,
          commanded_turn * turn_scale + p.drift_rad_per_m * distance));
    };
    RelativeMotion step;
    step.mean = step_pose(1.0);
    step.covariance.diagonal()
        << p.sigma_along_m_per_sqrt_m * p.sigma_along_m_per_sqrt_m * distance,
        p.sigma_lateral_m_per_sqrt_m * p.sigma_lateral_m_per_sqrt_m * distance,
        p.sigma_theta_rad_per_sqrt_m * p.sigma_theta_rad_per_sqrt_m * distance;
    // Carry the turn-scale sensitivity through the composition.
    const double c = std::cos(motion.mean.theta),
                 s = std::sin(motion.mean.theta);
    Eigen::Matrix3d j_first;
    j_first << 1, 0, -s * step.mean.x - c * step.mean.y,  //
        0, 1, c * step.mean.x - s * step.mean.y,          //
        0, 0, 1;
    Eigen::Matrix3d j_second;
    j_second << c, -s, 0, s, c, 0, 0, 0, 1;
    const double h = 1e-6;
    const SE2d plus = step_pose(1.0 + h), minus = step_pose(1.0 - h);
    const Eigen::Vector3d d_step((plus.x - minus.x) / (2 * h),
                                 (plus.y - minus.y) / (2 * h),
                                 commanded_turn);
    turn_jacobian = j_first * turn_jacobian + j_second * d_step;
    motion = Compose(motion, step);
    t = next;
  }
  const double s_turn = p.sigma_theta_per_rad_turn;
  motion.covariance +=
      s_turn * s_turn * turn_jacobian * turn_jacobian.transpose() +
      Eigen::Matrix3d::Identity() * kCovarianceFloor;
  return motion;
}

}  // namespace stripeslam
