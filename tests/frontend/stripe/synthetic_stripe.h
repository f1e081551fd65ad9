#pragma once

#include <opencv2/core.hpp>

#include <cstdint>
#include <vector>

namespace stripeslam::testing {

// How a synthetic stripe image looks. The stripe's true row per column is
// a smooth curve with subpixel values; its profile a Gaussian of
// `sigma_px` rows, brightness `amplitude` on the laser channel and
// `amplitude * other_fraction` on the other two (0.1 red, 0.5 pink; large
// amplitudes saturate to a white core).
struct StripeImageSpec {
  int width = 208, height = 160;
  int laser_channel = 2;  // BGR
  double amplitude = 140;
  double other_fraction = 0.1;
  double sigma_px = 1.0;
  double background = 90;        // mean grey level
  double texture = 25;           // amplitude of the background pattern
  double noise = 2.0;            // per-pixel Gaussian noise, grey levels
  double blur_px = 0;            // isotropic Gaussian blur after drawing
  double vertical_smear_px = 0;  // vertical-only blur (motion smear)
  bool distractor_blob = false;  // a red ellipse away from the stripe
  int speckles = 0;              // isolated saturated red pixels
  bool draw_stripe = true;
  uint32_t seed = 1;
};

struct StripeImage {
  cv::Mat bgr;
  std::vector<double> true_row;  // per column, NaN where no stripe
  cv::Rect blob;                 // the distractor's box (empty if none)
};

StripeImage MakeStripeImage(const StripeImageSpec& spec);

}  // namespace stripeslam::testing
