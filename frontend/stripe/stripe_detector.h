#pragma once

#include <opencv2/core.hpp>

#include <array>
#include <cstdint>
#include <string>
#include <vector>

namespace stripeslam {

// The laser's colour as laser0/sensor.yaml names it: red, green, blue, or a
// hue in degrees (0 red, 120 green, 240 blue).
struct LaserColor {
  int bgr_channel = 2;  // 0, 1, 2 for a primary colour; -1 for a hue
  double hue_degrees = 0;

  // Throws std::invalid_argument for anything else.
  static LaserColor Parse(const std::string& text);
};

struct StripeDetectorOptions {
  LaserColor color;
  // Colour dominance of a stripe over its surroundings, grey levels: weaker
  // peaks are noise or texture.
  double min_contrast = 10.0;
  // Widest stripe (full width at half maximum) at reference_height_px
  // rows; wider profiles are blobs or blur smears. Scaled with the height.
  double max_width_px = 5.0;
  // Narrowest: a single hot pixel has a width of 1 (speckle).
  double min_width_px = 1.1;
  double reference_height_px = 160.0;
  // Continuity: neighbouring columns of one stripe differ by at most this
  // many rows (at reference_height_px), and a run of linked columns shorter
  // than min_segment_columns is speckle.
  double max_row_step_px = 2.0;
  int min_segment_columns = 4;
  int max_candidates_per_column = 4;
  // Subpixel row: a weighted Gaussian fit (least squares on the log of
  // the background-subtracted colour dominance, clipped pixels left out).
  // Each row's weight is 1 / var(log), var(log) = relative_noise^2 +
  // (noise_dn / value)^2: laser speckle is relative, sensor noise absolute.
  double fit_relative_noise = 0.2;
  double fit_noise_dn = 3.0;
  // The signal of the subpixel fit: the colour dominance (best with full
  // chroma: PNG, raw) or the luma (JPEG with 4:2:0 chroma, where the
  // colour is smeared over two rows; the colour still selects the rows).
  // kAuto: the luma when the dominance's peak is less than
  // subsampled_chroma_ratio times as sharp as the luma's, over the frame.
  enum FitSignal : uint8_t { kDominance, kLuma, kAuto };
  FitSignal fit_signal = kAuto;
  double subsampled_chroma_ratio = 1.8;
  // Laser-channel values at or above this are clipped.
  int saturation_level = 250;
  // Along the stripe: each row is replaced by the value of a weighted line
  // through up to this many linked columns each side (averaging speckle,
  // which is independent per pixel). The window is the one with the
  // smallest variance among those whose rows all lie within
  // smoothing_max_residual_sigmas of their line (one-sided at a corner or
  // a depth edge); a column that no such window of 3+ columns supports is
  // dropped (a profile mixing two surfaces). 0: off.
  int smoothing_half_columns = 8;
  double smoothing_max_residual_sigmas = 3.5;
};

// The stripe in one image column: (u, v) in pixels (u = column), quality in
// (0, 1] from the contrast and the profile's width.
struct StripeDetection {
  int column = 0;
  double u = 0, v = 0;
  double quality = 0;
};

// A peak that was not taken, kept for overlays and diagnostics.
struct RejectedCandidate {
  enum Reason : uint8_t { kWeak, kWidth, kContinuity };
  int column = 0;
  double v = 0;
  Reason reason = kWeak;
};

struct StripeDetections {
  std::vector<StripeDetection> detections;  // sorted by column
  std::vector<RejectedCandidate> rejected;
};

// Finds the laser stripe per image column of a BGR image, to subpixel rows.
//
// A row-major pass computes the colour dominance D = laser channel -
// max(other channels) (or the projection on the laser's hue minus the
// off-hue chroma); the brightness S = laser channel + max(other channels)
// is read near candidates only. D finds candidates: local maxima
// of D smoothed [1 2 1] that rise above D on both sides (so the edge of a
// red region is not a stripe). S shapes them: a red stripe and a pink,
// saturated one (white core, red halo: D dips in the middle, S does not)
// both peak in S at the centre. A candidate passes when its profile in S
// or in D is narrow (a faint stripe beside a brighter surface is clean in
// D); profiles wider than max_width_px in both are rejected (blobs,
// smears); so are runs of columns that do not link to enough neighbours
// (speckle, scattered distractors). The chosen candidate's row is a
// weighted Gaussian fit (least squares on the log of D, or of the luma for
// 4:2:0 JPEG, above a linear background, clipped rows left out; 3-point or
// half-maximum midpoint as fallback) with its variance, then a weighted
// line along the stripe over up to smoothing_half_columns linked columns
// each side (averages speckle, which is independent per pixel; one-sided
// at corners and depth edges; columns no line supports are dropped).
//
// Reuses internal buffers: one detector per thread.
class StripeDetector {
 public:
  explicit StripeDetector(StripeDetectorOptions options = {});

