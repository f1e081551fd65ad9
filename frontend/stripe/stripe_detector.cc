#include "frontend/stripe/stripe_detector.h"

#include <algorithm>
#include <cmath>
#include <cstdlib>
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

StripeDetector::StripeDetector(StripeDetectorOptions options)
    : options_(options) {}

void StripeDetector::ComputeSignals(const cv::Mat& bgr) const {
  const int width = bgr.cols, height = bgr.rows;
  if (width != width_ || height != height_) {
    width_ = width;
    height_ = height;
    dominance_.assign(static_cast<size_t>(width) * height, 0);
    brightness_.assign(static_cast<size_t>(width) * height, 0);
    smoothed_.assign(height, 0);
    candidates_.assign(static_cast<size_t>(width) * kMaxCandidates,
                       Candidate());
    num_candidates_.assign(width, 0);
    chosen_.assign(width, -1);
    accepted_.assign(width, 0);
  }
  const int channel = options_.color.bgr_channel;
  // Row-major read, column-major write: the column loop then streams.
  if (channel >= 0) {
    const int other_a = (channel + 1) % 3, other_b = (channel + 2) % 3;
    for (int v = 0; v < height; ++v) {
      const uint8_t* pixel = bgr.ptr<uint8_t>(v);
      int16_t* dominance = dominance_.data() + v;
      int16_t* brightness = brightness_.data() + v;
      for (int u = 0; u < width; ++u, pixel += 3) {
        const int laser = pixel[channel];
        const int other = std::max(pixel[other_a], pixel[other_b]);
        dominance[static_cast<size_t>(u) * height] =
            static_cast<int16_t>(laser - other);
        brightness[static_cast<size_t>(u) * height] =
            static_cast<int16_t>(laser + other);
      }
    }
    return;
  }
  // A hue: opponent axes a = 2R - G - B, b = sqrt(3) (G - B); dominance is
  // the chroma along the hue minus the chroma across it (fixed point).
  const double hue = options_.color.hue_degrees * 3.14159265358979323846 / 180;
  const int along_a = static_cast<int>(std::lround(256 * std::cos(hue)));
  const int along_b =
      static_cast<int>(std::lround(256 * std::sin(hue) * std::sqrt(3.0)));
  const int across_a = static_cast<int>(std::lround(-256 * std::sin(hue)));
  const int across_b =
      static_cast<int>(std::lround(256 * std::cos(hue) * std::sqrt(3.0)));
  for (int v = 0; v < height; ++v) {
    const uint8_t* pixel = bgr.ptr<uint8_t>(v);
    int16_t* dominance = dominance_.data() + v;
    int16_t* brightness = brightness_.data() + v;
    for (int u = 0; u < width; ++u, pixel += 3) {
      const int b = pixel[0], g = pixel[1], r = pixel[2];
      const int a2 = 2 * r - g - b, b2 = g - b;
      const int along = along_a * a2 + along_b * b2;
      const int across = std::abs(across_a * a2 + across_b * b2);
      dominance[static_cast<size_t>(u) * height] =
          static_cast<int16_t>((along - across) / 512);
      brightness[static_cast<size_t>(u) * height] =
          static_cast<int16_t>((r + g + b) * 2 / 3);
    }
  }
}

