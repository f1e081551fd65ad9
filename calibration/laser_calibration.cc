#include "calibration/laser_calibration.h"

#include "calibration/laser_refinement.h"
#include "calibration/plane_fit.h"
#include "calibration/stripe_clearance.h"
#include "frontend/io/input_error.h"
#include "frontend/util/median.h"

#include <opencv2/calib3d.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <sstream>

namespace stripeslam {
namespace {

cv::Mat CameraMatrix(const PinholeCamera& c) {
  return (cv::Mat_<double>(3, 3) << c.fx, 0, c.cx, 0, c.fy, c.cy, 0, 0, 1);
}

cv::Mat Distortion(const PinholeCamera& c) {
  return (cv::Mat_<double>(1, 5) << c.k1, c.k2, c.p1, c.p2, c.k3);
}

std::optional<Rigid3d> BoardPose(const PinholeCamera& camera,
                                 const BoardTarget& board,
                                 const std::vector<cv::Point2f>& corners) {
  cv::Vec3d rvec, tvec;
  if (!cv::solvePnP(board.ObjectPoints(),
                    corners,
                    CameraMatrix(camera),
                    Distortion(camera),
                    rvec,
                    tvec)) {
    return std::nullopt;
  }
  cv::Matx33d r;
  cv::Rodrigues(rvec, r);
  Eigen::Matrix3d rotation;
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 3; ++j) rotation(i, j) = r(i, j);
  }
  return Rigid3d(rotation, Eigen::Vector3d(tvec[0], tvec[1], tvec[2]));
}

// Where a pixel's ray meets the board plane, in cam0.
std::optional<Eigen::Vector3d> OnBoard(const PinholeCamera& camera,
                                       const Rigid3d& cam_from_board,
                                       const Eigen::Vector2d& pixel) {
  const auto ray = camera.PixelRay(pixel);
  if (!ray) return std::nullopt;
  const Eigen::Vector3d n = cam_from_board.rotation.col(2);
  const double along = n.dot(*ray);
  if (std::abs(along) < 1e-9) return std::nullopt;
  const double depth = n.dot(cam_from_board.translation) / along;
  if (depth <= 0) return std::nullopt;
  return Eigen::Vector3d(depth * *ray);
}

std::string TooFew(int with_board, int with_stripe, int needed) {
  return "too few views with both the board and the stripe (" +
         std::to_string(with_stripe) + " of " + std::to_string(with_board) +
         " with a board; need at least " + std::to_string(needed) +
         "). Hold the board at 3 or more distances and tilts with the "
         "stripe across it.";
}

}  // namespace

std::vector<StripePixel> StripePixelsOnBoard(
    const cv::Mat& image,
    const PinholeCamera& camera,
    const BoardTarget& board,
    const std::vector<cv::Point2f>& corners,
    const LaserHue& color) {
  const auto pose = BoardPose(camera, board, corners);
  if (!pose) return {};
  // Search the printed board only: the corner grid grown by less than the
  // outer squares (0.4 of a square), its edges sampled so the mask follows
  // the lens distortion.
  const std::vector<cv::Point3f> outline = board.Outline(0.4);
  std::vector<cv::Point> polygon;
  for (size_t k = 0; k < outline.size(); ++k) {
    const cv::Point3f& a = outline[k];
    const cv::Point3f& b = outline[(k + 1) % outline.size()];
    for (int step = 0; step < 16; ++step) {
      const double f = step / 16.0;
      const Eigen::Vector3d p(a.x + f * (b.x - a.x), a.y + f * (b.y - a.y), 0);
      const Eigen::Vector3d in_cam = *pose * p;
      if (in_cam.z() <= 0) return {};
      const Eigen::Vector2d uv = camera.Project(in_cam);
      polygon.emplace_back(static_cast<int>(std::lround(uv.x())),
                           static_cast<int>(std::lround(uv.y())));
    }
  }
  cv::Mat mask = cv::Mat::zeros(image.size(), CV_8U);
  cv::fillPoly(mask, std::vector<std::vector<cv::Point>>{polygon}, 255);
  return FindStripePixels(image, color, mask);
}

