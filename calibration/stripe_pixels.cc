#include "calibration/stripe_pixels.h"

#include "frontend/io/csv_reader.h"
#include "frontend/io/input_error.h"
#include "frontend/util/median.h"

#include <Eigen/Cholesky>
#include <Eigen/LU>

#include <algorithm>
#include <cmath>
#include <optional>

namespace stripeslam {

namespace {

struct ProfileFit {
  double centre = 0, sigma = 1, amplitude = 0, rms = 0;
  double centre_std = 0;  // from the fit's covariance
};

// Least squares (Levenberg-Marquardt) of
//   y(x) = b0 + b1 x + A exp(-(x - mu)^2 / (2 s^2))
// to (x, y) samples; empty when there are too few or it diverges. With a
// clipped core the amplitude is only bounded below by the samples.
std::optional<ProfileFit> FitGaussianProfile(
    const std::vector<Eigen::Vector2d>& samples, bool clipped_core) {
  if (samples.size() < 5) return std::nullopt;
  double lo_y = samples.front().y(), hi_y = samples.back().y();
  double top = -1, top_x = 0;
  for (const Eigen::Vector2d& s : samples) {
    if (s.y() > top) {
      top = s.y();
      top_x = s.x();
    }
  }
  Eigen::Matrix<double, 5, 1> p;  // b0, b1, A, mu, s
  // The background is level over a few pixels: the slope stays 0 (free,
  // it would trade off against the centre with so few samples).
  const double b1 = 0;
  const double b0 = 0.5 * (lo_y + hi_y);
  p << b0, b1,
      std::max(1.0, top - (b0 + b1 * top_x)) * (clipped_core ? 1.3 : 1),
      clipped_core ? 0.0 : top_x, 1.0;
  auto cost = [&](const Eigen::Matrix<double, 5, 1>& q) {
    double sum = 0;
    for (const Eigen::Vector2d& s : samples) {
      const double z = (s.x() - q(3)) / q(4);
      const double r =
          q(0) + q(1) * s.x() + q(2) * std::exp(-0.5 * z * z) - s.y();
      sum += r * r;
    }
    return sum;
  };
  double current = cost(p);
  double lambda = 1e-3;
  for (int iteration = 0; iteration < 30; ++iteration) {
    Eigen::Matrix<double, 5, 5> jtj = Eigen::Matrix<double, 5, 5>::Zero();
    Eigen::Matrix<double, 5, 1> jtr = Eigen::Matrix<double, 5, 1>::Zero();
    for (const Eigen::Vector2d& s : samples) {
      const double z = (s.x() - p(3)) / p(4);
      const double g = std::exp(-0.5 * z * z);
      const double r = p(0) + p(1) * s.x() + p(2) * g - s.y();
      Eigen::Matrix<double, 5, 1> j;
      j << 1, 0, g, p(2) * g * z / p(4), p(2) * g * z * z / p(4);
      jtj += j * j.transpose();
      jtr += j * r;
    }
    bool improved = false;
    for (int attempt = 0; attempt < 8 && !improved; ++attempt) {
      Eigen::Matrix<double, 5, 5> a = jtj;
      a(1, 1) = 1;  // the frozen slope
      a.diagonal() *= 1 + lambda;
      const Eigen::Matrix<double, 5, 1> step = a.ldlt().solve(-jtr);
      const Eigen::Matrix<double, 5, 1> next = p + step;
      if (next.allFinite() && next(4) > 0.05) {
        const double c = cost(next);
        if (c < current) {
          improved = true;
          const bool small = current - c < 1e-10 * (1 + current);
          p = next;
          current = c;
          lambda = std::max(1e-7, lambda / 10);
          if (small) iteration = 30;
          continue;
        }
      }
      lambda *= 10;
    }
    if (!improved) break;
  }
  if (!p.allFinite() || p(2) <= 0) return std::nullopt;
  // Covariance of the four free parameters (b0, A, mu, s) at the solution,
  // scaled by the residual variance.
  Eigen::Matrix4d jtj = Eigen::Matrix4d::Zero();
  for (const Eigen::Vector2d& s : samples) {
    const double z = (s.x() - p(3)) / p(4);
    const double g = std::exp(-0.5 * z * z);
    const Eigen::Vector4d j(1, g, p(2) * g * z / p(4), p(2) * g * z * z / p(4));
    jtj += j * j.transpose();
  }
  const double dof = std::max(1.0, static_cast<double>(samples.size()) - 4);
  const Eigen::Matrix4d information_inverse = jtj.inverse();
  ProfileFit fit;
  fit.centre_std = std::sqrt(std::max(0.0, information_inverse(2, 2)) *
                             std::max(current / dof, 1.0));
  fit.centre = p(3);
  fit.sigma = p(4);
  fit.amplitude = p(2);
  fit.rms = std::sqrt(current / samples.size());
  return fit;
}

}  // namespace

LaserHue ParseLaserColor(const std::string& text) {
  LaserHue color;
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

cv::Mat LaserHueResponse(const cv::Mat& bgr, const LaserHue& color) {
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
                                          const LaserHue& color,
                                          const cv::Mat& mask,
                                          double min_response) {
  const cv::Mat response = LaserHueResponse(bgr, color);
  double strongest = 0;
  for (int v = 0; v < response.rows; ++v) {
    const float* r = response.ptr<float>(v);
    const uint8_t* m = mask.ptr<uint8_t>(v);
    for (int u = 0; u < response.cols; ++u) {
      if (m[u]) strongest = std::max(strongest, static_cast<double>(r[u]));
    }
  }
  const double threshold = std::max(min_response, 0.1 * strongest);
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
  // The centre comes from the brightness (sum of the channels), not from
  // the colour response: where the laser saturates its own channel and
  // blooms into the others the core turns white and the colour response
  // dips, while the brightness still peaks at the centre.
  auto brightness = [&](int line, int i) -> double {
    const cv::Vec3b& c =
        per_column ? bgr.at<cv::Vec3b>(i, line) : bgr.at<cv::Vec3b>(line, i);
    return static_cast<double>(c[0]) + c[1] + c[2];
  };
  // Wide enough for the stripe and its background at the resolution.
  const int half_window = std::max(4, length / 40);
  std::vector<StripePixel> pixels;
  std::vector<double> widths;  // fitted sigma per pixel
  for (int line = 0; line < lines; ++line) {
    int best = -1;
    float best_value = 0;
    for (int i = 0; i < length; ++i) {
      if (inside(line, i) && at(line, i) > best_value) {
        best_value = at(line, i);
        best = i;
      }
    }
    if (best < 0 || best_value < threshold) continue;
    // The brightness peak near the colour peak: a saturated core has no
    // colour, so the strongest colour sits on its flank, up to a stripe's
    // half width away (several pixels in a sharp high-resolution photo).
    // Climb the brightness (3-sample mean against noise) from the colour
    // peak within the window; on a clipped plateau take its middle.
    auto smooth = [&](int i) {
      return (brightness(line, i - 1) + brightness(line, i) +
              brightness(line, i + 1)) /
             3;
    };
    int peak = -1;
    double peak_value = -1;
    if (best >= 1 && best < length - 1) {
      peak = best;
      for (int step = 0; step < half_window; ++step) {
        const int left = peak - 1, right = peak + 1;
        const bool left_ok = left >= 1 && inside(line, left);
        const bool right_ok = right < length - 1 && inside(line, right);
        const double here = smooth(peak);
        const double l = left_ok ? smooth(left) : -1;
        const double r = right_ok ? smooth(right) : -1;
        if (l > here && l >= r) {
          peak = left;
        } else if (r > here) {
          peak = right;
        } else {
          break;
        }
      }
      // The middle of a flat (clipped) top.
      int lo = peak, hi = peak;
      const double top = brightness(line, peak);
      while (lo - 1 >= 1 && inside(line, lo - 1) &&
             brightness(line, lo - 1) >= top - 1 && peak - lo < half_window) {
        --lo;
      }
      while (hi + 1 < length - 1 && inside(line, hi + 1) &&
             brightness(line, hi + 1) >= top - 1 && hi - peak < half_window) {
        ++hi;
      }
      peak = (lo + hi) / 2;
      peak_value = brightness(line, peak);
    }
    if (peak < 0) continue;
    // A Gaussian on a level background, fitted to the brightness across
    // the stripe. A square's edge near the stripe (black beyond it, on a
    // white square) would pull the centre: each side's samples stop where
    // the brightness drops below the brighter side's background, and both
    // sides must keep two samples. Samples with a clipped channel are left
    // out (the saturated core).
    if (peak - half_window < 0 || peak + half_window >= length ||
        !inside(line, peak - half_window) ||
        !inside(line, peak + half_window)) {
      continue;
    }
    const double background = std::max(brightness(line, peak - half_window),
                                       brightness(line, peak + half_window));
    const double floor = background - std::max(12.0, 0.1 * background);
    int reach[2] = {0, 0};  // samples kept on the left, right
    bool monotone = true;
    const double slack = 8.0 + 0.03 * (peak_value - background);
    for (int side = 0; side < 2; ++side) {
      const int step = side == 0 ? -1 : 1;
      for (int k = 1; k <= half_window; ++k) {
        const double value = brightness(line, peak + step * k);
        if (value < floor) break;
        // Falling away from the peak: a bright gap is an edge too.
        if (value > brightness(line, peak + step * (k - 1)) + slack) {
          monotone = false;
        }
        reach[side] = k;
      }
    }
    if (!monotone || reach[0] < 2 || reach[1] < 2) continue;
    std::vector<Eigen::Vector2d> samples;  // (offset from peak, brightness)
    bool clipped_core = false;
    for (int i = peak - reach[0]; i <= peak + reach[1]; ++i) {
      const cv::Vec3b& c =
          per_column ? bgr.at<cv::Vec3b>(i, line) : bgr.at<cv::Vec3b>(line, i);
      if (std::max({c[0], c[1], c[2]}) >= 254) {
        clipped_core = clipped_core || std::abs(i - peak) <= 1;
        continue;
      }
      samples.emplace_back(i - peak, brightness(line, i));
    }
    const auto fit = FitGaussianProfile(samples, clipped_core);
    if (!fit || std::abs(fit->centre) > std::max(2.0, fit->sigma) ||
        fit->sigma < 0.3 || fit->sigma > 0.5 * half_window ||
        fit->rms > 0.08 * fit->amplitude + 4.0) {
      continue;
    }
    const double centre = peak + fit->centre;
    StripePixel p;
    p.pixel = per_column ? Eigen::Vector2d(line, centre)
                         : Eigen::Vector2d(centre, line);
    p.strength = best_value;
    p.search_axis = per_column ? Eigen::Vector2d(0, 1) : Eigen::Vector2d(1, 0);
    p.centre_std_px = fit->centre_std;
    p.width_px = fit->sigma;
    if (!std::isfinite(p.centre_std_px)) continue;
    pixels.push_back(p);
    widths.push_back(fit->sigma);
  }
  // The stripe's width hardly changes along it; much narrower or wider
  // profiles are cut by the board's pattern (a white corner between black
  // squares) or smeared.
  if (!widths.empty()) {
    const double median = UpperMedian(widths);
    std::vector<StripePixel> kept;
    for (size_t k = 0; k < pixels.size(); ++k) {
      if (std::abs(widths[k] - median) <= 0.2 * median) {
        kept.push_back(pixels[k]);
      }
    }
    pixels = std::move(kept);
  }
  return pixels;
}

}  // namespace stripeslam
