#include "frontend/odometry/odometry_motion_model.h"

#include "frontend/io/input_error.h"
#include "frontend/io/recorded_run.h"
#include "frontend/odometry/walk_motion_model.h"

#include <cmath>
#include <utility>

namespace stripeslam {
namespace {

constexpr double kCovarianceFloor = 1e-10;

}  // namespace

IntegratedOdometryMotionModel::IntegratedOdometryMotionModel(
    TimeSeries odometry, OdometryNoise noise)
    : odometry_(std::move(odometry)), noise_(noise) {}

SE2d IntegratedOdometryMotionModel::PoseAt(int64_t t_ns) const {
  const Eigen::VectorXd pose = odometry_.At(t_ns);
  return SE2d(pose(0), pose(1), pose(2));  // theta kept unwrapped
}

RelativeMotion IntegratedOdometryMotionModel::Increment(
    const SE2d& from, const SE2d& to, const OdometryNoise& noise) {
  const SE2d delta = from.between(to);
  const double trans = std::hypot(delta.x, delta.y);
  const double turn = NormalizeAngle(to.theta - from.theta);
  const double rot1 = trans > 1e-6 ? std::atan2(delta.y, delta.x) : 0.0;
  const double rot2 = NormalizeAngle(turn - rot1);
  Eigen::Vector3d variance;
  variance << noise.alpha1 * rot1 * rot1 + noise.alpha2 * trans * trans,
      noise.alpha3 * trans * trans + noise.alpha4 * (rot1 * rot1 + rot2 * rot2),
      noise.alpha1 * rot2 * rot2 + noise.alpha2 * trans * trans;
  // (x, y, theta) = (trans cos rot1, trans sin rot1, rot1 + rot2).
  Eigen::Matrix3d jacobian;
  jacobian << -trans * std::sin(rot1), std::cos(rot1), 0,  //
      trans * std::cos(rot1), std::sin(rot1), 0,           //
      1, 0, 1;
  RelativeMotion motion;
  motion.mean = SE2d(delta.x, delta.y, turn);
  motion.covariance = jacobian * variance.asDiagonal() * jacobian.transpose();
  return motion;
}

RelativeMotion IntegratedOdometryMotionModel::MotionBetween(
    int64_t t0_ns, int64_t t1_ns) const {
  if (t1_ns < t0_ns) return Invert(MotionBetween(t1_ns, t0_ns));
  RelativeMotion motion;
  if (!odometry_.empty()) {
    motion = Increment(PoseAt(t0_ns), PoseAt(t1_ns), noise_);
  }
  motion.covariance += Eigen::Matrix3d::Identity() * kCovarianceFloor;
  return motion;
}

TimeSeries OdometrySeries(const std::vector<CarmenOdometry>& odometry) {
  TimeSeries series;
  series.columns = {"x", "y", "theta"};
  std::vector<const CarmenOdometry*> kept;
  for (const CarmenOdometry& o : odometry) {
    if (kept.empty() || o.timestamp_ns > kept.back()->timestamp_ns) {
      kept.push_back(&o);
    }
  }
  series.values.resize(kept.size(), 3);
  for (size_t i = 0; i < kept.size(); ++i) {
    series.timestamps_ns.push_back(kept[i]->timestamp_ns);
    series.values.row(i) << kept[i]->pose.x, kept[i]->pose.y,
        kept[i]->pose.theta;
  }
  UnwrapColumn(2, &series.values);
  return series;
}

std::unique_ptr<MotionModel> MakeMotionModel(const RecordedRun& run,
                                             const std::string& motion_yaml) {
  if (run.commands) {
    const WalkMotionParameters parameters =
        motion_yaml.empty() ? WalkMotionParameters()
                            : ReadWalkMotionParameters(motion_yaml);
    return std::make_unique<WalkCommandMotionModel>(*run.commands, parameters);
  }
  if (run.odometry) {
    return std::make_unique<IntegratedOdometryMotionModel>(*run.odometry);
  }
  throw InputError(run.path, 0, "the run has neither cmd0 nor odom0");
}

}  // namespace stripeslam