LaserCalibration CalibrateLaserFromViews(std::vector<LaserView> views,
                                         const PinholeCamera& camera,
                                         const LaserCalibrationOptions& options,
                                         const std::string& source) {
  LaserCalibration result;
  std::vector<Eigen::Vector3d> points;
  std::vector<std::pair<int, int>> owner;  // (view, stripe pixel)
  int with_board = 0, with_stripe = 0;
  for (size_t i = 0; i < views.size(); ++i) {
    LaserView& view = views[i];
    if (!view.board_found) continue;
    ++with_board;
    const auto pose = BoardPose(camera, options.board, view.corners);
    if (!pose) continue;
    view.cam_from_board = *pose;
    if (static_cast<int>(view.stripe_pixels.size()) <
        options.min_stripe_pixels) {
      continue;
    }
    ++with_stripe;
    view.used = true;
    for (size_t k = 0; k < view.stripe_pixels.size(); ++k) {
      if (auto p = OnBoard(camera, *pose, view.stripe_pixels[k])) {
        points.push_back(*p);
        owner.emplace_back(static_cast<int>(i), static_cast<int>(k));
      }
    }
  }
  if (with_board > 0 && with_stripe == 0) {
    throw InputError(source,
                     0,
                     "no stripe found on the board in any of " +
                         std::to_string(with_board) +
                         " views with a board: check --color (the laser's "
                         "colour: red, green, blue or a hue in degrees), that "
                         "the laser is on and crosses the board, and the "
                         "exposure");
  }
  const int needed = std::max(3, options.min_views);
  if (with_stripe < needed) {
    throw InputError(source, 0, TooFew(with_board, with_stripe, needed));
  }

  RansacOptions ransac;
  ransac.inlier_threshold_meters = options.ransac_threshold_m;
  const PlaneFit fit = FitPlaneRansac(points, ransac);
  result.ransac_plane = fit.plane;
  result.points = static_cast<int>(points.size());
  result.inliers = static_cast<int>(fit.inliers.size());
  if (fit.spread_meters(1) < options.min_spread_m) {
    char what[300];
    std::snprintf(what,
                  sizeof(what),
                  "degenerate poses: the stripe points lie along one line "
                  "(spread %.1f mm across it); move the board to different "
                  "distances and tilts so the stripe lines span the plane",
                  fit.spread_meters(1) * 1e3);
    throw InputError(source, 0, what);
  }

  // Inlier stripe pixels per used view into the refinement.
  std::vector<std::vector<int>> inliers(views.size());
  for (int index : fit.inliers) {
    inliers[owner[index].first].push_back(owner[index].second);
  }
  std::vector<LaserRefinementView> refine;
  std::vector<int> refine_view;
  const std::vector<cv::Point3f> object = options.board.ObjectPoints();
  for (size_t i = 0; i < views.size(); ++i) {
    LaserView& view = views[i];
    if (!view.used) continue;
    view.inliers = static_cast<int>(inliers[i].size());
    LaserRefinementView r;
    r.cam_from_board = view.cam_from_board;
    // Corners under the stripe are left out (CornersClearOfStripe).
    std::vector<StripePixel> stripe;
    if (options.drop_corners_under_stripe) {
      for (const Eigen::Vector2d& pixel : view.stripe_pixels) {
        StripePixel p;
        p.pixel = pixel;
        p.search_axis = view.stripe_search_axis;
        p.width_px = view.stripe_width_px;
        stripe.push_back(p);
      }
    }
    const std::vector<bool> clear =
        CornersClearOfStripe(view.corners, options.board, stripe);
    for (size_t k = 0; k < object.size(); ++k) {
      if (!clear[k]) continue;
      r.corners_in_board.emplace_back(object[k].x, object[k].y, object[k].z);
      r.corner_pixels.emplace_back(view.corners[k].x, view.corners[k].y);
    }
    r.search_axis = view.stripe_search_axis;
    for (int k : inliers[i]) {
      r.stripe_pixels.push_back(view.stripe_pixels[k]);
      r.stripe_std_px.push_back(view.stripe_std_px.size() ==
                                        view.stripe_pixels.size()
                                    ? view.stripe_std_px[k]
                                    : 0.1);
    }
    refine.push_back(std::move(r));
    refine_view.push_back(static_cast<int>(i));
  }
  const LaserRefinementResult refined = RefineLaserPlane(
      camera, fit.plane, &refine, options.weight_stripe_pixels);
  if (!refined.std) {
    throw InputError(source,
                     0,
                     "degenerate poses: the plane is not determined by these "
                     "views (rank-deficient covariance); add views at other "
                     "distances and tilts");
  }
  result.plane = refined.plane;
  result.std = refined.std;
  result.stripe_rms_px = refined.stripe_rms_px;
  result.corner_rms_px = refined.corner_rms_px;

  // Plane RMS over the inlier stripe points on the refined boards.
  double sum = 0;
  int count = 0;
  for (size_t j = 0; j < refine.size(); ++j) {
    LaserView& view = views[refine_view[j]];
    view.cam_from_board = refine[j].cam_from_board;
    for (const Eigen::Vector2d& pixel : refine[j].stripe_pixels) {
      if (auto p = OnBoard(camera, view.cam_from_board, pixel)) {
        const double e = result.plane.Distance(*p);
        sum += e * e;
        ++count;
      }
    }
  }
  result.plane_rms_mm = count ? 1e3 * std::sqrt(sum / count) : 0;
  result.views = std::move(views);
  return result;
}

