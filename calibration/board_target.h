#pragma once

#include <opencv2/core.hpp>

#include <optional>
#include <string>
#include <vector>

namespace stripeslam {

enum class BoardPattern { kChessboard, kCircles, kAsymmetricCircles };

// A calibration target: `cols` x `rows` inner corners (chessboard) or
// circle centres, `square_m` apart.
struct BoardTarget {
  int cols = 9, rows = 6;
  double square_m = 0.025;
  BoardPattern pattern = BoardPattern::kChessboard;

  cv::Size PatternSize() const { return cv::Size(cols, rows); }
  // The corners in the board frame (z = 0), in OpenCV's detection order.
  std::vector<cv::Point3f> ObjectPoints() const;
  // The board's outline in the board frame: the corner grid grown by
  // `margin_squares` squares on each side (0.5 stays on the printed
  // squares of a chessboard).
  std::vector<cv::Point3f> Outline(double margin_squares) const;
};

// Parses --board COLSxROWS, --square METRES, --pattern NAME; throws
// InputError("--board" / "--square" / "--pattern", 0, ...) on nonsense.
BoardTarget ParseBoardTarget(const std::string& cols_x_rows,
                             double square_m,
                             const std::string& pattern);

// Smallest spacing of neighbouring corners in the image [px]: the scale
// of corner refinement windows and of the stripe's clearance.
double CornerSpacing(const std::vector<cv::Point2f>& corners,
                     const BoardTarget& board);

// Finds the target in an 8-bit image (grey or BGR) with subpixel corners;
// empty when it is not (all) visible.
std::optional<std::vector<cv::Point2f>> FindBoard(const cv::Mat& image,
                                                  const BoardTarget& board);

}  // namespace stripeslam
