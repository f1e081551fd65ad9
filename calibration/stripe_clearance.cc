#include "calibration/stripe_clearance.h"

#include "frontend/util/median.h"

#include <Eigen/QR>
#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <cmath>

namespace stripeslam {
std::vector<bool> CornersClearOfStripe(const std::vector<cv::Point2f>& corners,
                                       const BoardTarget& board,
                                       const std::vector<StripePixel>& stripe) {
  std::vector<bool> clear(corners.size(), true);
  if (stripe.size() < 6 ||
      static_cast<int>(corners.size()) != board.cols * board.rows) {
    return clear;
  }
  // value along the search axis = c0 + c1 t + c2 t^2, t along the other.
  const Eigen::Vector2d axis = stripe.front().search_axis;
  const Eigen::Vector2d along(axis.y(), axis.x());
  Eigen::MatrixXd a(stripe.size(), 3);
  Eigen::VectorXd b(stripe.size());
  std::vector<double> widths;
  for (size_t k = 0; k < stripe.size(); ++k) {
    const double t = stripe[k].pixel.dot(along);
    a.row(k) << 1, t, t * t;
    b(k) = stripe[k].pixel.dot(axis);
    widths.push_back(stripe[k].width_px);
  }
  const Eigen::Vector3d c = a.colPivHouseholderQr().solve(b);
  if (!c.allFinite()) return clear;
  const double width = std::max(1.0, UpperMedianInPlace(&widths));
  const double clearance_px =
      std::clamp(CornerSpacing(corners, board) / 3, 2.0, 11.0) + 3.0 * width;
  size_t kept = 0;
  for (size_t k = 0; k < corners.size(); ++k) {
    const Eigen::Vector2d p(corners[k].x, corners[k].y);
    const double t = p.dot(along);
    const double offset =
        std::abs(p.dot(axis) - (c(0) + c(1) * t + c(2) * t * t));
    clear[k] = offset >= clearance_px;
    kept += clear[k];
  }
  if (kept < corners.size() / 3) clear.assign(corners.size(), true);
  return clear;
}

std::vector<StripePixel> StripePixelsInsideCorners(
    const cv::Mat& image,
    const std::vector<cv::Point2f>& corners,
    const BoardTarget& board,
    const LaserHue& color) {
  if (corners.empty()) return {};
  std::vector<cv::Point> points;
  for (const cv::Point2f& p : corners) {
    points.emplace_back(static_cast<int>(std::lround(p.x)),
                        static_cast<int>(std::lround(p.y)));
  }
  std::vector<cv::Point> hull;
  cv::convexHull(points, hull);
  cv::Mat mask = cv::Mat::zeros(image.size(), CV_8U);
  cv::fillConvexPoly(mask, hull, 255);
  const int grow =
      std::max(1, static_cast<int>(0.5 * CornerSpacing(corners, board)));
  cv::dilate(mask,
             mask,
             cv::getStructuringElement(cv::MORPH_ELLIPSE,
                                       cv::Size(2 * grow + 1, 2 * grow + 1)));
  return FindStripePixels(image, color, mask);
}

}  // namespace stripeslam
