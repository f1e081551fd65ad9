#pragma once

#include "frontend/stripe/stripe_detector.h"

#include <opencv2/core.hpp>

#include <vector>

namespace stripeslam {

struct HoughStripeExtractorOptions {
  LaserColor color;  // a primary colour; a hue is treated as red
  // Pixels whose laser channel exceeds the brighter other channel by this
  // many grey levels are stripe pixels.
  int min_dominance = 25;
  // cv::HoughLinesP parameters: accumulator resolution, votes, and the
  // segment length / gap in pixels.
  double rho_px = 1.0;
  double theta_radians = 3.14159265358979323846 / 180.0;
  int min_votes = 10;
  double min_line_length_px = 6.0;
  double max_line_gap_px = 3.0;
};

// A baseline in the style of the thesis's extractor, kept to compare the
// StripeDetector against (tests/frontend/stripe_benchmark.cc): threshold
// the laser colour's dominance into a binary mask, find line segments in
// it with the probabilistic Hough transform (cv::HoughLinesP), and give
// each column the whole-pixel row (the median of the segments over it).
// Rows are integers and curved stripes become polylines, so expect
// roughly 0.3 px RMS or worse and missed columns where segments break up.
class HoughStripeExtractor {
 public:
  explicit HoughStripeExtractor(HoughStripeExtractorOptions options = {});

  // `bgr` is 8-bit, 3 channels; detections sorted by column, quality 1.
  void Extract(const cv::Mat& bgr,
               std::vector<StripeDetection>* detections) const;

 private:
  HoughStripeExtractorOptions options_;
  mutable cv::Mat mask_;
  mutable std::vector<cv::Vec4i> segments_;
  mutable std::vector<std::vector<double>> rows_;  // per column
};

}  // namespace stripeslam
