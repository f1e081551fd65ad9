#pragma once

#include "frontend/geometry/kinematic_chain.h"
#include "frontend/geometry/pinhole_camera.h"

#include <Eigen/Core>

#include <memory>
#include <string>
#include <vector>

namespace stripeslam {

struct RecordedRun;
struct CalibrationValues;

// One stripe pixel turned into a point of the floor-plane scan.
struct RangeMeasurement {
  Eigen::Vector3d ray_in_cam = Eigen::Vector3d::UnitZ();  // unit, true cam0
  Eigen::Vector2d xy_in_base = Eigen::Vector2d::Zero();   // metres
  double z_in_base = 0;  // height over the floor, metres
  // Covariance of xy_in_base [m^2], propagated from the pixel noise.
  Eigen::Matrix2d covariance = Eigen::Matrix2d::Identity();
  // Variance of z_in_base [m^2] from the pixel noise (0 where the model
  // gives no height): a floor hit's height error grows with its range.
  double height_variance = 0;
  // The stripe lies on the floor: free-space evidence, not an obstacle.
  bool floor_hit = false;
};

// Noise and classification settings shared by the range models.
struct RangeModelOptions {
  double sigma_v_px = 0.2;  // stripe row noise (the detector's subpixel fit)
  double sigma_u_px = 0.1;  // column: exact, but keeps the covariance full
  double sigma_floor_m = 0.0005;  // isotropic floor added to every covariance
  double floor_hit_max_height_m = 0.015;  // |z| below this: a floor hit
  double max_range_m = 3.0;  // farther points are dropped (grazing rays)
};

// Pixel -> point in `base` for one frame: triangulation against the laser
// plane, or the thesis's horizon-disparity table. Pixels are in the
// camera() resolution.
class RangeModel {
 public:
  virtual ~RangeModel() = default;

  virtual std::string Name() const = 0;
  virtual const PinholeCamera& camera() const = 0;

  // False when the pixel has no valid range (ray misses the plane, outside
  // the model's range, cannot be undistorted).
  virtual bool Measure(const std::vector<double>& joints,
                       const BodyAttitude<double>& reported_ground,
                       const Eigen::Vector2d& pixel,
                       RangeMeasurement* measurement) const = 0;
};

// Builds a model by name ("triangulation" or "disparity") from a run's
// nominal calibration, overridden by `calibration` when given (laser plane,
// camera, mount, ground bias). For "disparity", `table_yaml` (may be empty:
// the thesis table) is read with DisparityRangeModel::FromYaml. Throws
// std::invalid_argument for an unknown name.
std::unique_ptr<RangeModel> MakeRangeModel(
    const std::string& name,
    const RecordedRun& run,
    const CalibrationValues* calibration,
    const RangeModelOptions& options = {},
    const std::string& table_yaml = "");

}  // namespace stripeslam
