#pragma once

#include "backend/scan_matching/weighted_point.h"

#include <Eigen/Core>

#include <memory>
#include <vector>

namespace stripeslam {

struct LikelihoodGridOptions {
  double resolution_meters = 0.05;
  // Width of the Gaussian stamped around every map point: the likelihood of
  // a point at distance d from the nearest map point is exp(-d^2 / 2 s^2).
  double sigma_meters = 0.06;
  // Margin around the map points' bounding box, so points that moved out of
  // the map during a search still score (as zero) inside the array.
  double padding_meters = 1.0;
};

// A likelihood field over the plane built from 2D map points: a flat array
// of values in [0, 1] (1 on a map point), cell (0, 0) centred on `origin`.
// Also holds the max-pyramid used by branch and bound: level h stores, for
// cell c, the maximum over the 2^h x 2^h cells [c, c + 2^h).
class LikelihoodGrid {
 public:
  LikelihoodGrid() = default;
  // Builds the field from `points_in_map` (weights ignored).
  LikelihoodGrid(const WeightedPoints2D& points_in_map,
                 const LikelihoodGridOptions& options);

  int width() const { return width_; }
  int height() const { return height_; }
  double resolution() const { return resolution_; }
  const Eigen::Vector2d& origin() const { return origin_; }
  bool empty() const { return width_ == 0; }

  // Continuous cell coordinates of a point in the map frame (cell centres
  // at integers).
  Eigen::Vector2d ToCell(const Eigen::Vector2d& point_in_map) const {
    return (point_in_map - origin_) / resolution_;
  }
  Eigen::Vector2d CellCenter(int cx, int cy) const {
    return origin_ + resolution_ * Eigen::Vector2d(cx, cy);
  }

  // The value at an integer cell, 0 outside.
  float Value(int cx, int cy) const {
    if (cx < 0 || cy < 0 || cx >= width_ || cy >= height_) return 0.f;
    return values_[static_cast<size_t>(cy) * width_ + cx];
  }
  const std::vector<float>& values() const { return values_; }

  // Max-pyramid level `level` (0 is the field itself), built on first use
  // up to `level`. Index with PyramidValue.
  void EnsurePyramid(int levels) const;
  int pyramid_levels() const { return static_cast<int>(pyramid_.size()); }
  // max over [cx, cx + 2^level) x [cy, cy + 2^level), 0 outside.
  float PyramidValue(int level, int cx, int cy) const {
    const Level& l = pyramid_[static_cast<size_t>(level)];
    const int x = cx + l.shift, y = cy + l.shift;
    if (x < 0 || y < 0 || x >= l.width || y >= l.height) return 0.f;
    return l.values[static_cast<size_t>(y) * l.width + x];
  }

 private:
  struct Level {
    int shift = 0;  // 2^level - 1: the level also covers negative cells
    int width = 0, height = 0;
    std::vector<float> values;
  };

  int width_ = 0, height_ = 0;
  double resolution_ = 0.05;
  Eigen::Vector2d origin_ = Eigen::Vector2d::Zero();
  std::vector<float> values_;
  mutable std::vector<Level> pyramid_;
};

}  // namespace stripeslam
