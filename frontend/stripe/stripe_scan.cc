#include "frontend/stripe/stripe_scan.h"

#include "frontend/io/recorded_run.h"

namespace stripeslam {
namespace {

bool FillPoint(const RangeModel& model,
               const StripeScan& scan,
               StripeScan::Point* point) {
  RangeMeasurement measurement;
  if (!model.Measure(scan.joints,
                     scan.ground,
                     Eigen::Vector2d(point->u, point->v),
                     &measurement)) {
    return false;
  }
  point->ray_in_cam = measurement.ray_in_cam;
  point->xy_in_base = measurement.xy_in_base;
  point->z_in_base = measurement.z_in_base;
  point->covariance = measurement.covariance;
  point->height_variance = measurement.height_variance;
  point->floor_hit = measurement.floor_hit;
  return true;
}

}  // namespace

StripeScan MakeStripeScan(const RecordedRun& run,
                          size_t frame,
                          const cv::Mat& image,
                          const StripeDetector& detector,
                          const RangeModel& range_model,
                          StripeDetections* detections) {
  StripeScan scan;
  scan.timestamp_ns = run.frames.at(frame).timestamp_ns;
  scan.joints = run.JointsAt(scan.timestamp_ns);
  scan.ground = run.GroundAt(scan.timestamp_ns);
  StripeDetections local;
  StripeDetections* found = detections != nullptr ? detections : &local;
  detector.Detect(image, found);
  scan.detected_columns = static_cast<int>(found->detections.size());
  const PinholeCamera& camera = range_model.camera();
  const double sx = image.cols > 0 ? double(camera.width) / image.cols : 1.0;
  const double sy = image.rows > 0 ? double(camera.height) / image.rows : 1.0;
  scan.points.reserve(found->detections.size());
  for (const StripeDetection& detection : found->detections) {
    StripeScan::Point point;
    point.column = detection.column;
    point.u = (detection.u + 0.5) * sx - 0.5;
    point.v = (detection.v + 0.5) * sy - 0.5;
    point.quality = detection.quality;
    if (FillPoint(range_model, scan, &point)) scan.points.push_back(point);
  }
  return scan;
}

void ReprojectStripeScan(const RangeModel& range_model, StripeScan* scan) {
  std::vector<StripeScan::Point> kept;
  kept.reserve(scan->points.size());
  for (StripeScan::Point point : scan->points) {
    if (FillPoint(range_model, *scan, &point)) kept.push_back(point);
  }
  scan->points.swap(kept);
}

}  // namespace stripeslam
