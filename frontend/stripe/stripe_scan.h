#pragma once

#include "frontend/geometry/kinematic_chain.h"
#include "frontend/range/range_model.h"
#include "frontend/stripe/stripe_detector.h"

#include <Eigen/Core>
#include <opencv2/core.hpp>

#include <cstdint>
#include <vector>

namespace stripeslam {

struct RecordedRun;

// One frame's stripe as a scan in `base`, keeping the raw measurements
// (pixel, ray, joints, reported ground) so a later calibration change can
// re-project it (ReprojectStripeScan).
struct StripeScan {
  int64_t timestamp_ns = 0;
  std::vector<double> joints;   // chain order, at the frame's time
  BodyAttitude<double> ground;  // reported, at the frame's time
  struct Point {
    int column = 0;
    double u = 0, v = 0, quality = 0;  // in the range model's camera pixels
    Eigen::Vector3d ray_in_cam = Eigen::Vector3d::UnitZ();
    Eigen::Vector2d xy_in_base = Eigen::Vector2d::Zero();
    double z_in_base = 0;
    Eigen::Matrix2d covariance = Eigen::Matrix2d::Identity();
    double height_variance = 0;  // RangeMeasurement::height_variance
    bool floor_hit = false;
  };
  std::vector<Point> points;
  int detected_columns = 0;  // detections, including those with no range
};

// Detects the stripe in `image` (frame `frame` of `run`) and turns every
// detection into a point with `range_model`. An image of another size than
// the model's camera is mapped to it (pixel centres scale). `detections`,
// when given, receives the raw detector output (for overlays).
StripeScan MakeStripeScan(const RecordedRun& run,
                          size_t frame,
                          const cv::Mat& image,
                          const StripeDetector& detector,
                          const RangeModel& range_model,
                          StripeDetections* detections = nullptr);

// Recomputes xy, z, covariance and floor_hit of every point from its pixel
// with another model (e.g. refined calibration); drops points that no
// longer have a range.
void ReprojectStripeScan(const RangeModel& range_model, StripeScan* scan);

}  // namespace stripeslam
