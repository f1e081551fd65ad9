// Stripe extraction speed on simulated frames (decode excluded, and decode
// + extract), the StripeDetector side by side with the HoughLinesP
// baseline on the same frames, with both accuracies as counters. Targets
// (issue 4): >= 10,000 frames/s at 208x160 and >= 1,000 at 640x480 on one
// core, extraction only.
#include "frontend/stripe/hough_stripe_extractor.h"
#include "frontend/stripe/stripe_detector.h"
#include "tests/frontend/stripe/simulated_stripe_truth.h"
#include "tests/support/sample_run.h"

#include <benchmark/benchmark.h>
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>

#include <functional>
#include <map>
#include <memory>
#include <string>
#include <utility>
#include <vector>

namespace stripeslam {
namespace {

// Frames of one simulated loop run per size, rendered once.
const testing::SimulatedStripeFrames& Frames(int width, int height) {
  static std::map<std::pair<int, int>,
                  std::unique_ptr<testing::SimulatedStripeFrames>>
      cache;
  auto& frames = cache[{width, height}];
  if (!frames) {
    SimulationOptions options;
    options.scene = "loop";
    options.seed = 5;
    options.frames = width > 300 ? 8 : 24;
    options.width = width;
    options.height = height;
    options.quiet = true;
    frames = std::make_unique<testing::SimulatedStripeFrames>(
        testing::MakeSimulatedStripeFrames(
            options,
            testing::TemporaryFolder("stripe-bench-" + std::to_string(width)) +
                "/run"));
  }
  return *frames;
}

// The frames as JPEG (quality 90, like the recorded runs) for decoding.
std::vector<std::vector<uint8_t>> Encoded(
    const testing::SimulatedStripeFrames& frames) {
  std::vector<std::vector<uint8_t>> encoded;
  for (const cv::Mat& image : frames.images) {
    std::vector<uint8_t> bytes;
    cv::imencode(".jpg", image, bytes, {cv::IMWRITE_JPEG_QUALITY, 90});
    encoded.push_back(std::move(bytes));
  }
  return encoded;
}

using Extract =
    std::function<void(const cv::Mat&, std::vector<StripeDetection>*)>;

void SetAccuracy(benchmark::State& state,
                 const testing::SimulatedStripeFrames& frames,
                 const Extract& extract,
                 const std::vector<cv::Mat>& images) {
  testing::StripeScore score;
  std::vector<StripeDetection> detections;
  for (size_t i = 0; i < images.size(); ++i) {
    extract(images[i], &detections);
    score.Add(testing::ScoreFrame(frames, i, detections));
  }
  state.counters["detected_pct"] = 100 * score.DetectedFraction();
  state.counters["false_pct"] = 100 * score.FalseFraction();
  state.counters["row_rms_px"] = score.RowRms();
  state.counters["range_rms_mm"] = score.RangeRmsMm();
}

Extract DetectorExtract(const testing::SimulatedStripeFrames& frames) {
  StripeDetectorOptions options;
  options.color = LaserColor::Parse(frames.run.laser.color);
  auto detector = std::make_shared<StripeDetector>(options);
  auto result = std::make_shared<StripeDetections>();
  return [detector, result](const cv::Mat& image,
                            std::vector<StripeDetection>* detections) {
    detector->Detect(image, result.get());
    *detections = result->detections;
  };
}

Extract HoughExtract(const testing::SimulatedStripeFrames& frames) {
  HoughStripeExtractorOptions options;
  options.color = LaserColor::Parse(frames.run.laser.color);
  auto extractor = std::make_shared<HoughStripeExtractor>(options);
  return [extractor](const cv::Mat& image,
                     std::vector<StripeDetection>* detections) {
    extractor->Extract(image, detections);
  };
}

// Extraction only: state.range(0) x range(1) pixels, range(2) 0 = the
// StripeDetector, 1 = the Hough baseline.
void BM_Extract(benchmark::State& state) {
  cv::setNumThreads(1);
  const auto& frames = Frames(state.range(0), state.range(1));
  const Extract extract =
      state.range(2) == 0 ? DetectorExtract(frames) : HoughExtract(frames);
  std::vector<StripeDetection> detections;
  size_t i = 0, processed = 0;
  for (auto _ : state) {
    extract(frames.images[i], &detections);
    benchmark::DoNotOptimize(detections.data());
    i = (i + 1) % frames.images.size();
    ++processed;
  }
  state.counters["frames_per_s"] =
      benchmark::Counter(processed, benchmark::Counter::kIsRate);
  SetAccuracy(state, frames, extract, frames.images);
  state.SetLabel(state.range(2) == 0 ? "StripeDetector" : "HoughLinesP");
}

// JPEG decode + extraction; accuracy on the decoded frames.
void BM_DecodeAndExtract(benchmark::State& state) {
  cv::setNumThreads(1);
  const auto& frames = Frames(state.range(0), state.range(1));
  const std::vector<std::vector<uint8_t>> encoded = Encoded(frames);
  const Extract extract =
      state.range(2) == 0 ? DetectorExtract(frames) : HoughExtract(frames);
  std::vector<StripeDetection> detections;
  size_t i = 0, processed = 0;
  cv::Mat image;
  for (auto _ : state) {
    image = cv::imdecode(encoded[i], cv::IMREAD_COLOR);
    extract(image, &detections);
    benchmark::DoNotOptimize(detections.data());
    i = (i + 1) % encoded.size();
    ++processed;
  }
  state.counters["frames_per_s"] =
      benchmark::Counter(processed, benchmark::Counter::kIsRate);
  std::vector<cv::Mat> decoded;
  for (const auto& bytes : encoded) {
    decoded.push_back(cv::imdecode(bytes, cv::IMREAD_COLOR));
  }
  SetAccuracy(state, frames, extract, decoded);
  state.SetLabel(
      std::string(state.range(2) == 0 ? "StripeDetector" : "HoughLinesP") +
      " + JPEG decode");
}

BENCHMARK(BM_Extract)
    ->ArgNames({"width", "height", "hough"})
    ->Args({208, 160, 0})
    ->Args({208, 160, 1})
    ->Args({640, 480, 0})
    ->Args({640, 480, 1})
    ->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_DecodeAndExtract)
    ->ArgNames({"width", "height", "hough"})
    ->Args({208, 160, 0})
    ->Args({208, 160, 1})
    ->Args({640, 480, 0})
    ->Args({640, 480, 1})
    ->Unit(benchmark::kMicrosecond);

}  // namespace
}  // namespace stripeslam

BENCHMARK_MAIN();
