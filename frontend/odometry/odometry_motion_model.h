#pragma once

#include "frontend/io/carmen_log.h"
#include "frontend/io/time_series.h"
#include "frontend/odometry/motion_model.h"

#include <memory>
#include <string>
#include <vector>

namespace stripeslam {

struct RecordedRun;

// The usual odometry noise (Thrun, Burgard, Fox, "Probabilistic Robotics",
// the odometry motion model): each increment is rot1, trans, rot2 with
//   var_rot1 = a1 rot1^2 + a2 trans^2,  var_rot2 = a1 rot2^2 + a2 trans^2,
//   var_trans = a3 trans^2 + a4 (rot1^2 + rot2^2).
struct OdometryNoise {
  double alpha1 = 0.05;   // rad^2 / rad^2: rotation from rotation
  double alpha2 = 0.005;  // rad^2 / m^2: rotation from translation
  double alpha3 = 0.01;   // m^2 / m^2: translation from translation
  double alpha4 = 0.001;  // m^2 / rad^2: translation from rotation
};

// Integrated odometry (odom0 / CARMEN ODOM): the relative motion between
// the interpolated odometry poses at the two times, with the alpha noise of
// that one increment (the model is per increment: composing many short ones
// would shrink the variance with the sampling rate).
class IntegratedOdometryMotionModel : public MotionModel {
 public:
  // `odometry` has columns x, y, theta (theta unwrapped).
  IntegratedOdometryMotionModel(TimeSeries odometry, OdometryNoise noise = {});

  std::string Name() const override { return "odometry"; }
  RelativeMotion MotionBetween(int64_t t0_ns, int64_t t1_ns) const override;

  // One increment with its alpha noise.
  static RelativeMotion Increment(const SE2d& from,
                                  const SE2d& to,
                                  const OdometryNoise& noise);

 private:
  SE2d PoseAt(int64_t t_ns) const;
  TimeSeries odometry_;
  OdometryNoise noise_;
};

// A CARMEN log's ODOM messages as an x, y, theta series (unwrapped theta;
// messages with repeated timestamps keep the first).
TimeSeries OdometrySeries(const std::vector<CarmenOdometry>& odometry);

// The run's motion model: walk commands when cmd0 is present (parameters
// from `motion_yaml` if not empty), else integrated odom0. Throws
// InputError when the run has neither.
std::unique_ptr<MotionModel> MakeMotionModel(const RecordedRun& run,
                                             const std::string& motion_yaml);

}  // namespace stripeslam
