#pragma once

#include "calibration/disparity_table.h"

#include <string>
#include <vector>

namespace stripeslam {

// The thesis's calibration data (Appendix C): at each known range, the
// stripe's whole-pixel distance from the horizon in several trials.
struct DisparityObservation {
  double range_m = 0;
  std::vector<double> pixels;
  int line = 0;
};

// Reads stripe_disparity_table.csv (#distance_mm, px_trial1.., px_mean,
// px_std; the mean and std columns are recomputed, not trusted).
std::vector<DisparityObservation> ReadDisparityCsv(const std::string& path);

// Per calibration distance: how far each method's range estimates from the
// trials' pixels land from the true range (RMS over the trials, mm).
struct DisparityFitRow {
  double range_m = 0;
  double mean_pixel = 0;
  double model_pixel = 0;
  double model_rms_mm = 0;       // the fitted curve
  double lookup_rms_mm = 0;      // the thesis's nearest whole-pixel lookup
  double model_holdout_mm = 0;   // curve fitted without this distance
  double lookup_holdout_mm = 0;  // table built without this distance
};

struct DisparityFit {
  DisparityCurve curve;
  std::vector<DisparityFitRow> rows;
  double model_rms_mm = 0, lookup_rms_mm = 0;  // over all trials
  double model_holdout_rms_mm = 0, lookup_holdout_rms_mm = 0;
};

// Fits the inverse-range curve to every trial pixel (least squares in
// pixels, Ceres) and compares it with the thesis's lookup. Throws
// InputError(path, ...) with fewer than 3 distances or a flat table.
DisparityFit FitDisparityCurve(const std::vector<DisparityObservation>& data,
                               const std::string& path);

// The thesis's lookup: the table's range whose rounded mean pixel is
// nearest to `pixel` (the mean of the ranges that share it).
double LookupRange(const std::vector<std::pair<double, double>>& lookup,
                   double pixel);

std::string FormatDisparityReport(const DisparityFit& fit);

}  // namespace stripeslam
