#include "frontend/stripe/hough_stripe_extractor.h"

#include "frontend/util/median.h"

#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <cmath>

namespace stripeslam {

HoughStripeExtractor::HoughStripeExtractor(HoughStripeExtractorOptions options)
    : options_(options) {}

void HoughStripeExtractor::Extract(
    const cv::Mat& bgr, std::vector<StripeDetection>* detections) const {
  detections->clear();
  if (bgr.empty() || bgr.type() != CV_8UC3) return;
  const int channel =
      options_.color.bgr_channel >= 0 ? options_.color.bgr_channel : 2;
  const int other_a = (channel + 1) % 3, other_b = (channel + 2) % 3;
  mask_.create(bgr.rows, bgr.cols, CV_8UC1);
  for (int v = 0; v < bgr.rows; ++v) {
    const uint8_t* pixel = bgr.ptr<uint8_t>(v);
    uint8_t* out = mask_.ptr<uint8_t>(v);
    for (int u = 0; u < bgr.cols; ++u, pixel += 3) {
      const int dominance =
          pixel[channel] - std::max(pixel[other_a], pixel[other_b]);
      out[u] = dominance >= options_.min_dominance ? 255 : 0;
    }
  }
  cv::HoughLinesP(mask_,
                  segments_,
                  options_.rho_px,
                  options_.theta_radians,
                  options_.min_votes,
                  options_.min_line_length_px,
                  options_.max_line_gap_px);
  // Per column, the median of the rows of the segments over it: a thick
  // mask yields several near-parallel segments, the median is the middle.
  rows_.assign(bgr.cols, {});
  for (const cv::Vec4i& s : segments_) {
    int x0 = s[0], y0 = s[1], x1 = s[2], y1 = s[3];
    if (x0 > x1) {
      std::swap(x0, x1);
      std::swap(y0, y1);
    }
    // Steeper than 45 degrees: not the stripe of a level-ish laser fan.
    if (std::abs(y1 - y0) > x1 - x0) continue;
    for (int u = std::max(0, x0); u <= std::min(bgr.cols - 1, x1); ++u) {
      const double t = x1 > x0 ? double(u - x0) / (x1 - x0) : 0.0;
      rows_[u].push_back(y0 + t * (y1 - y0));
    }
  }
  std::vector<int> row(bgr.cols, -1);
  for (int u = 0; u < bgr.cols; ++u) {
    std::vector<double>& candidates = rows_[u];
    if (candidates.empty()) continue;
    row[u] = static_cast<int>(std::lround(UpperMedianInPlace(&candidates)));
  }
  for (int u = 0; u < bgr.cols; ++u) {
    if (row[u] >= 0) {
      detections->push_back({u, double(u), double(row[u]), 1.0});
    }
  }
}

}  // namespace stripeslam
