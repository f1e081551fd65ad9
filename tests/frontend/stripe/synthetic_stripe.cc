#include "tests/frontend/stripe/synthetic_stripe.h"

#include <opencv2/imgproc.hpp>

#include <cmath>
#include <limits>
#include <random>

namespace stripeslam::testing {

StripeImage MakeStripeImage(const StripeImageSpec& spec) {
  StripeImage image;
  const int w = spec.width, h = spec.height;
  const double scale = h / 160.0;
  std::mt19937 random(spec.seed);
  std::normal_distribution<double> noise(0.0, spec.noise);
  // A textured, slightly coloured background: a few seeded sinusoids.
  std::uniform_real_distribution<double> phase(0, 6.283);
  const double p1 = phase(random), p2 = phase(random), p3 = phase(random);
  cv::Mat canvas(h, w, CV_64FC3);
  for (int v = 0; v < h; ++v) {
    for (int u = 0; u < w; ++u) {
      const double x = u / scale, y = v / scale;
      const double t =
          spec.texture * (0.5 * std::sin(0.11 * x + 0.07 * y + p1) +
                          0.3 * std::sin(0.31 * x - 0.23 * y + p2) +
                          0.2 * std::sin(0.9 * x + 0.6 * y + p3));
      canvas.at<cv::Vec3d>(v, u) = cv::Vec3d(spec.background + t * 0.9,
                                             spec.background + t,
                                             spec.background + t * 1.1);
    }
  }
  image.true_row.assign(w, std::numeric_limits<double>::quiet_NaN());
  if (spec.draw_stripe) {
    for (int u = 0; u < w; ++u) {
      const double x = u / scale;
      // A wall with a corner: two lines and a gentle wobble.
      const double row = (x < 120 ? 96 - 0.12 * x : 81.6 + 0.2 * (x - 120)) +
                         1.5 * std::sin(x / 17.0);
      image.true_row[u] = row * scale + 0.5 * (scale - 1);
    }
  }
  for (int u = 0; u < w; ++u) {
    if (std::isnan(image.true_row[u])) continue;
    const double centre = image.true_row[u];
    const double sigma = spec.sigma_px * scale;
    for (int v = 0; v < h; ++v) {
      const double d = (v - centre) / sigma;
      if (std::abs(d) > 6) continue;
      const double g = spec.amplitude * std::exp(-0.5 * d * d);
      cv::Vec3d& p = canvas.at<cv::Vec3d>(v, u);
      for (int c = 0; c < 3; ++c) {
        p[c] += g * (c == spec.laser_channel ? 1.0 : spec.other_fraction);
      }
    }
  }
  if (spec.distractor_blob) {
    image.blob = cv::Rect(static_cast<int>(30 * scale),
                          static_cast<int>(20 * scale),
                          static_cast<int>(24 * scale),
                          static_cast<int>(14 * scale));
    const cv::Point centre(image.blob.x + image.blob.width / 2,
                           image.blob.y + image.blob.height / 2);
    cv::ellipse(canvas,
                centre,
                cv::Size(image.blob.width / 2, image.blob.height / 2),
                0,
                0,
                360,
                cv::Scalar(40, 40, 230),
                cv::FILLED);
  }
  if (spec.blur_px > 0) {
    cv::GaussianBlur(canvas, canvas, cv::Size(), spec.blur_px * scale);
  }
  if (spec.vertical_smear_px > 0) {
    cv::GaussianBlur(
        canvas, canvas, cv::Size(1, 0), 1e-3, spec.vertical_smear_px * scale);
  }
  std::uniform_int_distribution<int> pick_u(0, w - 1), pick_v(0, h - 1);
  for (int i = 0; i < spec.speckles; ++i) {
    canvas.at<cv::Vec3d>(pick_v(random), pick_u(random)) =
        cv::Vec3d(30, 30, 255);
  }
  for (int v = 0; v < h; ++v) {
    for (int u = 0; u < w; ++u) {
      cv::Vec3d& p = canvas.at<cv::Vec3d>(v, u);
      for (int c = 0; c < 3; ++c) p[c] += noise(random);
    }
  }
  canvas.convertTo(image.bgr, CV_8UC3);  // rounds and saturates
  return image;
}

}  // namespace stripeslam::testing
