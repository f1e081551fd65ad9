#pragma once

#include <Eigen/Core>

#include <cmath>
#include <cstddef>

namespace stripeslam {

// The cell arithmetic of a 2D grid: square cells of `resolution_meters`,
// cell (0, 0) has its lower-left corner at `origin_in_world`, x (columns)
// grows with world x and y (rows) with world y. Row 0 is the BOTTOM row;
// image writers flip it. Kept inline: it sits in the ray-casting loop.
class GridGeometry {
 public:
  GridGeometry() = default;
  GridGeometry(double resolution_meters,
               const Eigen::Vector2d& origin_in_world,
               int width_cells,
               int height_cells)
      : resolution_meters_(resolution_meters),
        origin_in_world_(origin_in_world),
        width_cells_(width_cells),
        height_cells_(height_cells) {}

  double resolution_meters() const { return resolution_meters_; }
  const Eigen::Vector2d& origin_in_world() const { return origin_in_world_; }
  int width_cells() const { return width_cells_; }
  int height_cells() const { return height_cells_; }
  size_t num_cells() const {
    return static_cast<size_t>(width_cells_) *
           static_cast<size_t>(height_cells_);
  }
  // World coordinates of the upper-right corner of the last cell.
  Eigen::Vector2d max_corner_in_world() const {
    return origin_in_world_ +
           resolution_meters_ * Eigen::Vector2d(width_cells_, height_cells_);
  }

  // Continuous cell coordinates: the cell containing the point is their
  // floor, a cell centre is at (i + 0.5, j + 0.5).
  Eigen::Vector2d ToCellCoordinates(
      const Eigen::Vector2d& point_in_world) const {
    return (point_in_world - origin_in_world_) / resolution_meters_;
  }
  // The cell containing `point_in_world` (may lie outside the grid).
  Eigen::Vector2i CellIndexOf(const Eigen::Vector2d& point_in_world) const {
    const Eigen::Vector2d c = ToCellCoordinates(point_in_world);
    return Eigen::Vector2i(static_cast<int>(std::floor(c.x())),
                           static_cast<int>(std::floor(c.y())));
  }
  Eigen::Vector2d CellCenterInWorld(const Eigen::Vector2i& cell) const {
    return origin_in_world_ + resolution_meters_ * (cell.cast<double>() +
                                                    Eigen::Vector2d(0.5, 0.5));
  }
  bool Contains(const Eigen::Vector2i& cell) const {
    return cell.x() >= 0 && cell.y() >= 0 && cell.x() < width_cells_ &&
           cell.y() < height_cells_;
  }
  // Row-major, row 0 at the bottom.
  size_t FlatIndex(const Eigen::Vector2i& cell) const {
    return static_cast<size_t>(cell.y()) * static_cast<size_t>(width_cells_) +
           static_cast<size_t>(cell.x());
  }
  Eigen::Vector2i CellOfFlatIndex(size_t index) const {
    return Eigen::Vector2i(static_cast<int>(index % width_cells_),
                           static_cast<int>(index / width_cells_));
  }

 private:
  double resolution_meters_ = 0.05;
  Eigen::Vector2d origin_in_world_ = Eigen::Vector2d::Zero();
  int width_cells_ = 0;
  int height_cells_ = 0;
};

}  // namespace stripeslam
