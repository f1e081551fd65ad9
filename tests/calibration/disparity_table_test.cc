#include "calibration/disparity_table.h"

#include "calibration/disparity_table_fit.h"
#include "frontend/io/input_error.h"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>

namespace stripeslam {
namespace {

std::string TempPath(const std::string& name) {
  return (std::filesystem::temp_directory_path() / name).string();
}

TEST(DisparityTableFit, RecoversAKnownCurveFromWholePixels) {
  DisparityCurve truth;
  truth.a_px = 40;
  truth.b_px_m = -6;
  truth.c_m = -0.1;
  std::vector<DisparityObservation> data;
  for (int i = 0; i <= 36; ++i) {
    DisparityObservation obs;
    obs.range_m = 0.25 + 0.01 * i;
    // Eight trials spread evenly over a pixel, then rounded, as the
    // thesis's whole-pixel readings.
    for (int k = 0; k < 8; ++k) {
      obs.pixels.push_back(
          std::round(truth.DisparityAt(obs.range_m) + (k - 3.5) / 8.0));
    }
    data.push_back(obs);
  }
  const DisparityFit fit = FitDisparityCurve(data, "synthetic");
  for (double r = 0.26; r < 0.6; r += 0.05) {
    EXPECT_NEAR(fit.curve.DisparityAt(r), truth.DisparityAt(r), 0.1) << r;
  }
  // Between whole pixels the curve interpolates; the lookup cannot.
  EXPECT_LT(fit.model_holdout_rms_mm, fit.lookup_holdout_rms_mm);
  const auto range = fit.curve.RangeAt(fit.curve.DisparityAt(0.4));
  ASSERT_TRUE(range.has_value());
  EXPECT_NEAR(*range, 0.4, 1e-9);
}

TEST(DisparityTableFit, ThesisTableFitsWithinTwoCentimetres) {
  const std::string path = "../shared/data/thesis/stripe_disparity_table.csv";
  if (!std::filesystem::exists(path)) {
    GTEST_SKIP() << "../shared/data not present";
  }
  const DisparityFit fit = FitDisparityCurve(ReadDisparityCsv(path), path);
  EXPECT_EQ(fit.rows.size(), 36u);
  EXPECT_LT(fit.model_rms_mm, 20.0);
  EXPECT_LT(fit.curve.disparity_std_px, 1.2);
  // Disparity grows with range over the calibrated interval.
  EXPECT_LT(fit.curve.DisparityAt(0.3), fit.curve.DisparityAt(0.6));
}

TEST(DisparityTable, YamlRoundTrips) {
  DisparityCurve curve;
  curve.a_px = 35.2;
  curve.b_px_m = -4.1;
  curve.c_m = -0.135;
  curve.min_range_m = 0.25;
  curve.max_range_m = 0.61;
  curve.disparity_std_px = 0.85;
  curve.lookup = {{1, 0.25}, {3, 0.26}};
  const std::string path = TempPath("stripeslam_table.yaml");
  std::ofstream(path) << FormatDisparityTable(curve, "test");
  const DisparityCurve read = ReadDisparityTable(path);
  EXPECT_DOUBLE_EQ(read.a_px, curve.a_px);
  EXPECT_DOUBLE_EQ(read.b_px_m, curve.b_px_m);
  EXPECT_DOUBLE_EQ(read.c_m, curve.c_m);
  EXPECT_DOUBLE_EQ(read.max_range_m, 0.61);
  EXPECT_DOUBLE_EQ(read.disparity_std_px, 0.85);
  ASSERT_EQ(read.lookup.size(), 2u);
  EXPECT_DOUBLE_EQ(read.lookup[1].second, 0.26);
}

TEST(DisparityTable, ReadRejectsAMissingKey) {
  const std::string path = TempPath("stripeslam_table_bad.yaml");
  std::ofstream(path) << "format: stripe-disparity/1\nmodel:\n  a_px: 1\n";
  EXPECT_THROW(ReadDisparityTable(path), InputError);
}

TEST(DisparityTableFit, RejectsTooFewDistances) {
  std::vector<DisparityObservation> data(2);
  data[0].range_m = 0.3;
  data[0].pixels = {1, 2};
  data[1].range_m = 0.4;
  data[1].pixels = {3, 4};
  EXPECT_THROW(FitDisparityCurve(data, "x.csv"), InputError);
}

}  // namespace
}  // namespace stripeslam