int StripeDetector::DetectColumn(
    int column,
    Candidate* candidates,
    std::vector<RejectedCandidate>* rejected) const {
  const int height = height_;
  const int16_t* dominance =
      dominance_.data() + static_cast<size_t>(column) * height;
  const int16_t* brightness =
      brightness_.data() + static_cast<size_t>(column) * height;
  const double scale = height / options_.reference_height_px;
  const double max_width = options_.max_width_px * scale;
  const int half_window = static_cast<int>(std::ceil(max_width * 0.5));
  const int side = static_cast<int>(std::ceil(max_width)) + 1;
  const int min_contrast4 = static_cast<int>(4 * options_.min_contrast);

  int32_t* smoothed = smoothed_.data();
  smoothed[0] = 3 * dominance[0] + dominance[1];
  for (int v = 1; v + 1 < height; ++v) {
    smoothed[v] = dominance[v - 1] + 2 * dominance[v] + dominance[v + 1];
  }
  smoothed[height - 1] = 3 * dominance[height - 1] + dominance[height - 2];

  // The strongest few local maxima that stand above both sides.
  const int max_candidates =
      std::min(kMaxCandidates, std::max(1, options_.max_candidates_per_column));
  int seed_row[kMaxCandidates];
  int seed_contrast[kMaxCandidates];
  int num_seeds = 0;
  for (int v = 1; v + 1 < height; ++v) {
    const int32_t peak = smoothed[v];
    if (peak < min_contrast4 || peak <= smoothed[v - 1] ||
        peak < smoothed[v + 1]) {
      continue;
    }
    const int32_t above = smoothed[std::max(0, v - side)];
    const int32_t below = smoothed[std::min(height - 1, v + side)];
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
    const auto measure = [&](const int16_t* signal) {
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
    const Profile colour = measure(dominance);
    RejectedCandidate reject{
        column, static_cast<double>(bright.peak_row), RejectedCandidate::kWeak};
    if (bright.amplitude < options_.min_contrast &&
        colour.amplitude < options_.min_contrast) {
      rejected->push_back(reject);
      continue;
    }
    const bool bright_ok = narrow(bright);
    if (!bright_ok && !narrow(colour)) {
      reject.reason = RejectedCandidate::kWidth;
      rejected->push_back(reject);
      continue;
    }
    const Profile& shape = bright_ok ? bright : colour;
    const int16_t* signal = bright_ok ? brightness : dominance;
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
        const double la = std::log(a), lb = std::log(b), lc = std::log(c);
        offset = 0.5 * (la - lc) / (la - 2 * lb + lc);
      } else {
        offset = 0.5 * (a - c) / (a - 2 * b + c);
      }
      row = peak_row + std::clamp(offset, -0.5, 0.5);
    }
    const double contrast = seed_contrast[i] / 4.0;
    const double strength =
        1.0 - std::exp(-contrast / (3 * options_.min_contrast));
    const double narrowness = 1.0 - std::pow(fwhm / max_width, 4);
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

bool StripeDetector::FitRow(int column,
                            int centre,
                            double fwhm,
                            double* row) const {
  const int height = height_;
  const int16_t* dominance =
      dominance_.data() + static_cast<size_t>(column) * height;
  const int16_t* brightness =
      brightness_.data() + static_cast<size_t>(column) * height;
  const bool primary = options_.color.bgr_channel >= 0;
  const int half = std::clamp(static_cast<int>(std::ceil(fwhm)), 2, 6);
  const double relative2 =
      options_.fit_relative_noise * options_.fit_relative_noise;
  const double noise2 = options_.fit_noise_dn * options_.fit_noise_dn;
  for (int iteration = 0; iteration < 2; ++iteration) {
    // Background: a line through two rows each side beyond the window.
    const int top = centre - half - 2, bottom = centre + half + 2;
    if (top < 0 || bottom >= height) return false;
    const double background_top = 0.5 * (dominance[top] + dominance[top + 1]);
    const double background_bottom =
        0.5 * (dominance[bottom] + dominance[bottom - 1]);
    const double slope = (background_bottom - background_top) / (2 * half + 3);
    const double background = 0.5 * (background_top + background_bottom);
    double peak = 0;
    for (int x = -half; x <= half; ++x) {
      peak = std::max(peak, dominance[centre + x] - background - slope * x);
    }
    const double floor = std::max(2.0 * options_.fit_noise_dn, 0.05 * peak);
    // Weighted sums for ln y = a + b x + c x^2.
    double s0 = 0, s1 = 0, s2 = 0, s3 = 0, s4 = 0, t0 = 0, t1 = 0, t2 = 0;
    int used = 0, used_above = 0, used_below = 0;
    for (int x = -half; x <= half; ++x) {
      const int v = centre + x;
      // Primary colours: laser channel = (S + D) / 2.
      if (primary &&
          brightness[v] + dominance[v] >= 2 * options_.saturation_level) {
        continue;
      }
      const double y = dominance[v] - background - slope * x;
      if (y <= floor) continue;
      const double w = y * y / (relative2 * y * y + noise2);
      const double l = std::log(y);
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
    return true;
  }
  return false;
}

void StripeDetector::SmoothAlongStripe(StripeDetections* result) const {
  const int half = options_.smoothing_half_columns;
  std::vector<StripeDetection>& detections = result->detections;
  const int n = static_cast<int>(detections.size());
  if (half <= 0 || n < 3) return;
  const double max_step =
      options_.max_row_step_px * height_ / options_.reference_height_px;
  smoothed_rows_.resize(n);
  for (int i = 0; i < n; ++i) {
    smoothed_rows_[i] = detections[i].v;
    // Neighbours: consecutive columns, linked row to row.
    int first = i, last = i;
    while (first > 0 && i - first < half &&
           detections[first - 1].column == detections[first].column - 1 &&
           std::abs(detections[first - 1].v - detections[first].v) <=
               max_step) {
      --first;
    }
    while (last + 1 < n && last - i < half &&
           detections[last + 1].column == detections[last].column + 1 &&
           std::abs(detections[last + 1].v - detections[last].v) <= max_step) {
      ++last;
    }
    // Symmetric about i, so the line's value at i is unbiased on a curve's
    // straight stretches. The reach shrinks until the neighbours lie on
    // one line (a small jump at a depth edge or a corner stays out).
    const double tolerance = options_.smoothing_max_residual_px;
    double intercept = detections[i].v;
    for (int reach = std::min(i - first, last - i); reach > 0; --reach) {
      const auto fit = [&](bool with_centre, double* a, double* b) {
        double sx = 0, sy = 0, sxx = 0, sxy = 0, count = 0;
        for (int j = i - reach; j <= i + reach; ++j) {
          if (j == i && !with_centre) continue;
          const double x = j - i, y = detections[j].v;
          sx += x;
          sy += y;
          sxx += x * x;
          sxy += x * y;
          count += 1;
        }
        *b = (count * sxy - sx * sy) / (count * sxx - sx * sx);
        *a = (sy - *b * sx) / count;
      };
      double a, b;
      fit(false, &a, &b);
      bool straight = std::abs(detections[i].v - a) <= 2 * tolerance;
      for (int j = i - reach; j <= i + reach && straight; ++j) {
        straight = std::abs(detections[j].v - (a + b * (j - i))) <=
                   (j == i ? 2 * tolerance : tolerance);
      }
      if (!straight) continue;
      fit(true, &a, &b);
      intercept = a;
      break;
    }
    smoothed_rows_[i] = intercept;
  }
  for (int i = 0; i < n; ++i) detections[i].v = smoothed_rows_[i];
}

void StripeDetector::Detect(const cv::Mat& bgr,
                            StripeDetections* result) const {
  result->detections.clear();
  result->rejected.clear();
  if (bgr.empty() || bgr.type() != CV_8UC3 || bgr.rows < 3) return;
  ComputeSignals(bgr);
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
  for (int column = 0; column < width_; ++column) {
    if (chosen_[column] < 0) continue;
    const Candidate& c = candidates_[column * kMaxCandidates + chosen_[column]];
    if (accepted_[column]) {
      double row = c.v;
      if (!FitRow(column, c.peak_row, c.fwhm, &row)) row = c.v;
      result->detections.push_back(
          {column, static_cast<double>(column), row, c.quality});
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
