// The front end on simulated runs against the simulator's truth: the true
// stripe row per column is where the true camera's ray meets the true
// laser plane on the surface it hits (tests/frontend/stripe/
// simulated_stripe_truth.h).
#include "frontend/stripe/stripe_detector.h"
#include "simulation/simulate_run.h"
#include "tests/frontend/stripe/simulated_stripe_truth.h"
#include "tests/support/sample_run.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <utility>

namespace stripeslam {
namespace {

using testing::SimulatedStripeFrames;
using testing::StripeScore;

SimulationOptions OptionsFromEnvironment(const char* scene, uint64_t seed) {
  SimulationOptions options;
  options.scene = std::getenv("STRIPESLAM_FE_SCENE") != nullptr
                      ? std::getenv("STRIPESLAM_FE_SCENE")
                      : scene;
  options.seed =
      std::getenv("STRIPESLAM_FE_SEED") != nullptr
          ? std::strtoull(std::getenv("STRIPESLAM_FE_SEED"), nullptr, 10)
          : seed;
  options.frames = std::getenv("STRIPESLAM_FE_FRAMES") != nullptr
                       ? std::atoi(std::getenv("STRIPESLAM_FE_FRAMES"))
                       : 30;
  if (std::getenv("STRIPESLAM_FE_JPEG") != nullptr) {
    options.jpeg_quality = std::atoi(std::getenv("STRIPESLAM_FE_JPEG"));
  }
  if (std::getenv("STRIPESLAM_FE_DISTRACTORS") != nullptr) {
    options.distractors = true;
  }
  // Diagnosis: switch the simulator's error sources off one by one.
  if (std::getenv("STRIPESLAM_FE_SPECKLE") != nullptr) {
    options.render.speckle = std::atof(std::getenv("STRIPESLAM_FE_SPECKLE"));
  }
  if (std::getenv("STRIPESLAM_FE_NOISE") != nullptr) {
    options.render.sensor_noise = std::atof(std::getenv("STRIPESLAM_FE_NOISE"));
  }
  if (std::getenv("STRIPESLAM_FE_NO_BLUR") != nullptr) {
    options.motion_blur = false;
  }
  options.quiet = true;
  return options;
}

// The naive baseline of issue 4: per column the argmax of red minus the
// brighter other channel, refined by a 3-point parabola.
std::vector<StripeDetection> NaiveArgmax(const cv::Mat& bgr, int min_value) {
  std::vector<StripeDetection> result;
  for (int u = 0; u < bgr.cols; ++u) {
    int best = -1, best_value = min_value;
    const auto value = [&](int v) {
      const cv::Vec3b p = bgr.at<cv::Vec3b>(v, u);
      return int(p[2]) - std::max(int(p[0]), int(p[1]));
    };
    for (int v = 0; v < bgr.rows; ++v) {
      if (value(v) > best_value) {
        best_value = value(v);
        best = v;
      }
    }
    if (best < 0) continue;
    double row = best;
    if (best > 0 && best + 1 < bgr.rows) {
      const double a = value(best - 1), b = value(best), c = value(best + 1);
      const double denominator = a - 2 * b + c;
      if (denominator < 0) row += 0.5 * (a - c) / denominator;
    }
    result.push_back({u, double(u), row, 1.0});
  }
  return result;
}

void Print(const char* label, const StripeScore& s) {
  std::printf(
      "  %-28s visible %6d detected %6.2f%% false %5.2f%% row RMS %.3f px "
      "bias %+.3f range RMS %6.2f mm (%d pts)\n",
      label,
      s.visible,
      100 * s.DetectedFraction(),
      100 * s.FalseFraction(),
      s.RowRms(),
      s.RowBias(),
      s.RangeRmsMm(),
      s.ranged);
}

StripeScore Evaluate(const SimulatedStripeFrames& frames,
                     const StripeDetector& detector) {
  StripeScore total;
  for (size_t frame = 0; frame < frames.images.size(); ++frame) {
    total.Add(ScoreFrame(
        frames, frame, detector.Detect(frames.images[frame]).detections));
  }
  return total;
}

// Breakdowns for diagnosis, run with STRIPESLAM_FE_DIAG=1.
TEST(StripeOnSimulatedRun, Diagnostics) {
  if (std::getenv("STRIPESLAM_FE_DIAG") == nullptr) {
    GTEST_SKIP() << "set STRIPESLAM_FE_DIAG=1 for the breakdown";
  }
  const SimulationOptions options = OptionsFromEnvironment("loop", 23);
  const SimulatedStripeFrames frames = testing::MakeSimulatedStripeFrames(
      options, testing::TemporaryFolder("fe-diag") + "/run");
  StripeDetectorOptions detector_options;
  detector_options.color = LaserColor::Parse(frames.run.laser.color);
  if (std::getenv("STRIPESLAM_FE_SMOOTH") != nullptr) {
    detector_options.smoothing_half_columns =
        std::atoi(std::getenv("STRIPESLAM_FE_SMOOTH"));
  }
  if (std::getenv("STRIPESLAM_FE_SMOOTH_RESIDUAL") != nullptr) {
    detector_options.smoothing_max_residual_sigmas =
        std::atof(std::getenv("STRIPESLAM_FE_SMOOTH_RESIDUAL"));
  }
  if (std::getenv("STRIPESLAM_FE_FIT") != nullptr) {
    detector_options.fit_signal =
        std::string(std::getenv("STRIPESLAM_FE_FIT")) == "luma"
            ? StripeDetectorOptions::kLuma
        : std::string(std::getenv("STRIPESLAM_FE_FIT")) == "auto"
            ? StripeDetectorOptions::kAuto
            : StripeDetectorOptions::kDominance;
  }
  if (std::getenv("STRIPESLAM_FE_RELNOISE") != nullptr) {
    detector_options.fit_relative_noise =
        std::atof(std::getenv("STRIPESLAM_FE_RELNOISE"));
  }
  const StripeDetector detector(detector_options);
  StripeScore all, no_edges, naive, at_truth;
  int missed[4] = {0, 0, 0, 0}, missed_near_edge = 0;
  int bin_count[4] = {0, 0, 0, 0}, bin_ranged[4] = {0, 0, 0, 0};
  double bin_sum[4] = {0, 0, 0, 0}, bin_squares[4] = {0, 0, 0, 0},
         bin_range[4] = {0, 0, 0, 0};
  // Floor and wall points apart: a bias on the floor moves the body height.
  int surface_count[2] = {0, 0};
  double surface_sum[2] = {0, 0}, surface_squares[2] = {0, 0};
  for (size_t frame = 0; frame < frames.images.size(); ++frame) {
    const StripeDetections result = detector.Detect(frames.images[frame]);
    const auto& detections = result.detections;
    // Why a visible column was missed: the reason of a rejected candidate
    // within 1 px of the truth, or none found.
    std::vector<char> hit(frames.true_rows[frame].size(), 0);
    for (const StripeDetection& d : detections) {
      const double row = frames.true_rows[frame][d.column];
      if (!std::isnan(row) && std::abs(d.v - row) <= 1) hit[d.column] = 1;
    }
    for (size_t u = 0; u < hit.size(); ++u) {
      const double row = frames.true_rows[frame][u];
      if (std::isnan(row) || hit[u]) continue;
      int reason = 3;
      for (const RejectedCandidate& r : result.rejected) {
        if (r.column == int(u) && std::abs(r.v - row) <= 1) reason = r.reason;
      }
      ++missed[reason];
      if (std::getenv("STRIPESLAM_FE_DUMP") != nullptr) {
        const cv::Mat& im = frames.images[frame];
        std::printf("frame %zu col %zu row %.2f reason %d edge %d |",
                    frame,
                    u,
                    row,
                    reason,
                    int(frames.true_columns[frame][u].near_depth_edge));
        for (int v = int(row) - 5; v <= int(row) + 6; ++v) {
          if (v < 0 || v >= im.rows) continue;
          const cv::Vec3b p = im.at<cv::Vec3b>(v, int(u));
          std::printf(" %d:%d/%d/%d", v, p[2], p[1], p[0]);
        }
        std::printf("\n");
      }
      if (frames.true_columns[frame][u].near_depth_edge) ++missed_near_edge;
    }
    // STRIPESLAM_FE_COLUMNS="frame,first,last": the colour dominance around
    // the true row of those columns, with the detected row.
    if (const char* spec = std::getenv("STRIPESLAM_FE_COLUMNS")) {
      int want = -1, first = 0, last = -1;
      std::sscanf(spec, "%d,%d,%d", &want, &first, &last);
      const cv::Mat& im = frames.images[frame];
      for (int u = first; int(frame) == want && u <= last; ++u) {
        const double row = frames.true_rows[frame][u];
        double found = NAN;
        for (const StripeDetection& d : detections) {
          if (d.column == u) found = d.v;
        }
        std::printf("col %d true %.2f det %.2f edge %d |",
                    u,
                    row,
                    found,
                    std::isnan(row)
                        ? -1
                        : int(frames.true_columns[frame][u].near_depth_edge));
        if (std::isnan(row)) {
          std::printf("\n");
          continue;
        }
        for (int v = int(row) - 6; v <= int(row) + 7; ++v) {
          if (v < 0 || v >= im.rows) continue;
          const cv::Vec3b p = im.at<cv::Vec3b>(v, u);
          std::printf(" %d:%d/%d",
                      v,
                      int(p[2]) - std::max(p[1], p[0]),
                      int(p[2]) + std::max(p[1], p[0]));
        }
        std::printf("\n");
      }
    }
    const StripeScore s = ScoreFrame(frames, frame, detections);
    all.Add(s);
    // Row error by the true point's distance from the base.
    for (const StripeDetection& d : detections) {
      const double row = frames.true_rows[frame][d.column];
      if (std::isnan(row) || std::abs(d.v - row) > 1) continue;
      const double r = frames.true_columns[frame][d.column].xy_in_base.norm();
      const int bin = r < 0.5 ? 0 : r < 0.7 ? 1 : r < 0.9 ? 2 : 3;
      if (std::getenv("STRIPESLAM_FE_WORST") != nullptr &&
          std::abs(d.v - row) > std::atof(std::getenv("STRIPESLAM_FE_WORST"))) {
        std::printf("worst frame %zu col %d err %+.3f r %.2f edge %d\n",
                    frame,
                    d.column,
                    d.v - row,
                    r,
                    int(frames.true_columns[frame][d.column].near_depth_edge));
      }
      const int surface = frames.true_columns[frame][d.column].on_floor;
      ++surface_count[surface];
      surface_sum[surface] += d.v - row;
      surface_squares[surface] += (d.v - row) * (d.v - row);
      ++bin_count[bin];
      bin_sum[bin] += d.v - row;
      bin_squares[bin] += (d.v - row) * (d.v - row);
      StripeScore one = ScoreFrame(frames, frame, {d});
      bin_range[bin] += one.range_squares;
      bin_ranged[bin] += one.ranged;
    }
    no_edges.Add(ScoreFrame(frames, frame, detections, true));
    naive.Add(ScoreFrame(frames, frame, NaiveArgmax(frames.images[frame], 10)));
    std::vector<StripeDetection> truth;
    for (size_t u = 0; u < frames.true_rows[frame].size(); ++u) {
      const double row = frames.true_rows[frame][u];
      if (!std::isnan(row)) truth.push_back({int(u), double(u), row, 1.0});
    }
    at_truth.Add(ScoreFrame(frames, frame, truth));
  }
  std::printf("scene %s seed %d, %zu frames\n",
              options.scene.c_str(),
              int(options.seed),
              frames.images.size());
  Print("detector", all);
  Print("detector, no depth edges", no_edges);
  Print("naive argmax + parabola", naive);
  Print("true rows (model check)", at_truth);
  const char* bins[4] = {"< 0.5 m", "0.5-0.7 m", "0.7-0.9 m", ">= 0.9 m"};
  for (int b = 0; b < 4; ++b) {
    std::printf(
        "  %-9s %5d columns: row RMS %.3f px, mean %+.3f px, range "
        "RMS %.2f mm\n",
        bins[b],
        bin_count[b],
        std::sqrt(bin_squares[b] / std::max(1, bin_count[b])),
        bin_sum[b] / std::max(1, bin_count[b]),
        1e3 * std::sqrt(bin_range[b] / std::max(1, bin_ranged[b])));
  }
  for (int surface = 0; surface < 2; ++surface) {
    const int n = std::max(1, surface_count[surface]);
    std::printf("  %-9s %5d columns: row RMS %.3f px, mean %+.3f px\n",
                surface == 1 ? "floor" : "walls",
                surface_count[surface],
                std::sqrt(surface_squares[surface] / n),
                surface_sum[surface] / n);
  }
  std::printf(
      "  missed: weak %d, width %d, continuity %d, no candidate %d; near a "
      "depth edge %d\n",
      missed[0],
      missed[1],
      missed[2],
      missed[3],
      missed_near_edge);
}

// Issue 4's floors on seeds the detector was never run on before they were
// put here (tuned on loop 23, 101, 202, 404 and hallway 77, 303, 505).
class StripeFloors
    : public ::testing::TestWithParam<std::pair<const char*, int>> {};

TEST_P(StripeFloors, MeetsAccuracyTargets) {
  const SimulationOptions options =
      OptionsFromEnvironment(GetParam().first, GetParam().second);
  const SimulatedStripeFrames frames = testing::MakeSimulatedStripeFrames(
      options,
      // One folder per case: ctest runs the cases in parallel.
      testing::TemporaryFolder(std::string("fe-sim-") + GetParam().first + "-" +
                               std::to_string(GetParam().second)) +
          "/run");
  StripeDetectorOptions detector_options;
  detector_options.color = LaserColor::Parse(frames.run.laser.color);
  const StripeScore s = Evaluate(frames, StripeDetector(detector_options));
  std::printf(
      "scene %s seed %d, %zu frames: visible columns %d, detected %.2f%%, "
      "false %.2f%%, row RMS %.3f px, range RMS %.2f mm over %d points "
      "(0.25-0.9 m), mean row error %+.3f px\n",
      options.scene.c_str(),
      int(options.seed),
      frames.images.size(),
      s.visible,
      100 * s.DetectedFraction(),
      100 * s.FalseFraction(),
      s.RowRms(),
      s.RangeRmsMm(),
      s.ranged,
      s.RowBias());
  EXPECT_GE(s.DetectedFraction(), 0.99);
  EXPECT_LE(s.FalseFraction(), 0.005);
  EXPECT_LE(s.RowRms(), 0.1);
  EXPECT_LE(s.RangeRmsMm(), 3.0);
}

INSTANTIATE_TEST_SUITE_P(NewSeeds,
                         StripeFloors,
                         ::testing::Values(std::make_pair("loop", 611),
                                           std::make_pair("hallway", 727)));

}  // namespace
}  // namespace stripeslam