LaserCalibration CalibrateLaserFromImages(
    const std::vector<std::string>& images,
    const PinholeCamera& camera,
    const LaserCalibrationOptions& options,
    const std::string& source) {
  std::vector<LaserView> views;
  int found = 0;
  for (const std::string& path : images) {
    LaserView view;
    view.image = path;
    const cv::Mat image = cv::imread(path, cv::IMREAD_COLOR);
    if (image.empty()) throw InputError(path, 0, "cannot decode the image");
    if (image.cols != camera.width || image.rows != camera.height) {
      throw InputError(path,
                       0,
                       "image is " + std::to_string(image.cols) + "x" +
                           std::to_string(image.rows) +
                           " but the camera file is for " +
                           std::to_string(camera.width) + "x" +
                           std::to_string(camera.height));
    }
    if (auto corners = FindBoard(image, options.board)) {
      view.board_found = true;
      ++found;
      view.corners = std::move(*corners);
      std::vector<double> widths;
      for (const StripePixel& p : StripePixelsOnBoard(
               image, camera, options.board, view.corners, options.color)) {
        view.stripe_pixels.push_back(p.pixel);
        view.stripe_std_px.push_back(p.centre_std_px);
        view.stripe_search_axis = p.search_axis;
        widths.push_back(p.width_px);
      }
      if (!widths.empty()) {
        view.stripe_width_px = UpperMedianInPlace(&widths);
      }
    }
    views.push_back(std::move(view));
  }
  if (found == 0) {
    throw InputError(source,
                     0,
                     "no board found in any of " +
                         std::to_string(images.size()) +
                         " images: check --board (inner corners COLSxROWS) "
                         "and --pattern");
  }
  return CalibrateLaserFromViews(std::move(views), camera, options, source);
}

std::string FormatLaserReport(const LaserCalibration& c) {
  std::ostringstream out;
  char line[320];
  const Eigen::Vector3d& n = c.plane.normal;
  std::snprintf(line,
                sizeof(line),
                "laser plane in cam0: n = [%.5f, %.5f, %.5f], d = %.5f m\n",
                n.x(),
                n.y(),
                n.z(),
                c.plane.d);
  out << line;
  if (c.std) {
    std::snprintf(line,
                  sizeof(line),
                  "std: tilts %.4f deg, %.4f deg; d %.3f mm\n",
                  (*c.std)(0) * 180 / M_PI,
                  (*c.std)(1) * 180 / M_PI,
                  (*c.std)(2) * 1e3);
    out << line;
  }
  const double change_deg =
      std::acos(
          std::min(1.0, std::abs(c.plane.normal.dot(c.ransac_plane.normal)))) *
      180 / M_PI;
  std::snprintf(line,
                sizeof(line),
                "plane RMS %.3f mm; stripe %.3f px and corners %.3f px RMS; "
                "refinement moved the RANSAC plane %.3f deg, %.3f mm\n",
                c.plane_rms_mm,
                c.stripe_rms_px,
                c.corner_rms_px,
                change_deg,
                std::abs(c.plane.d - c.ransac_plane.d) * 1e3);
  out << line;
  int used = 0;
  for (const LaserView& view : c.views) {
    used += view.used;
    const std::string name = std::filesystem::path(view.image).filename();
    if (!view.board_found) {
      std::snprintf(
          line, sizeof(line), "  %-36s no board found\n", name.c_str());
    } else if (!view.used) {
      std::snprintf(line,
                    sizeof(line),
                    "  %-36s no stripe on the board (%zu pixels)\n",
                    name.c_str(),
                    view.stripe_pixels.size());
    } else {
      std::snprintf(line,
                    sizeof(line),
                    "  %-36s %zu stripe pixels, %d inliers\n",
                    name.c_str(),
                    view.stripe_pixels.size(),
                    view.inliers);
    }
    out << line;
  }
  std::snprintf(line,
                sizeof(line),
                "%d views used of %zu; %d of %d stripe points inliers\n",
                used,
                c.views.size(),
                c.inliers,
                c.points);
  out << line;
  return out.str();
}

}  // namespace stripeslam
