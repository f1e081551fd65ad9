#pragma once

#include "calibration/board_target.h"
#include "calibration/stripe_pixels.h"

#include <opencv2/core.hpp>

#include <vector>

namespace stripeslam {

// Which board corners lie clear of the laser stripe: the laser's light
// across a corner pulls its subpixel position (cornerSubPix assumes two
// straight edges). The stripe's centre line is a quadratic fitted to its
// pixels along their search axis; a corner is clear when it is farther
// from it than the corner-refinement half window (a third of the corner
// spacing, 2-11 px, as FindBoard) plus 3 stripe widths. All true when the
// stripe has too few pixels to fit, or when fewer than a third of the
// corners would stay (the pose must stay determined).
std::vector<bool> CornersClearOfStripe(const std::vector<cv::Point2f>& corners,
                                       const BoardTarget& board,
                                       const std::vector<StripePixel>& stripe);

// The stripe's pixels on a found board without a camera model: searched
// inside the corner grid's hull grown by half a square.
std::vector<StripePixel> StripePixelsInsideCorners(
    const cv::Mat& image,
    const std::vector<cv::Point2f>& corners,
    const BoardTarget& board,
    const LaserHue& color);

}  // namespace stripeslam
