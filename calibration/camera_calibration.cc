#include "calibration/camera_calibration.h"

#include "calibration/stripe_clearance.h"
#include "frontend/io/input_error.h"
#include "frontend/util/median.h"

#include <opencv2/calib3d.hpp>
#include <opencv2/imgcodecs.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <sstream>

namespace stripeslam {
namespace {

constexpr double kDegrees = 180.0 / M_PI;

cv::Vec3d BoardNormalInCamera(const cv::Vec3d& rvec) {
  cv::Matx33d r;
  cv::Rodrigues(rvec, r);
  return cv::Vec3d(r(0, 2), r(1, 2), r(2, 2));
}

double AngleDeg(const cv::Vec3d& a, const cv::Vec3d& b) {
  const double c = std::abs(a.dot(b)) / (cv::norm(a) * cv::norm(b));
  return std::acos(std::min(1.0, c)) * kDegrees;
}

std::string TooFewViews(int found, int needed) {
  return "too few views with the board found (" + std::to_string(found) +
         ", need at least " + std::to_string(needed) +
         "; 10-20 views with the board tilted 20-45 degrees in different "
         "directions calibrate well). Check --board (inner corners, "
         "COLSxROWS) and --pattern.";
}

}  // namespace

CameraCalibration CalibrateFromViews(std::vector<CalibrationView> views,
                                     cv::Size image_size,
                                     const CameraCalibrationOptions& options,
                                     const std::string& source) {
  CameraCalibration result;
  const std::vector<cv::Point3f> object = options.board.ObjectPoints();
  std::vector<int> active;
  for (size_t i = 0; i < views.size(); ++i) {
    if (views[i].board_found) active.push_back(static_cast<int>(i));
  }
  const int needed = std::max(3, options.min_views);
  if (static_cast<int>(active.size()) < needed) {
    throw InputError(source, 0, TooFewViews(active.size(), needed));
  }
  int flags = 0;
  if (!options.fit_k3) flags |= cv::CALIB_FIX_K3;

  cv::Mat k, dist, std_intrinsics, std_extrinsics, per_view;
  std::vector<cv::Mat> rvecs, tvecs;
  double rms = 0;
  for (int round = 0; round < 4; ++round) {
    std::vector<std::vector<cv::Point3f>> object_points;
    std::vector<std::vector<cv::Point2f>> image_points;
    for (int i : active) {
      const CalibrationView& view = views[i];
      object_points.emplace_back();
      image_points.emplace_back();
      for (size_t c = 0; c < view.corners.size(); ++c) {
        if (!view.corner_used.empty() && !view.corner_used[c]) continue;
        object_points.back().push_back(object[c]);
        image_points.back().push_back(view.corners[c]);
      }
    }
    k = cv::Mat();
    dist = cv::Mat();
    rms = cv::calibrateCamera(object_points,
                              image_points,
                              image_size,
                              k,
                              dist,
                              rvecs,
                              tvecs,
                              std_intrinsics,
                              std_extrinsics,
                              per_view,
                              flags);
    std::vector<double> errors;
    for (size_t j = 0; j < active.size(); ++j) {
      errors.push_back(per_view.at<double>(static_cast<int>(j)));
    }
    const double limit = std::max(options.reject_floor_px,
                                  options.reject_factor * Median(errors));
    std::vector<int> kept;
    for (size_t j = 0; j < active.size(); ++j) {
      if (errors[j] <= limit) kept.push_back(active[j]);
    }
    if (kept.size() == active.size() ||
        static_cast<int>(kept.size()) < needed) {
      break;
    }
    result.rejected_views += static_cast<int>(active.size() - kept.size());
    active = kept;
  }

  PinholeCamera& camera = result.camera;
  camera.width = image_size.width;
  camera.height = image_size.height;
  camera.fx = k.at<double>(0, 0);
  camera.fy = k.at<double>(1, 1);
  camera.cx = k.at<double>(0, 2);
  camera.cy = k.at<double>(1, 2);
  camera.k1 = dist.at<double>(0);
  camera.k2 = dist.at<double>(1);
  camera.p1 = dist.at<double>(2);
  camera.p2 = dist.at<double>(3);
  camera.k3 = dist.total() > 4 ? dist.at<double>(4) : 0.0;
  for (int j = 0; j < 9 && j < static_cast<int>(std_intrinsics.total()); ++j) {
    result.std_intrinsics.push_back(std_intrinsics.at<double>(j));
  }
  result.rms_px = rms;

  std::vector<cv::Vec3d> normals;
  for (size_t j = 0; j < active.size(); ++j) {
    CalibrationView& view = views[active[j]];
    view.used = true;
    view.rms_px = per_view.at<double>(static_cast<int>(j));
    view.rvec = cv::Vec3d(rvecs[j]);
    view.tvec = cv::Vec3d(tvecs[j]);
    normals.push_back(BoardNormalInCamera(view.rvec));
    view.board_tilt_deg = AngleDeg(normals.back(), cv::Vec3d(0, 0, 1));
  }
  for (size_t a = 0; a < normals.size(); ++a) {
    for (size_t b = a + 1; b < normals.size(); ++b) {
      result.tilt_spread_deg =
          std::max(result.tilt_spread_deg, AngleDeg(normals[a], normals[b]));
    }
  }
  // Views not used (outliers): report their error under the final model.
  for (CalibrationView& view : views) {
    if (!view.board_found || view.used) continue;
    cv::Vec3d rvec, tvec;
    if (cv::solvePnP(object, view.corners, k, dist, rvec, tvec)) {
      std::vector<cv::Point2f> projected;
      cv::projectPoints(object, rvec, tvec, k, dist, projected);
      double sum = 0;
      for (size_t i = 0; i < projected.size(); ++i) {
        const cv::Point2f d = projected[i] - view.corners[i];
        sum += d.dot(d);
      }
      view.rms_px = std::sqrt(sum / projected.size());
    }
  }
  result.views = std::move(views);

  // With every board seen from about the same direction the focal length
  // trades against the distance: refuse rather than write a guess.
  const double fx_relative_std =
      result.std_intrinsics.empty() ? 0 : result.std_intrinsics[0] / camera.fx;
  if (result.tilt_spread_deg < 5 || !(fx_relative_std < 0.05)) {
    char what[320];
    std::snprintf(what,
                  sizeof(what),
                  "degenerate poses: the board normals span only %.1f "
                  "degrees and the focal length is uncertain to %.1f%%; "
                  "tilt the board 20-45 degrees about different axes "
                  "between views",
                  result.tilt_spread_deg,
                  100 * fx_relative_std);
    throw InputError(source, 0, what);
  }
  return result;
}

CameraCalibration CalibrateCameraFromImages(
    const std::vector<std::string>& images,
    const CameraCalibrationOptions& options,
    const std::string& source) {
  std::vector<CalibrationView> views;
  cv::Size size;
  for (const std::string& path : images) {
    CalibrationView view;
    view.image = path;
    const cv::Mat image = cv::imread(path, cv::IMREAD_COLOR);
    if (image.empty()) {
      throw InputError(path, 0, "cannot decode the image");
    }
    if (size.area() == 0) {
      size = image.size();
    } else if (image.size() != size) {
      throw InputError(path,
                       0,
                       "image size differs from the first image's (" +
                           std::to_string(size.width) + "x" +
                           std::to_string(size.height) +
                           "): use one camera mode for the whole capture");
    }
    if (auto corners = FindBoard(image, options.board)) {
      view.board_found = true;
      view.corners = std::move(*corners);
      if (options.laser_color && image.channels() == 3) {
        view.corner_used = CornersClearOfStripe(
            view.corners,
            options.board,
            StripePixelsInsideCorners(
                image, view.corners, options.board, *options.laser_color));
      }
    }
    views.push_back(std::move(view));
  }
  int found = 0;
  for (const auto& view : views) found += view.board_found;
  if (found == 0) {
    throw InputError(source,
                     0,
                     "no board found in any of " +
                         std::to_string(images.size()) +
                         " images: check --board (inner corners COLSxROWS, "
                         "e.g. 9x6 for a 10x7-square chessboard) and "
                         "--pattern");
  }
  return CalibrateFromViews(std::move(views), size, options, source);
}

std::string FormatCameraReport(const CameraCalibration& calibration) {
  const PinholeCamera& c = calibration.camera;
  std::ostringstream out;
  char line[256];
  std::snprintf(line,
                sizeof(line),
                "camera %dx%d: fx %.3f fy %.3f cx %.3f cy %.3f\n",
                c.width,
                c.height,
                c.fx,
                c.fy,
                c.cx,
                c.cy);
  out << line;
  std::snprintf(line,
                sizeof(line),
                "radtan: k1 %.5f k2 %.5f p1 %.6f p2 %.6f k3 %.5f\n",
                c.k1,
                c.k2,
                c.p1,
                c.p2,
                c.k3);
  out << line;
  const auto& s = calibration.std_intrinsics;
  if (s.size() >= 4) {
    std::snprintf(line,
                  sizeof(line),
                  "std: fx %.3f fy %.3f cx %.3f cy %.3f [px]\n",
                  s[0],
                  s[1],
                  s[2],
                  s[3]);
    out << line;
  }
  int used = 0, found = 0;
  for (const auto& view : calibration.views) {
    used += view.used;
    found += view.board_found;
    std::snprintf(line,
                  sizeof(line),
                  "  %-40s %s",
                  std::filesystem::path(view.image).filename().c_str(),
                  !view.board_found ? "no board found\n" : "");
    out << line;
    if (view.board_found) {
      std::snprintf(line,
                    sizeof(line),
                    "%.3f px%s\n",
                    view.rms_px,
                    view.used ? "" : "  (rejected: outlier)");
      out << line;
    }
  }
  std::snprintf(
      line,
      sizeof(line),
      "%d views used of %zu images (%d without a board, %d rejected), "
      "reprojection RMS %.3f px, board normals span %.0f deg\n",
      used,
      calibration.views.size(),
      static_cast<int>(calibration.views.size()) - found,
      calibration.rejected_views,
      calibration.rms_px,
      calibration.tilt_spread_deg);
  out << line;
  return out.str();
}

}  // namespace stripeslam
