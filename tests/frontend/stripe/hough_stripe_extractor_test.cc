#include "frontend/stripe/hough_stripe_extractor.h"

#include "tests/frontend/stripe/synthetic_stripe.h"

#include <gtest/gtest.h>

#include <cmath>

namespace stripeslam {
namespace {

using testing::MakeStripeImage;
using testing::StripeImageSpec;

TEST(HoughStripeExtractor, FindsAStripeToWholePixels) {
  StripeImageSpec spec;
  spec.seed = 4;
  const testing::StripeImage image = MakeStripeImage(spec);
  std::vector<StripeDetection> detections;
  HoughStripeExtractor().Extract(image.bgr, &detections);
  int columns = 0, found = 0;
  double squares = 0;
  for (double row : image.true_row) columns += !std::isnan(row);
  for (size_t i = 0; i < detections.size(); ++i) {
    const StripeDetection& d = detections[i];
    if (i > 0) {
      EXPECT_LT(detections[i - 1].column, d.column);
    }
    EXPECT_EQ(d.v, std::round(d.v));  // whole-pixel rows
    const double truth = image.true_row[d.column];
    if (std::isnan(truth) || std::abs(d.v - truth) > 1.0) continue;
    ++found;
    squares += (d.v - truth) * (d.v - truth);
  }
  EXPECT_GE(found, 0.8 * columns);
  // Rounding alone is 0.29 px RMS: the baseline cannot do much better.
  EXPECT_GT(std::sqrt(squares / found), 0.2);
  EXPECT_LT(std::sqrt(squares / found), 0.7);
}

TEST(HoughStripeExtractor, NothingWithoutAStripe) {
  StripeImageSpec spec;
  spec.draw_stripe = false;
  const testing::StripeImage image = MakeStripeImage(spec);
  std::vector<StripeDetection> detections;
  HoughStripeExtractor().Extract(image.bgr, &detections);
  EXPECT_TRUE(detections.empty());
}

}  // namespace
}  // namespace stripeslam
