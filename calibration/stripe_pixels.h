#pragma once

#include <Eigen/Core>
#include <opencv2/core.hpp>

#include <string>
#include <vector>

namespace stripeslam {

// The laser's colour as a hue on the RGB colour hexagon (red 0, green
// 120, blue 240 degrees); `name` is what laser0/sensor.yaml records.
// (Not frontend/stripe's LaserColor: one name, two layouts, would break
// the one-definition rule in the binary that links both.)
struct LaserHue {
  double hue_deg = 0;
  std::string name = "red";
};

// Parses red, green, blue or a hue in degrees; throws InputError("--color").
LaserHue ParseLaserColor(const std::string& text);

// Per pixel, how strongly its colour leans to the laser's hue: the chroma
// along the hue minus the chroma across it, clamped at 0 (CV_32F). White,
// grey and black give 0, so the stripe stands out on both the black and
// the white squares; a saturated (pinkish) stripe still scores.
cv::Mat LaserHueResponse(const cv::Mat& bgr, const LaserHue& color);

struct StripePixel {
  Eigen::Vector2d pixel;  // subpixel centre of the stripe's cross-section
  double strength = 0;    // peak response
  // The image axis the cross-section ran along ((0, 1): a column, for a
  // mostly horizontal stripe; (1, 0): a row), and the centre's standard
  // deviation along it from the profile fit (its residual scatter and
  // shape: dim, narrow or one-sided profiles are less certain).
  Eigen::Vector2d search_axis = Eigen::Vector2d(0, 1);
  double centre_std_px = 0.1;
  double width_px = 1;  // the profile's Gaussian sigma
};

// The stripe's centre line inside `mask` (CV_8U, non-zero = search): the
// stripe's direction is taken from the bright pixels of the colour
// response (any orientation), then each image column (mostly horizontal
// stripe) or row (mostly vertical: the cross-section is never more than 45
// degrees off the stripe's normal, and stays symmetric about its centre)
// gives at most one subpixel centre: a Gaussian on a linear background
// fitted to the brightness across the stripe, leaving out clipped samples
// (a saturated core turns white and has no colour, but is still the
// brightest). Cross-sections over a step of the background (a square's
// edge under the stripe), not falling away on both sides, or much
// narrower or wider than the image's median stripe width give nothing, as
// do lines whose colour peak is below max(min_response, 0.1 x the
// strongest).
std::vector<StripePixel> FindStripePixels(const cv::Mat& bgr,
                                          const LaserHue& color,
                                          const cv::Mat& mask,
                                          double min_response = 12);

}  // namespace stripeslam
