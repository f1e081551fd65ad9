#include "frontend/stripe/stripe_detector.h"

#include "frontend/util/median.h"

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdlib>
#include <limits>
#include <stdexcept>

namespace stripeslam {

LaserColor LaserColor::Parse(const std::string& text) {
  LaserColor color;
  if (text == "red") {
    color.bgr_channel = 2;
    color.hue_degrees = 0;
  } else if (text == "green") {
    color.bgr_channel = 1;
    color.hue_degrees = 120;
  } else if (text == "blue") {
    color.bgr_channel = 0;
    color.hue_degrees = 240;
  } else {
    char* end = nullptr;
    const double hue = std::strtod(text.c_str(), &end);
    if (text.empty() || end == text.c_str() || *end != '\0' ||
        !std::isfinite(hue)) {
      throw std::invalid_argument("laser color '" + text +
                                  "': expected red, green, blue or a hue in "
                                  "degrees");
    }
    color.bgr_channel = -1;
    color.hue_degrees = hue - 360.0 * std::floor(hue / 360.0);
  }
  return color;
}

namespace {

// One column of a row-major signal.
struct StridedColumn {
  const int16_t* data;
  int stride;
  int16_t operator[](int v) const {
    return data[static_cast<ptrdiff_t>(v) * stride];
  }
};

}  // namespace

StripeDetector::StripeDetector(StripeDetectorOptions options)
    : options_(options) {}

void StripeDetector::ComputeSignals(const cv::Mat& bgr) const {
  const int width = bgr.cols, height = bgr.rows;
  if (width != width_ || height != height_) {
    width_ = width;
    height_ = height;
    dominance_.assign(static_cast<size_t>(width) * height, 0);
    brightness_.assign(static_cast<size_t>(width) * height, 0);
    candidates_.assign(static_cast<size_t>(width) * kMaxCandidates,
                       Candidate());
    num_candidates_.assign(width, 0);
    chosen_.assign(width, -1);
    accepted_.assign(width, 0);
  }
  const int channel = options_.color.bgr_channel;
  const int tiles = (height + kTileRows - 1) / kTileRows;
  tile_max_.resize(static_cast<size_t>(width) * tiles);
  // Row-major signals: every pass below is a contiguous loop the compiler
  // vectorises; the column scans then read only near the stripe.
  if (channel >= 0) {
    // Dominance only; brightness is read near candidates.
    cv::split(bgr, planes_);
    const int other_a = (channel + 1) % 3, other_b = (channel + 2) % 3;
    for (int v = 0; v < height; ++v) {
      const uint8_t* laser = planes_[channel].ptr<uint8_t>(v);
      const uint8_t* a = planes_[other_a].ptr<uint8_t>(v);
      const uint8_t* b = planes_[other_b].ptr<uint8_t>(v);
      int16_t* dominance = dominance_.data() + static_cast<size_t>(v) * width;
      for (int u = 0; u < width; ++u) {
        dominance[u] = static_cast<int16_t>(static_cast<int>(laser[u]) -
                                            std::max(a[u], b[u]));
      }
    }
  } else {
    // A hue: opponent axes a = 2R - G - B, b = sqrt(3) (G - B); dominance
    // is the chroma along the hue minus the chroma across it (fixed point).
    const double hue =
        options_.color.hue_degrees * 3.14159265358979323846 / 180;
    const int along_a = static_cast<int>(std::lround(256 * std::cos(hue)));
    const int along_b =
        static_cast<int>(std::lround(256 * std::sin(hue) * std::sqrt(3.0)));
    const int across_a = static_cast<int>(std::lround(-256 * std::sin(hue)));
    const int across_b =
        static_cast<int>(std::lround(256 * std::cos(hue) * std::sqrt(3.0)));
    for (int v = 0; v < height; ++v) {
      const uint8_t* pixel = bgr.ptr<uint8_t>(v);
      int16_t* dominance = dominance_.data() + static_cast<size_t>(v) * width;
      int16_t* brightness = brightness_.data() + static_cast<size_t>(v) * width;
      for (int u = 0; u < width; ++u, pixel += 3) {
        const int b = pixel[0], g = pixel[1], r = pixel[2];
        const int a2 = 2 * r - g - b, b2 = g - b;
        const int along = along_a * a2 + along_b * b2;
        const int across = std::abs(across_a * a2 + across_b * b2);
        dominance[u] = static_cast<int16_t>((along - across) / 512);
        brightness[u] = static_cast<int16_t>((r + g + b) * 2 / 3);
      }
    }
  }
  // Each tile's largest [1 2 1]-smoothed dominance (rows 1 to height - 2,
  // where seeds are looked for) lets the column scan skip it.
  std::fill(
      tile_max_.begin(), tile_max_.end(), std::numeric_limits<int16_t>::min());
  for (int v = 1; v + 1 < height; ++v) {
    const int16_t* above =
        dominance_.data() + static_cast<size_t>(v - 1) * width;
    const int16_t* centre = above + width;
    const int16_t* below = centre + width;
    int16_t* tile_max =
        tile_max_.data() + static_cast<size_t>(v / kTileRows) * width;
    for (int u = 0; u < width; ++u) {
      tile_max[u] =
          std::max(tile_max[u],
                   static_cast<int16_t>(above[u] + 2 * centre[u] + below[u]));
    }
  }
}

void StripeDetector::FillBrightness(int column,
                                    int first_row,
                                    int last_row) const {
  const int channel = options_.color.bgr_channel;
  if (channel < 0) return;  // a hue: computed with the dominance
  const int other_a = (channel + 1) % 3, other_b = (channel + 2) % 3;
  int16_t* brightness = brightness_.data() + column;
  first_row = std::max(0, first_row);
  last_row = std::min(height_ - 1, last_row);
  for (int v = first_row; v <= last_row; ++v) {
    const uint8_t* pixel = image_->ptr<uint8_t>(v) + 3 * column;
    brightness[static_cast<size_t>(v) * width_] = static_cast<int16_t>(
        pixel[channel] + std::max(pixel[other_a], pixel[other_b]));
  }
}

int StripeDetector::DetectColumn(
    int column,
    Candidate* candidates,
    std::vector<RejectedCandidate>* rejected) const {
  const int height = height_;
  const StridedColumn dominance{dominance_.data() + column, width_};
  const StridedColumn brightness{brightness_.data() + column, width_};
  const double scale = height / options_.reference_height_px;
  const double max_width = options_.max_width_px * scale;
  const int half_window = static_cast<int>(std::ceil(max_width * 0.5));
  const int side = static_cast<int>(std::ceil(max_width)) + 1;
  const int min_contrast4 = static_cast<int>(4 * options_.min_contrast);

  // [1 2 1]-smoothed dominance.
  const auto smoothed_at = [&](int v) -> int {
    if (v <= 0) return 3 * dominance[0] + dominance[1];
    if (v >= height - 1) {
      return 3 * dominance[height - 1] + dominance[height - 2];
    }
    return dominance[v - 1] + 2 * dominance[v] + dominance[v + 1];
  };

  // The strongest few local maxima that stand above both sides.
  const int max_candidates =
      std::min(kMaxCandidates, std::max(1, options_.max_candidates_per_column));
  int seed_row[kMaxCandidates];
  int seed_contrast[kMaxCandidates];
  int num_seeds = 0;
  // Only tiles whose smoothed maximum reaches the threshold are scanned.
  const int tiles = (height + kTileRows - 1) / kTileRows;
  const StridedColumn tile_max{tile_max_.data() + column, width_};
  for (int tile = 0; tile < tiles; ++tile) {
    if (tile_max[tile] < min_contrast4) continue;
    const int block = std::max(1, tile * kTileRows);
    const int block_end = std::min(height - 1, (tile + 1) * kTileRows);
    // Rolling [1 2 1] sums: previous, current and next row.
    int previous = smoothed_at(block - 1), current = smoothed_at(block);
    for (int v = block; v < block_end; ++v) {
      const int next = v + 2 < height ? dominance[v] + 2 * dominance[v + 1] +
                                            dominance[v + 2]
                                      : smoothed_at(v + 1);
      const int peak = current;
      const bool seed =
          peak >= min_contrast4 && peak > previous && peak >= next;
      previous = current;
      current = next;
      if (!seed) continue;
      const int above = smoothed_at(std::max(0, v - side));
      const int below = smoothed_at(std::min(height - 1, v + side));
      const int contrast = peak - std::max(above, below);
      if (contrast < min_contrast4) continue;
      // Merge with a stronger seed close by (a pink stripe's two D humps).
      bool merged = false;
      for (int i = 0; i < num_seeds; ++i) {
        if (std::abs(seed_row[i] - v) <= half_window + 1) {
          if (contrast > seed_contrast[i]) {
            seed_row[i] = v;
            seed_contrast[i] = contrast;
          }
          merged = true;
          break;
        }
      }
      if (merged) continue;
      if (num_seeds < max_candidates) {
        seed_row[num_seeds] = v;
        seed_contrast[num_seeds] = contrast;
        ++num_seeds;
      } else {
        int weakest = 0;
        for (int i = 1; i < num_seeds; ++i) {
          if (seed_contrast[i] < seed_contrast[weakest]) weakest = i;
        }
        if (contrast > seed_contrast[weakest]) {
          seed_row[weakest] = v;
          seed_contrast[weakest] = contrast;
        }
      }
    }
  }

  int num_valid = 0;
  for (int i = 0; i < num_seeds; ++i) {
    // The profile's peak, amplitude over the local background and width
    // (half-maximum crossings, linearly interpolated) in one signal.
    struct Profile {
      int peak_row = 0;
      double amplitude = 0, left_edge = 0, right_edge = 0;
      bool open = false;
      double Width() const { return right_edge - left_edge; }
    };
    const int seed = seed_row[i];
    // The rows measure() and FitRow() may read.
    FillBrightness(
        column, seed - half_window - side - 2, seed + half_window + side + 2);
    const auto measure = [&](const StridedColumn& signal) {
      Profile p;
      p.peak_row = seed;
      for (int v = std::max(0, seed - half_window);
           v <= std::min(height - 1, seed + half_window);
           ++v) {
        if (signal[v] > signal[p.peak_row]) p.peak_row = v;
      }
      const int peak_row = p.peak_row;
      const int top = std::max(0, peak_row - side);
      const int bottom = std::min(height - 1, peak_row + side);
      const double background = 0.5 * (signal[top] + signal[bottom]);
      p.amplitude = signal[peak_row] - background;
      const double half = background + 0.5 * p.amplitude;
      int left = peak_row;
      while (left > top && signal[left - 1] > half) --left;
      int right = peak_row;
      while (right < bottom && signal[right + 1] > half) ++right;
      p.open =
          (left == top && top > 0) || (right == bottom && bottom < height - 1);
      p.left_edge = left - 0.5;
      p.right_edge = right + 0.5;
      if (left > 0) {
        const double inner = signal[left], outer = signal[left - 1];
        p.left_edge = left - (inner - half) / std::max(1e-9, inner - outer);
      }
      if (right < height - 1) {
        const double inner = signal[right], outer = signal[right + 1];
        p.right_edge = right + (inner - half) / std::max(1e-9, inner - outer);
      }
      return p;
    };
    const auto narrow = [&](const Profile& p) {
      return p.amplitude >= options_.min_contrast && !p.open &&
             p.Width() <= max_width && p.Width() >= options_.min_width_px;
    };
    // Brightness: the stripe's centre even where a saturated core has no
    // colour left. Dominance: free of the surface's brightness, so a faint
    // stripe next to a brighter surface still has a clean profile. Either
    // may pass the width test; a blob or a smear fails both.
    const Profile bright = measure(brightness);
    const bool bright_ok = narrow(bright);
    Profile colour;
    if (!bright_ok) {
      colour = measure(dominance);
      RejectedCandidate reject{column,
                               static_cast<double>(bright.peak_row),
                               RejectedCandidate::kWeak};
      if (bright.amplitude < options_.min_contrast &&
          colour.amplitude < options_.min_contrast) {
        rejected->push_back(reject);
        continue;
      }
      if (!narrow(colour)) {
        reject.reason = RejectedCandidate::kWidth;
        rejected->push_back(reject);
        continue;
      }
    }
    const Profile& shape = bright_ok ? bright : colour;
    const StridedColumn& signal = bright_ok ? brightness : dominance;
    const int peak_row = shape.peak_row;
    const double fwhm = shape.Width();
    const double left_edge = shape.left_edge, right_edge = shape.right_edge;
    double row = peak_row;
    // A rough row for linking; FitRow refines the chosen candidates only.
    if (const bool plateau = peak_row == 0 || peak_row == height - 1 ||
                             signal[peak_row - 1] == signal[peak_row] ||
                             signal[peak_row + 1] == signal[peak_row];
        plateau) {
      row = 0.5 * (left_edge + right_edge);
    } else {
      const double background = signal[peak_row] - shape.amplitude;
      const double a = signal[peak_row - 1] - background;
      const double b = signal[peak_row] - background;
      const double c = signal[peak_row + 1] - background;
      double offset;
      if (a > 0 && c > 0) {
        // Float logs: this row only links columns and is the fallback.
        const double la = std::log(static_cast<float>(a));
        const double lb = std::log(static_cast<float>(b));
        const double lc = std::log(static_cast<float>(c));
        offset = 0.5 * (la - lc) / (la - 2 * lb + lc);
      } else {
        offset = 0.5 * (a - c) / (a - 2 * b + c);
      }
      row = peak_row + std::clamp(offset, -0.5, 0.5);
    }
    const double contrast = seed_contrast[i] / 4.0;
    const double strength =
        1.0 - std::exp(-contrast / (3 * options_.min_contrast));
    const double relative_width2 = (fwhm / max_width) * (fwhm / max_width);
    const double narrowness = 1.0 - relative_width2 * relative_width2;
    const double quality = std::clamp(strength * narrowness, 1e-3, 1.0);
    // Insert by contrast, strongest first.
    Candidate candidate{row, quality, seed_contrast[i], peak_row, fwhm};
    int position = num_valid;
    while (position > 0 &&
           candidates[position - 1].contrast < candidate.contrast) {
      candidates[position] = candidates[position - 1];
      --position;
    }
    candidates[position] = candidate;
    ++num_valid;
  }
  return num_valid;
}

bool StripeDetector::FitRow(
    int column, int centre, double fwhm, double* row, double* row_std) const {
  const int height = height_;
  const StridedColumn dominance{dominance_.data() + column, width_};
  const int laser_channel = options_.color.bgr_channel;
  const bool primary = laser_channel >= 0;
  const int half = std::clamp(static_cast<int>(std::ceil(fwhm)), 2, 6);
  const double relative2 =
      options_.fit_relative_noise * options_.fit_relative_noise;
  // Luma: full resolution in 4:2:0 JPEG (where the colour is smeared over
  // two rows), about a third of the laser's light, half the noise of D.
  const bool luma = use_luma_;
  const double noise_dn =
      luma ? 0.5 * options_.fit_noise_dn : options_.fit_noise_dn;
  const double noise2 = noise_dn * noise_dn;
  const auto signal = [&](int v) -> double {
    if (!luma) return dominance[v];
    const uint8_t* p = image_->ptr<uint8_t>(v) + 3 * column;
    return (29.0 * p[0] + 150.0 * p[1] + 77.0 * p[2]) * (1.0 / 256);
  };
  const auto clipped = [&](int v) {
    const uint8_t* p = image_->ptr<uint8_t>(v) + 3 * column;
    if (luma) {
      // A clipped red blooms into green and blue, so the luma still grows
      // nearly in proportion (slope 0.37 instead of 0.35): only clipped
      // green or blue make a row unusable.
      return std::max(p[0], p[1]) >= options_.saturation_level;
    }
    return primary && p[laser_channel] >= options_.saturation_level;
  };
  for (int iteration = 0; iteration < 2; ++iteration) {
    // Background: a line through two rows each side beyond the window.
    const int top = centre - half - 2, bottom = centre + half + 2;
    if (top < 0 || bottom >= height) return false;
    const double background_top = 0.5 * (signal(top) + signal(top + 1));
    const double background_bottom =
        0.5 * (signal(bottom) + signal(bottom - 1));
    const double slope = (background_bottom - background_top) / (2 * half + 3);
    const double background = 0.5 * (background_top + background_bottom);
    double peak = 0;
    for (int x = -half; x <= half; ++x) {
      peak = std::max(peak, signal(centre + x) - background - slope * x);
    }
    const double floor = std::max(2.0 * options_.fit_noise_dn, 0.05 * peak);
    // Weighted sums for ln y = a + b x + c x^2.
    double s0 = 0, s1 = 0, s2 = 0, s3 = 0, s4 = 0, t0 = 0, t1 = 0, t2 = 0;
    int used = 0, used_above = 0, used_below = 0;
    for (int x = -half; x <= half; ++x) {
      const int v = centre + x;
      if (clipped(v)) continue;
      const double y = signal(v) - background - slope * x;
      if (y <= floor) continue;
      const double w = y * y / (relative2 * y * y + noise2);
      const double l = std::log(static_cast<float>(y));  // float: faster
      const double x2 = double(x) * x;
      s0 += w;
      s1 += w * x;
      s2 += w * x2;
      s3 += w * x2 * x;
      s4 += w * x2 * x2;
      t0 += w * l;
      t1 += w * l * x;
      t2 += w * l * x2;
      ++used;
      used_above += x < 0;
      used_below += x > 0;
    }
    if (used < 3 || used_above == 0 || used_below == 0) return false;
    // Cramer's rule on the 3x3 normal equations.
    const double det = s0 * (s2 * s4 - s3 * s3) - s1 * (s1 * s4 - s3 * s2) +
                       s2 * (s1 * s3 - s2 * s2);
    if (!(std::abs(det) > 1e-12)) return false;
    const double b = (s0 * (t1 * s4 - s3 * t2) - t0 * (s1 * s4 - s3 * s2) +
                      s2 * (s1 * t2 - t1 * s2)) /
                     det;
    const double c = (s0 * (s2 * t2 - t1 * s3) - s1 * (s1 * t2 - t1 * s2) +
                      t0 * (s1 * s3 - s2 * s2)) /
                     det;
    if (!(c < 0)) return false;
    const double offset = -b / (2 * c);
    if (!(std::abs(offset) <= 1.5)) return false;
    if (iteration == 0 && std::abs(offset) > 0.5) {
      // Recentre the window on the fit and fit again.
      centre += static_cast<int>(std::lround(offset));
      continue;
    }
    *row = centre + offset;
    // Delta method on offset = -b / 2c with the (b, c) block of the
    // inverse normal matrix (the weights are inverse variances).
    const double cov_bb = (s0 * s4 - s2 * s2) / det;
    const double cov_bc = -(s0 * s3 - s1 * s2) / det;
    const double cov_cc = (s0 * s2 - s1 * s1) / det;
    const double gb = -1 / (2 * c), gc = b / (2 * c * c);
    const double variance =
        gb * gb * cov_bb + 2 * gb * gc * cov_bc + gc * gc * cov_cc;
    *row_std = std::sqrt(std::max(variance, 1e-6));
    return true;
  }
  return false;
}

namespace {

// Weighted sums of a line fit y = a + b x (weights = 1 / variance).
struct LineSums {
  double w = 0, wx = 0, wxx = 0, wy = 0, wxy = 0, wyy = 0;
  explicit LineSums(const std::array<double, 6>& a)
      : w(a[0]), wx(a[1]), wxx(a[2]), wy(a[3]), wxy(a[4]), wyy(a[5]) {}
  LineSums(
      double w_, double wx_, double wxx_, double wy_, double wxy_, double wyy_)
      : w(w_), wx(wx_), wxx(wxx_), wy(wy_), wxy(wxy_), wyy(wyy_) {}
  LineSums operator-(const LineSums& o) const {
    return {
        w - o.w, wx - o.wx, wxx - o.wxx, wy - o.wy, wxy - o.wxy, wyy - o.wyy};
  }
};

struct LineFit {
  double mean_x = 0, mean_y = 0, slope = 0;
  double chi2 = 0;
  double At(double x) const { return mean_y + slope * (x - mean_x); }
};

bool FitLine(const LineSums& s, LineFit* fit) {
  if (!(s.w > 0)) return false;
  const double sxx = s.wxx - s.wx * s.wx / s.w;
  if (!(sxx > 1e-9 * s.w)) return false;
  const double sxy = s.wxy - s.wx * s.wy / s.w;
  const double syy = s.wyy - s.wy * s.wy / s.w;
  fit->mean_x = s.wx / s.w;
  fit->mean_y = s.wy / s.w;
  fit->slope = sxy / sxx;
  fit->chi2 = std::max(0.0, syy - sxy * fit->slope);
  return true;
}

// The variance of a weighted line's value at x.
double VarianceAt(const LineSums& s, double x) {
  const double sxx = s.wxx - s.wx * s.wx / s.w;
  const double dx = x - s.wx / s.w;
  return 1 / s.w + dx * dx / sxx;
}

}  // namespace

void StripeDetector::SmoothAlongStripe(StripeDetections* result) const {
  const int half = options_.smoothing_half_columns;
  std::vector<StripeDetection>& detections = result->detections;
  if (half <= 0 || detections.size() < 3) return;
  const double max_step =
      options_.max_row_step_px * height_ / options_.reference_height_px;
  const double max_z = options_.smoothing_max_residual_sigmas;
  // Two passes: the first drops columns that no line through their
  // neighbours supports (a profile mixing two surfaces at a depth edge),
  // the second replaces each row by its best-supported line's value.
  for (int pass = 0; pass < 2; ++pass) {
    const int n = static_cast<int>(detections.size());
    if (n < 3) return;
    // Runs: columns at most one apart linked row to row.
    const int max_gap = 2;
    run_start_.assign(n, 0);
    for (int i = 1; i < n; ++i) {
      const int gap = detections[i].column - detections[i - 1].column;
      const bool linked =
          gap <= max_gap &&
          std::abs(detections[i].v - detections[i - 1].v) <= max_step * gap;
      run_start_[i] = linked ? run_start_[i - 1] : i;
    }
    // The fits' standard deviations, scaled so that second differences
    // along the stripe have unit spread (robust: median absolute value).
    z_scratch_.clear();
    for (int i = 1; i + 1 < n; ++i) {
      if (run_start_[i + 1] != run_start_[i - 1] ||
          detections[i + 1].column - detections[i - 1].column != 2) {
        continue;
      }
      const double d2 =
          detections[i - 1].v - 2 * detections[i].v + detections[i + 1].v;
      const double var = row_stds_[i - 1] * row_stds_[i - 1] +
                         4 * row_stds_[i] * row_stds_[i] +
                         row_stds_[i + 1] * row_stds_[i + 1];
      z_scratch_.push_back(std::abs(d2) / std::sqrt(var));
    }
    double scale = 1.0;
    if (z_scratch_.size() >= 10) {
      scale = std::clamp(1.4826 * UpperMedianInPlace(&z_scratch_), 0.5, 4.0);
    }
    // Prefix sums, x and y relative to each run's first column.
    prefix_.assign(n + 1, {0, 0, 0, 0, 0, 0});
    const auto window_sums = [&](int a, int b) {
      return LineSums(prefix_[b + 1]) - LineSums(prefix_[a]);
    };
    weights_.resize(n);
    for (int i = 0; i < n; ++i) {
      const StripeDetection& origin = detections[run_start_[i]];
      const double sigma = scale * row_stds_[i];
      const double w = 1 / (sigma * sigma);
      const double x = detections[i].column - origin.column;
      const double y = detections[i].v - origin.v;
      weights_[i] = w;
      const std::array<double, 6>& p = prefix_[i];
      prefix_[i + 1] = {p[0] + w,
                        p[1] + w * x,
                        p[2] + w * x * x,
                        p[3] + w * y,
                        p[4] + w * x * y,
                        p[5] + w * y * y};
    }
    smoothed_rows_.assign(n, 0);
    keep_.assign(n, 1);
    int run_end = 0;
    for (int i = 0; i < n; ++i) {
      const int first = run_start_[i];
      if (i >= run_end) {
        run_end = i + 1;
        while (run_end < n && run_start_[run_end] == first) ++run_end;
      }
      const int last = run_end - 1;
      const StripeDetection& origin = detections[first];
      const double xi = detections[i].column - origin.column;
      smoothed_rows_[i] = detections[i].v;
      if (last - first + 1 < 3) continue;
      // A window [a, b] is consistent when its chi-square and each
      // normalised residual are plausible; the consistent window with the
      // smallest variance at i wins (symmetric where the line is clean,
      // one-sided at a corner or a small jump).
      const auto consistent = [&](int a, int b, LineFit* fit) {
        if (b - a + 1 < 3) return false;
        const LineSums sums = window_sums(a, b);
        if (!FitLine(sums, fit)) return false;
        const int dof = b - a - 1;
        if (fit->chi2 > dof + 3 * std::sqrt(2.0 * dof) + 1) return false;
        for (int j = a; j <= b; ++j) {
          const double r = detections[j].v - origin.v -
                           fit->At(detections[j].column - origin.column);
          if (r * r * weights_[j] > max_z * max_z) return false;
        }
        return true;
      };
      const int reach_before = std::min(half, i - first);
      const int reach_after = std::min(half, last - i);
      LineFit fit;
      bool found = consistent(i - reach_before, i + reach_after, &fit);
      if (!found) {
        double best_variance = std::numeric_limits<double>::infinity();
        for (int reach = half; reach >= 1; --reach) {
          const int before = std::min(reach, reach_before);
          const int after = std::min(reach, reach_after);
          const int windows[3][2] = {
              {i - before, i + after}, {i - before, i}, {i, i + after}};
          for (const auto& window : windows) {
            LineFit candidate;
            if (!consistent(window[0], window[1], &candidate)) continue;
            const double variance =
                VarianceAt(window_sums(window[0], window[1]), xi);
            if (variance < best_variance) {
              best_variance = variance;
              found = true;
              fit = candidate;
            }
          }
        }
      }
      if (!found) {
        keep_[i] = 0;
        continue;
      }
      smoothed_rows_[i] = origin.v + fit.At(xi);
    }
    if (pass == 0) {
      if (std::find(keep_.begin(), keep_.end(), 0) == keep_.end()) {
        // Nothing dropped: the second pass would repeat this one.
        for (int i = 0; i < n; ++i) detections[i].v = smoothed_rows_[i];
        return;
      }
      // Drop the unsupported columns; the second pass smooths the rest.
      int kept = 0;
      for (int i = 0; i < n; ++i) {
        if (!keep_[i]) {
          result->rejected.push_back({detections[i].column,
                                      detections[i].v,
                                      RejectedCandidate::kContinuity});
          continue;
        }
        detections[kept] = detections[i];
        row_stds_[kept] = row_stds_[i];
        ++kept;
      }
      detections.resize(kept);
      row_stds_.resize(kept);
      continue;
    }
    for (int i = 0; i < n; ++i) detections[i].v = smoothed_rows_[i];
  }
}

bool StripeDetector::ChromaLooksSubsampled() const {
  // The stripe's sharpness across rows in the dominance vs the luma: with
  // full chroma the dominance's curvature at the peak is about 2.7 times
  // the luma's (it carries all of the laser's light, the luma a third);
  // 4:2:0 chroma smears the dominance over two rows.
  double dominance_curvature = 0, luma_curvature = 0;
  int count = 0;
  for (int column = 0; column < width_; ++column) {
    if (chosen_[column] < 0 || !accepted_[column]) continue;
    const int v =
        candidates_[column * kMaxCandidates + chosen_[column]].peak_row;
    if (v < 1 || v + 1 >= height_) continue;
    // Saturated cores (a pink stripe) have no colour peak.
    bool saturated = false;
    for (int row = v - 1; row <= v + 1; ++row) {
      const uint8_t* p = image_->ptr<uint8_t>(row) + 3 * column;
      saturated |= std::max({p[0], p[1], p[2]}) >= options_.saturation_level;
    }
    if (saturated) continue;
    const StridedColumn dominance{dominance_.data() + column, width_};
    const auto luma = [&](int row) {
      const uint8_t* p = image_->ptr<uint8_t>(row) + 3 * column;
      return (29.0 * p[0] + 150.0 * p[1] + 77.0 * p[2]) * (1.0 / 256);
    };
    dominance_curvature +=
        std::abs(dominance[v - 1] - 2 * dominance[v] + dominance[v + 1]);
    luma_curvature += std::abs(luma(v - 1) - 2 * luma(v) + luma(v + 1));
    ++count;
  }
  if (count < options_.min_segment_columns) return false;
  return dominance_curvature <
         options_.subsampled_chroma_ratio * luma_curvature;
}

void StripeDetector::Detect(const cv::Mat& bgr,
                            StripeDetections* result) const {
  result->detections.clear();
  result->rejected.clear();
  if (bgr.empty() || bgr.type() != CV_8UC3 || bgr.rows < 3) return;
  image_ = &bgr;
  ComputeSignals(bgr);
  row_stds_.clear();
  for (int column = 0; column < width_; ++column) {
    Candidate* candidates = candidates_.data() + column * kMaxCandidates;
    num_candidates_[column] =
        DetectColumn(column, candidates, &result->rejected);
    chosen_[column] = num_candidates_[column] > 0 ? 0 : -1;
    accepted_[column] = 0;
  }
  const auto row_of = [&](int column) {
    return candidates_[column * kMaxCandidates + chosen_[column]].v;
  };
  // Link neighbouring columns; runs shorter than min_segment_columns are
  // speckle or distractors.
  const double max_step =
      options_.max_row_step_px * height_ / options_.reference_height_px;
  int start = 0;
  while (start < width_) {
    if (chosen_[start] < 0) {
      ++start;
      continue;
    }
    int end = start + 1;
    while (end < width_ && chosen_[end] >= 0 &&
           std::abs(row_of(end) - row_of(end - 1)) <= max_step) {
      ++end;
    }
    if (end - start >= options_.min_segment_columns) {
      for (int column = start; column < end; ++column) accepted_[column] = 1;
    }
    start = end;
  }
  // Grow the accepted runs through columns where a stronger distractor won:
  // take the candidate that continues the neighbour's row, if any.
  const auto extend = [&](int column, int neighbour) {
    if (accepted_[column] || !accepted_[neighbour]) return;
    const double target = row_of(neighbour);
    const Candidate* candidates = candidates_.data() + column * kMaxCandidates;
    for (int i = 0; i < num_candidates_[column]; ++i) {
      if (std::abs(candidates[i].v - target) <= max_step) {
        chosen_[column] = i;
        accepted_[column] = 2;
        return;
      }
    }
  };
  for (int column = 1; column < width_; ++column) extend(column, column - 1);
  for (int column = width_ - 2; column >= 0; --column) {
    extend(column, column + 1);
  }
  use_luma_ = options_.fit_signal == StripeDetectorOptions::kLuma;
  if (options_.fit_signal == StripeDetectorOptions::kAuto) {
    use_luma_ = ChromaLooksSubsampled();
  }
  for (int column = 0; column < width_; ++column) {
    if (chosen_[column] < 0) continue;
    const Candidate& c = candidates_[column * kMaxCandidates + chosen_[column]];
    if (accepted_[column]) {
      double row = c.v, row_std = kFallbackRowStd;
      if (!FitRow(column, c.peak_row, c.fwhm, &row, &row_std)) {
        row = c.v;
        row_std = kFallbackRowStd;
      }
      result->detections.push_back(
          {column, static_cast<double>(column), row, c.quality});
      row_stds_.push_back(row_std);
    } else {
      result->rejected.push_back({column, c.v, RejectedCandidate::kContinuity});
    }
    // The other valid candidates lost to the chosen one.
    const Candidate* all = candidates_.data() + column * kMaxCandidates;
    for (int i = 0; i < num_candidates_[column]; ++i) {
      if (i != chosen_[column]) {
        result->rejected.push_back(
            {column, all[i].v, RejectedCandidate::kContinuity});
      }
    }
  }
  SmoothAlongStripe(result);
}

}  // namespace stripeslam
