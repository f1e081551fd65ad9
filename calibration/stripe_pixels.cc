#include "calibration/stripe_pixels.h"

#include "frontend/io/csv_reader.h"
#include "frontend/io/input_error.h"

#include <algorithm>
#include <cmath>

namespace stripeslam {

LaserColor ParseLaserColor(const std::string& text) {
  LaserColor color;
  color.name = text;
  if (text == "red") {
    color.hue_deg = 0;
  } else if (text == "green") {
    color.hue_deg = 120;
  } else if (text == "blue") {
    color.hue_deg = 240;
  } else {
    double hue = 0;
    if (!ParseFiniteDouble(text, &hue)) {
      throw InputError(
          "--color",
          0,
          "'" + text + "' is not red, green, blue or a hue in degrees");
    }
    color.hue_deg = std::fmod(std::fmod(hue, 360.0) + 360.0, 360.0);
  }
  return color;
}

cv::Mat LaserColorResponse(const cv::Mat& bgr, const LaserColor& color) {
  CV_Assert(bgr.type() == CV_8UC3);
  const double h = color.hue_deg * M_PI / 180.0;
  const float ux = static_cast<float>(std::cos(h));
  const float uy = static_cast<float>(std::sin(h));
  const float k = static_cast<float>(std::sqrt(3.0) / 2.0);
  cv::Mat response(bgr.size(), CV_32F);
  for (int v = 0; v < bgr.rows; ++v) {
    const cv::Vec3b* in = bgr.ptr<cv::Vec3b>(v);
    float* out = response.ptr<float>(v);
    for (int u = 0; u < bgr.cols; ++u) {
      const float b = in[u][0], g = in[u][1], r = in[u][2];
      const float cx = r - 0.5f * (g + b);
      const float cy = k * (g - b);
      const float along = cx * ux + cy * uy;
      const float across = std::abs(cy * ux - cx * uy);
      out[u] = std::max(0.0f, along - across);
    }
  }
  return response;
}

std::vector<StripePixel> FindStripePixels(const cv::Mat& bgr,
                                          const LaserColor& color,
                                          const cv::Mat& mask,
                                          double min_response) {
  const cv::Mat response = LaserColorResponse(bgr, color);
  double strongest = 0;
  for (int v = 0; v < response.rows; ++v) {
    const float* r = response.ptr<float>(v);
    const uint8_t* m = mask.ptr<uint8_t>(v);
    for (int u = 0; u < response.cols; ++u) {
      if (m[u]) strongest = std::max(strongest, static_cast<double>(r[u]));
    }
  }
  const double threshold = std::max(min_response, 0.25 * strongest);
  if (strongest < threshold) return {};

  // The stripe's direction from the second moments of the bright pixels.
  double sw = 0, su = 0, sv = 0, suu = 0, svv = 0, suv = 0;
  for (int v = 0; v < response.rows; ++v) {
    const float* r = response.ptr<float>(v);
    const uint8_t* m = mask.ptr<uint8_t>(v);
    for (int u = 0; u < response.cols; ++u) {
      if (!m[u] || r[u] < threshold) continue;
      const double w = r[u];
      sw += w;
      su += w * u;
      sv += w * v;
      suu += w * u * u;
      svv += w * v * v;
      suv += w * u * v;
    }
  }
  if (sw <= 0) return {};
  const double cu = su / sw, cv_ = sv / sw;
  const double var_u = suu / sw - cu * cu, var_v = svv / sw - cv_ * cv_;
  const double cov = suv / sw - cu * cv_;
  const double angle = 0.5 * std::atan2(2 * cov, var_u - var_v);
  // Mostly horizontal: one peak per column, searched along v.
  const bool per_column =
      std::abs(std::cos(angle)) >= std::abs(std::sin(angle));

  const int lines = per_column ? response.cols : response.rows;
  const int length = per_column ? response.rows : response.cols;
  auto at = [&](int line, int i) -> float {
    return per_column ? response.at<float>(i, line)
                      : response.at<float>(line, i);
  };
  auto inside = [&](int line, int i) -> bool {
    return per_column ? mask.at<uint8_t>(i, line) != 0
                      : mask.at<uint8_t>(line, i) != 0;
  };
  std::vector<StripePixel> pixels;
  for (int line = 0; line < lines; ++line) {
    int best = -1;
    float best_value = 0;
    for (int i = 0; i < length; ++i) {
      if (inside(line, i) && at(line, i) > best_value) {
        best_value = at(line, i);
        best = i;
      }
    }
    if (best < 1 || best >= length - 1 || best_value < threshold) continue;
    if (!inside(line, best - 1) || !inside(line, best + 1)) continue;
    // Gaussian through three samples: parabola on the log response.
    const double a = std::log(std::max(1e-3f, at(line, best - 1)));
    const double b = std::log(std::max(1e-3f, at(line, best)));
    const double c = std::log(std::max(1e-3f, at(line, best + 1)));
    const double denominator = a - 2 * b + c;
    double offset = denominator < 0 ? 0.5 * (a - c) / denominator : 0.0;
    if (std::abs(offset) > 1) continue;
    const double centre = best + offset;
    StripePixel p;
    p.pixel = per_column ? Eigen::Vector2d(line, centre)
                         : Eigen::Vector2d(centre, line);
    p.strength = best_value;
    pixels.push_back(p);
  }
  return pixels;
}

}  // namespace stripeslam