  const StripeDetectorOptions& options() const { return options_; }

  // `bgr` is 8-bit, 3 channels, any size.
  void Detect(const cv::Mat& bgr, StripeDetections* result) const;
  StripeDetections Detect(const cv::Mat& bgr) const {
    StripeDetections result;
    Detect(bgr, &result);
    return result;
  }

 private:
  struct Candidate {
    double v = 0;  // rough (3-point) row; the fit refines the chosen one
    double quality = 0;
    int contrast = 0;
    int peak_row = 0;
    double fwhm = 0;
  };
  void ComputeSignals(const cv::Mat& bgr) const;
  // Whether the chosen rows look like 4:2:0 chroma (see fit_signal).
  bool ChromaLooksSubsampled() const;
  mutable bool use_luma_ = false;
  // Primary colours: the brightness of rows [first_row, last_row] of one
  // column, read from the image (only near candidates).
  void FillBrightness(int column, int first_row, int last_row) const;
  // The weighted Gaussian fit around `centre` of one column; false when
  // too few rows are usable (then the caller falls back).
  // `row_std`: the fit's standard deviation (pixels).
  bool FitRow(
      int column, int centre, double fwhm, double* row, double* row_std) const;
  static constexpr double kFallbackRowStd = 0.5;
  // Along-stripe line fit over the accepted columns (see the options).
  void SmoothAlongStripe(StripeDetections* result) const;
  // Stores the column's valid candidates, strongest first, and returns
  // their number; appends the invalid ones to `rejected`.
  int DetectColumn(int column,
                   Candidate* candidates,
                   std::vector<RejectedCandidate>* rejected) const;
  static constexpr int kMaxCandidates = 8;

  StripeDetectorOptions options_;
  // Scratch, sized on first use for an image size.
  mutable int width_ = 0, height_ = 0;
  mutable std::vector<int16_t> dominance_;   // row-major, height x width
  mutable std::vector<int16_t> brightness_;  // filled near candidates
  // Per column and tile of kTileRows rows: the largest dominance.
  static constexpr int kTileRows = 8;
  mutable std::vector<int16_t> tile_max_;      // tile-major, then column
  mutable std::vector<cv::Mat> planes_;        // B, G, R
  mutable const cv::Mat* image_ = nullptr;     // during Detect
  mutable std::vector<Candidate> candidates_;  // kMaxCandidates per column
  mutable std::vector<int> num_candidates_;
  mutable std::vector<int> chosen_;  // per column: candidate index or -1
  mutable std::vector<uint8_t> accepted_;
  mutable std::vector<double> smoothed_rows_;
  mutable std::vector<double> row_stds_;  // per detection
  mutable std::vector<int> run_start_;
  mutable std::vector<double> z_scratch_, weights_;
  mutable std::vector<std::array<double, 6>> prefix_;  // line-fit sums
  mutable std::vector<uint8_t> keep_;
};

}  // namespace stripeslam
