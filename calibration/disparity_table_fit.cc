#include "calibration/disparity_table_fit.h"

#include "frontend/io/csv_reader.h"
#include "frontend/io/input_error.h"

#include <ceres/ceres.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <map>
#include <sstream>

namespace stripeslam {
namespace {

// Residual of one trial, in pixels:
//   r = p_observed - (a + b / (range + c))
struct DisparityResidual {
  DisparityResidual(double range_m, double pixel)
      : range_m_(range_m), pixel_(pixel) {}

  template <typename T>
  bool operator()(const T* const abc, T* residual) const {
    residual[0] = T(pixel_) - (abc[0] + abc[1] / (T(range_m_) + abc[2]));
    return true;
  }

  static ceres::CostFunction* Create(double range_m, double pixel) {
    return new ceres::AutoDiffCostFunction<DisparityResidual, 1, 3>(
        new DisparityResidual(range_m, pixel));
  }

 private:
  double range_m_, pixel_;
};

struct CurveFit {
  double abc[3] = {0, 0, 0};
  double cost = std::numeric_limits<double>::infinity();
};

// Fits the curve to the observations except the one at `skip` (-1: none).
CurveFit Fit(const std::vector<DisparityObservation>& data, int skip) {
  double min_range = std::numeric_limits<double>::infinity();
  for (int i = 0; i < static_cast<int>(data.size()); ++i) {
    if (i != skip) min_range = std::min(min_range, data[i].range_m);
  }
  CurveFit best;
  // A few starting offsets: the cost is shallow along c.
  for (double c0 : {0.0, 0.1, 0.3}) {
    // With c fixed the model is linear in (a, b).
    double s1 = 0, sx = 0, sxx = 0, sy = 0, sxy = 0;
    for (int i = 0; i < static_cast<int>(data.size()); ++i) {
      if (i == skip) continue;
      const double x = 1.0 / (data[i].range_m + c0);
      for (double p : data[i].pixels) {
        s1 += 1;
        sx += x;
        sxx += x * x;
        sy += p;
        sxy += x * p;
      }
    }
    const double det = s1 * sxx - sx * sx;
    if (std::abs(det) < 1e-12) continue;
    CurveFit fit;
    fit.abc[1] = (s1 * sxy - sx * sy) / det;
    fit.abc[0] = (sy - fit.abc[1] * sx) / s1;
    fit.abc[2] = c0;
    ceres::Problem problem;
    for (int i = 0; i < static_cast<int>(data.size()); ++i) {
      if (i == skip) continue;
      for (double p : data[i].pixels) {
        problem.AddResidualBlock(
            DisparityResidual::Create(data[i].range_m, p), nullptr, fit.abc);
      }
    }
    // The camera sits a little behind or ahead of the range's origin;
    // keep the depth positive over the data.
    problem.SetParameterLowerBound(fit.abc, 2, -0.9 * min_range);
    problem.SetParameterUpperBound(fit.abc, 2, 2.0);
    ceres::Solver::Options options;
    options.max_num_iterations = 200;
    options.function_tolerance = 1e-12;
    options.parameter_tolerance = 1e-12;
    ceres::Solver::Summary summary;
    ceres::Solve(options, &problem, &summary);
    fit.cost = summary.final_cost;
    if (fit.cost < best.cost) best = fit;
  }
  return best;
}

std::vector<std::pair<double, double>> BuildLookup(
    const std::vector<DisparityObservation>& data, int skip) {
  std::vector<std::pair<double, double>> lookup;
  for (int i = 0; i < static_cast<int>(data.size()); ++i) {
    if (i == skip) continue;
    double mean = 0;
    for (double p : data[i].pixels) mean += p;
    mean /= data[i].pixels.size();
    lookup.emplace_back(std::round(mean), data[i].range_m);
  }
  return lookup;
}

double CurveRange(const DisparityCurve& curve, double pixel) {
  const auto range = curve.RangeAt(pixel);
  // Beyond the asymptote the curve says "far": clamp to the calibrated
  // interval, as a lookup would.
  if (!range) return curve.max_range_m;
  return std::clamp(*range, curve.min_range_m, curve.max_range_m);
}

double RmsMm(const std::vector<double>& estimates, double truth_m) {
  double sum = 0;
  for (double e : estimates) sum += (e - truth_m) * (e - truth_m);
  return 1e3 * std::sqrt(sum / estimates.size());
}

}  // namespace

double LookupRange(const std::vector<std::pair<double, double>>& lookup,
                   double pixel) {
  double best_gap = std::numeric_limits<double>::infinity();
  for (const auto& entry : lookup) {
    best_gap = std::min(best_gap, std::abs(entry.first - std::round(pixel)));
  }
  double sum = 0;
  int count = 0;
  for (const auto& entry : lookup) {
    if (std::abs(entry.first - std::round(pixel)) == best_gap) {
      sum += entry.second;
      ++count;
    }
  }
  return count ? sum / count : 0;
}

std::vector<DisparityObservation> ReadDisparityCsv(const std::string& path) {
  const CsvFile csv = ReadCsvFile(path);
  if (csv.header.empty() || csv.header[0] != "distance_mm") {
    throw InputError(path,
                     1,
                     "the header must start with distance_mm, then "
                     "px_trial1, px_trial2, ...");
  }
  std::vector<int> trial_columns;
  for (size_t j = 1; j < csv.header.size(); ++j) {
    if (csv.header[j].rfind("px_trial", 0) == 0) {
      trial_columns.push_back(static_cast<int>(j));
    }
  }
  if (trial_columns.empty()) {
    throw InputError(path, 1, "no px_trial columns in the header");
  }
  std::vector<DisparityObservation> data;
  for (const CsvRow& row : csv.rows) {
    DisparityObservation obs;
    obs.line = row.line;
    obs.range_m = ParseDoubleField(csv, row, 0) * 1e-3;
    if (obs.range_m <= 0) {
      throw InputError(path, row.line, "distance_mm must be positive");
    }
    if (!data.empty() && obs.range_m <= data.back().range_m) {
      throw InputError(path, row.line, "distances must increase row by row");
    }
    for (int column : trial_columns) {
      obs.pixels.push_back(ParseDoubleField(csv, row, column));
    }
    data.push_back(obs);
  }
  return data;
}

DisparityFit FitDisparityCurve(const std::vector<DisparityObservation>& data,
                               const std::string& path) {
  if (data.size() < 4) {
    throw InputError(path,
                     0,
                     "need at least 4 distances to fit the 3-parameter curve "
                     "and check it");
  }
  const CurveFit full = Fit(data, -1);
  DisparityFit fit;
  DisparityCurve& curve = fit.curve;
  curve.a_px = full.abc[0];
  curve.b_px_m = full.abc[1];
  curve.c_m = full.abc[2];
  curve.min_range_m = data.front().range_m;
  curve.max_range_m = data.back().range_m;
  curve.lookup = BuildLookup(data, -1);
  if (!std::isfinite(full.cost) || std::abs(curve.b_px_m) < 1e-9) {
    throw InputError(path,
                     0,
                     "the pixel values do not change with the distance: no "
                     "curve to fit");
  }
  size_t count = 0;
  double sum_px = 0, sum_model = 0, sum_lookup = 0, sum_model_out = 0,
         sum_lookup_out = 0;
  for (int i = 0; i < static_cast<int>(data.size()); ++i) {
    const DisparityObservation& obs = data[i];
    DisparityFitRow row;
    row.range_m = obs.range_m;
    for (double p : obs.pixels) row.mean_pixel += p;
    row.mean_pixel /= obs.pixels.size();
    row.model_pixel = curve.DisparityAt(obs.range_m);

    // Held out: refit without this distance.
    const CurveFit held = Fit(data, i);
    DisparityCurve held_curve = curve;
    held_curve.a_px = held.abc[0];
    held_curve.b_px_m = held.abc[1];
    held_curve.c_m = held.abc[2];
    const auto held_lookup = BuildLookup(data, i);

    std::vector<double> model, lookup, model_out, lookup_out;
    for (double p : obs.pixels) {
      sum_px += (p - row.model_pixel) * (p - row.model_pixel);
      model.push_back(CurveRange(curve, p));
      lookup.push_back(LookupRange(curve.lookup, p));
      model_out.push_back(CurveRange(held_curve, p));
      lookup_out.push_back(LookupRange(held_lookup, p));
    }
    row.model_rms_mm = RmsMm(model, obs.range_m);
    row.lookup_rms_mm = RmsMm(lookup, obs.range_m);
    row.model_holdout_mm = RmsMm(model_out, obs.range_m);
    row.lookup_holdout_mm = RmsMm(lookup_out, obs.range_m);
    const double n = obs.pixels.size();
    sum_model += row.model_rms_mm * row.model_rms_mm * n;
    sum_lookup += row.lookup_rms_mm * row.lookup_rms_mm * n;
    sum_model_out += row.model_holdout_mm * row.model_holdout_mm * n;
    sum_lookup_out += row.lookup_holdout_mm * row.lookup_holdout_mm * n;
    count += obs.pixels.size();
    fit.rows.push_back(row);
  }
  curve.disparity_std_px = std::sqrt(sum_px / std::max<size_t>(1, count - 3));
  fit.model_rms_mm = std::sqrt(sum_model / count);
  fit.lookup_rms_mm = std::sqrt(sum_lookup / count);
  fit.model_holdout_rms_mm = std::sqrt(sum_model_out / count);
  fit.lookup_holdout_rms_mm = std::sqrt(sum_lookup_out / count);
  return fit;
}

std::string FormatDisparityReport(const DisparityFit& fit) {
  const DisparityCurve& c = fit.curve;
  std::ostringstream out;
  char line[256];
  std::snprintf(line,
                sizeof(line),
                "disparity_px = %.4f + %.5f / (range_m + %.4f)   (scatter "
                "%.3f px, range %.3f-%.3f m)\n",
                c.a_px,
                c.b_px_m,
                c.c_m,
                c.disparity_std_px,
                c.min_range_m,
                c.max_range_m);
  out << line
      << "range[mm]  mean px  curve px   range RMS [mm]: curve  lookup   "
         "held out: curve  lookup\n";
  for (const DisparityFitRow& r : fit.rows) {
    std::snprintf(line,
                  sizeof(line),
                  "%8.1f  %7.3f  %8.3f  %21.1f  %6.1f  %16.1f  %6.1f\n",
                  r.range_m * 1e3,
                  r.mean_pixel,
                  r.model_pixel,
                  r.model_rms_mm,
                  r.lookup_rms_mm,
                  r.model_holdout_mm,
                  r.lookup_holdout_mm);
    out << line;
  }
  std::snprintf(line,
                sizeof(line),
                "all trials: curve %.1f mm RMS, thesis lookup %.1f mm RMS; "
                "held out: curve %.1f mm, lookup %.1f mm\n",
                fit.model_rms_mm,
                fit.lookup_rms_mm,
                fit.model_holdout_rms_mm,
                fit.lookup_holdout_rms_mm);
  out << line;
  return out.str();
}

}  // namespace stripeslam
