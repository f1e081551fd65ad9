#include "frontend/odometry/lucas_kanade.h"

#include <gtest/gtest.h>
#include <opencv2/core.hpp>

#include <cmath>
#include <vector>

namespace stripeslam {
namespace {

// A smooth texture of a few sinusoids, shifted by (shift_u, shift_v): the
// content at (u, v) of the unshifted image is at (u + shift_u, v +
// shift_v) of the shifted one.
cv::Mat Texture(double shift_u, double shift_v) {
  cv::Mat image(120, 160, CV_8UC1);
  for (int v = 0; v < image.rows; ++v) {
    for (int u = 0; u < image.cols; ++u) {
      const double x = u - shift_u, y = v - shift_v;
      const double value = 128 + 40 * std::sin(0.31 * x + 0.17 * y) +
                           30 * std::cos(0.23 * y - 0.11 * x) +
                           20 * std::sin(0.47 * x) * std::cos(0.39 * y);
      image.at<uint8_t>(v, u) = cv::saturate_cast<uint8_t>(value);
    }
  }
  return image;
}

TEST(TrackLucasKanade, RecoversASubpixelShiftFromAGuessPixelsAway) {
  const cv::Mat a = Texture(0, 0);
  const cv::Mat b = Texture(3.3, -2.6);
  std::vector<Eigen::Vector2d> from, to;
  for (int v = 10; v < 110; v += 20) {
    // At full resolution every window fits in both images; at the coarse
    // levels those near the border reach into the replicated padding.
    for (int u = 8; u <= 140; u += 22) {
      from.emplace_back(u, v);
      to.emplace_back(u, v);  // the guess: no motion
    }
  }
  std::vector<bool> tracked;
  TrackLucasKanade(a, b, from, &to, &tracked);
  int count = 0;
  for (size_t i = 0; i < from.size(); ++i) {
    if (!tracked[i]) continue;
    ++count;
    // The 8-bit rounding of the texture leaves a few hundredths of a pixel.
    EXPECT_NEAR(to[i].x() - from[i].x(), 3.3, 0.05) << from[i].transpose();
    EXPECT_NEAR(to[i].y() - from[i].y(), -2.6, 0.05) << from[i].transpose();
  }
  EXPECT_EQ(count, static_cast<int>(from.size()));
}

TEST(TrackLucasKanade, AFlatWindowIsNotTracked) {
  const cv::Mat flat(60, 80, CV_8UC1, cv::Scalar(90));
  std::vector<Eigen::Vector2d> from = {{40, 30}}, to = from;
  std::vector<bool> tracked;
  TrackLucasKanade(flat, flat, from, &to, &tracked);
  ASSERT_EQ(tracked.size(), 1u);
  EXPECT_FALSE(tracked[0]);
}

}  // namespace
}  // namespace stripeslam
