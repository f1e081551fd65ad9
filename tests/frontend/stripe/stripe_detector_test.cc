#include "frontend/stripe/stripe_detector.h"

#include "tests/frontend/stripe/synthetic_stripe.h"

#include <gtest/gtest.h>

#include <cmath>

namespace stripeslam {
namespace {

using testing::MakeStripeImage;
using testing::StripeImage;
using testing::StripeImageSpec;

struct Score {
  int stripe_columns = 0;
  int detected = 0;  // within 1 px of the truth
  int false_detections = 0;
  double rms_row_error = 0;
};

Score Evaluate(const StripeImage& image, const StripeDetections& result) {
  Score score;
  double sum_squares = 0;
  for (double row : image.true_row) score.stripe_columns += !std::isnan(row);
  for (const StripeDetection& d : result.detections) {
    const double truth = image.true_row[d.column];
    EXPECT_DOUBLE_EQ(d.u, d.column);
    EXPECT_GT(d.quality, 0);
    EXPECT_LE(d.quality, 1);
    if (std::isnan(truth) || std::abs(d.v - truth) > 1.0) {
      ++score.false_detections;
      continue;
    }
    ++score.detected;
    sum_squares += (d.v - truth) * (d.v - truth);
  }
  score.rms_row_error =
      score.detected > 0 ? std::sqrt(sum_squares / score.detected) : 0;
  return score;
}

Score DetectAndScore(const StripeImageSpec& spec,
                     StripeDetectorOptions options = {}) {
  const StripeImage image = MakeStripeImage(spec);
  const StripeDetector detector(options);
  return Evaluate(image, detector.Detect(image.bgr));
}

TEST(LaserColor, ParsesNamesAndHues) {
  EXPECT_EQ(LaserColor::Parse("red").bgr_channel, 2);
  EXPECT_EQ(LaserColor::Parse("green").bgr_channel, 1);
  EXPECT_EQ(LaserColor::Parse("blue").bgr_channel, 0);
  const LaserColor hue = LaserColor::Parse("-30");
  EXPECT_EQ(hue.bgr_channel, -1);
  EXPECT_DOUBLE_EQ(hue.hue_degrees, 330);
  EXPECT_THROW(LaserColor::Parse("infrared"), std::invalid_argument);
  EXPECT_THROW(LaserColor::Parse("12deg"), std::invalid_argument);
}

TEST(StripeDetector, RedStripeOnTexture) {
  for (uint32_t seed = 1; seed <= 3; ++seed) {
    StripeImageSpec spec;
    spec.seed = seed;
    const Score s = DetectAndScore(spec);
    EXPECT_GE(s.detected, 0.99 * s.stripe_columns) << "seed " << seed;
    EXPECT_EQ(s.false_detections, 0);
    EXPECT_LT(s.rms_row_error, 0.1);
  }
}

TEST(StripeDetector, PinkSaturatedStripe) {
  StripeImageSpec spec;
  spec.amplitude = 420;  // R clips over the core; G and B reach 255 too
  spec.other_fraction = 0.55;
  spec.sigma_px = 1.3;
  const Score s = DetectAndScore(spec);
  EXPECT_GE(s.detected, 0.98 * s.stripe_columns);
  EXPECT_EQ(s.false_detections, 0);
  EXPECT_LT(s.rms_row_error, 0.15);
}

TEST(StripeDetector, DarkAndBrightScenes) {
  StripeImageSpec dark;
  dark.background = 18;
  dark.texture = 8;
  dark.amplitude = 70;
  const Score d = DetectAndScore(dark);
  EXPECT_GE(d.detected, 0.99 * d.stripe_columns);
  EXPECT_LT(d.rms_row_error, 0.12);
  StripeImageSpec bright;
  bright.background = 200;
  bright.texture = 20;
  bright.amplitude = 90;  // red channel saturates at the core
  const Score b = DetectAndScore(bright);
  EXPECT_GE(b.detected, 0.97 * b.stripe_columns);
  EXPECT_EQ(d.false_detections + b.false_detections, 0);
}

TEST(StripeDetector, RejectsDistractorBlobAndSpeckle) {
  StripeImageSpec spec;
  spec.distractor_blob = true;
  spec.speckles = 60;
  const StripeImage image = MakeStripeImage(spec);
  const StripeDetector detector;
  const StripeDetections result = detector.Detect(image.bgr);
  const Score s = Evaluate(image, result);
  EXPECT_EQ(s.false_detections, 0);
  EXPECT_GE(s.detected, 0.97 * s.stripe_columns);
  bool blob_rejected = false;
  for (const RejectedCandidate& r : result.rejected) {
    blob_rejected |= image.blob.contains(cv::Point(r.column, int(r.v)));
  }
  EXPECT_TRUE(blob_rejected);
}

TEST(StripeDetector, NothingInAnEmptyScene) {
  StripeImageSpec spec;
  spec.draw_stripe = false;
  spec.distractor_blob = true;
  spec.speckles = 40;
  const Score s = DetectAndScore(spec);
  EXPECT_EQ(s.false_detections, 0);
}

TEST(StripeDetector, RejectsVerticalSmear) {
  StripeImageSpec spec;
  spec.vertical_smear_px = 5;
  spec.amplitude = 300;
  const Score s = DetectAndScore(spec);
  EXPECT_LT(s.detected + s.false_detections, 0.05 * s.stripe_columns);
}

TEST(StripeDetector, BlurredStripeStaysCentred) {
  StripeImageSpec spec;
  spec.blur_px = 0.8;
  const Score s = DetectAndScore(spec);
  EXPECT_GE(s.detected, 0.99 * s.stripe_columns);
  EXPECT_LT(s.rms_row_error, 0.1);
}

TEST(StripeDetector, AnyResolution) {
  StripeImageSpec spec;
  spec.width = 640;
  spec.height = 480;
  const Score s = DetectAndScore(spec);
  EXPECT_GE(s.detected, 0.99 * s.stripe_columns);
  EXPECT_EQ(s.false_detections, 0);
  EXPECT_LT(s.rms_row_error, 0.2);  // rows are 3x finer: ~0.07 px at 208
}

TEST(StripeDetector, GreenLaserByHue) {
  StripeImageSpec spec;
  spec.laser_channel = 1;
  StripeDetectorOptions options;
  options.color = LaserColor::Parse("120");
  const Score by_hue = DetectAndScore(spec, options);
  EXPECT_GE(by_hue.detected, 0.99 * by_hue.stripe_columns);
  EXPECT_EQ(by_hue.false_detections, 0);
  options.color = LaserColor::Parse("green");
  const Score by_name = DetectAndScore(spec, options);
  EXPECT_GE(by_name.detected, 0.99 * by_name.stripe_columns);
  // A red detector does not see a green stripe.
  const Score red = DetectAndScore(spec);
  EXPECT_EQ(red.detected, 0);
}

}  // namespace
}  // namespace stripeslam
