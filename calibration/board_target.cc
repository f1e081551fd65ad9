#include "calibration/board_target.h"

#include "frontend/io/input_error.h"

#include <opencv2/calib3d.hpp>
#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace stripeslam {

std::vector<cv::Point3f> BoardTarget::ObjectPoints() const {
  std::vector<cv::Point3f> points;
  for (int r = 0; r < rows; ++r) {
    for (int c = 0; c < cols; ++c) {
      const double x = pattern == BoardPattern::kAsymmetricCircles
                           ? (2 * c + r % 2) * square_m
                           : c * square_m;
      points.emplace_back(
          static_cast<float>(x), static_cast<float>(r * square_m), 0.0f);
    }
  }
  return points;
}

std::vector<cv::Point3f> BoardTarget::Outline(double margin_squares) const {
  const double width = pattern == BoardPattern::kAsymmetricCircles
                           ? (2 * (cols - 1) + 1) * square_m
                           : (cols - 1) * square_m;
  const double height = (rows - 1) * square_m;
  const float m = static_cast<float>(margin_squares * square_m);
  const float w = static_cast<float>(width), h = static_cast<float>(height);
  return {{-m, -m, 0}, {w + m, -m, 0}, {w + m, h + m, 0}, {-m, h + m, 0}};
}

BoardTarget ParseBoardTarget(const std::string& cols_x_rows,
                             double square_m,
                             const std::string& pattern) {
  BoardTarget board;
  char x = 0;
  char rest = 0;
  if (std::sscanf(cols_x_rows.c_str(),
                  "%d%c%d%c",
                  &board.cols,
                  &x,
                  &board.rows,
                  &rest) != 3 ||
      (x != 'x' && x != 'X') || board.cols < 2 || board.rows < 2) {
    throw InputError(
        "--board",
        0,
        "'" + cols_x_rows + "' is not COLSxROWS of inner corners, e.g. 9x6");
  }
  if (!(square_m > 0) || square_m > 1) {
    throw InputError("--square",
                     0,
                     "the square size is in metres, e.g. 0.025 (got " +
                         std::to_string(square_m) + ")");
  }
  board.square_m = square_m;
  if (pattern == "chessboard") {
    board.pattern = BoardPattern::kChessboard;
  } else if (pattern == "circles") {
    board.pattern = BoardPattern::kCircles;
  } else if (pattern == "acircles") {
    board.pattern = BoardPattern::kAsymmetricCircles;
  } else {
    throw InputError(
        "--pattern",
        0,
        "'" + pattern + "' is not chessboard, circles or acircles");
  }
  return board;
}

namespace {

// Corner detection gets slow on large photos (seconds per image, more when
// the board is not there): it runs on a copy at most this wide/high, the
// corners are then refined on the full image.
constexpr int kMaxDetectionSide = 1280;

}  // namespace

double CornerSpacing(const std::vector<cv::Point2f>& corners,
                     const BoardTarget& board) {
  double spacing = 1e9;
  for (int r = 0; r < board.rows; ++r) {
    for (int c = 0; c + 1 < board.cols; ++c) {
      const cv::Point2f d =
          corners[r * board.cols + c + 1] - corners[r * board.cols + c];
      spacing = std::min(spacing, static_cast<double>(std::hypot(d.x, d.y)));
    }
  }
  return spacing;
}

std::optional<std::vector<cv::Point2f>> FindBoard(const cv::Mat& image,
                                                  const BoardTarget& board) {
  cv::Mat gray;
  if (image.channels() == 3) {
    cv::cvtColor(image, gray, cv::COLOR_BGR2GRAY);
  } else {
    gray = image;
  }
  const double scale = std::min(
      1.0,
      static_cast<double>(kMaxDetectionSide) / std::max(gray.cols, gray.rows));
  cv::Mat small = gray;
  if (scale < 1) {
    cv::resize(gray, small, cv::Size(), scale, scale, cv::INTER_AREA);
  }
  std::vector<cv::Point2f> corners;
  if (board.pattern != BoardPattern::kChessboard) {
    const int flags = board.pattern == BoardPattern::kCircles
                          ? cv::CALIB_CB_SYMMETRIC_GRID
                          : cv::CALIB_CB_ASYMMETRIC_GRID;
    if (!cv::findCirclesGrid(gray, board.PatternSize(), corners, flags)) {
      return std::nullopt;
    }
    return corners;
  }
  bool found = cv::findChessboardCorners(
      small,
      board.PatternSize(),
      corners,
      cv::CALIB_CB_ADAPTIVE_THRESH | cv::CALIB_CB_NORMALIZE_IMAGE);
  bool subpixel = false;
  if (!found) {
    // The sector-based detector copes better with blur, small squares and
    // a bright stripe across the board; its corners are already subpixel.
    found = cv::findChessboardCornersSB(
        small,
        board.PatternSize(),
        corners,
        cv::CALIB_CB_EXHAUSTIVE | cv::CALIB_CB_ACCURACY);
    subpixel = found && scale == 1;
  }
  if (!found) return std::nullopt;
  if (subpixel) return corners;
  // Back to full-image pixels (pixel centres at integers in both).
  for (cv::Point2f& c : corners) {
    c.x = static_cast<float>((c.x + 0.5) / scale - 0.5);
    c.y = static_cast<float>((c.y + 0.5) / scale - 0.5);
  }
  // Refine within a window well inside one square.
  const int half =
      std::clamp(static_cast<int>(CornerSpacing(corners, board) / 3), 2, 11);
  cv::cornerSubPix(
      gray,
      corners,
      cv::Size(half, half),
      cv::Size(-1, -1),
      cv::TermCriteria(
          cv::TermCriteria::EPS + cv::TermCriteria::COUNT, 50, 1e-4));
  return corners;
}

}  // namespace stripeslam
