#include "backend/scan_matching/likelihood_grid.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <unordered_set>

namespace stripeslam {

WeightedPoints2D VoxelFilter(const WeightedPoints2D& points,
                             double cell_meters) {
  if (cell_meters <= 0) return points;
  WeightedPoints2D kept;
  kept.reserve(points.size());
  std::unordered_set<int64_t> seen;
  seen.reserve(points.size() * 2);
  for (const WeightedPoint2D& p : points) {
    const int64_t ix =
        static_cast<int64_t>(std::floor(p.point.x() / cell_meters));
    const int64_t iy =
        static_cast<int64_t>(std::floor(p.point.y() / cell_meters));
    // Shift as unsigned: a left shift of a negative signed value is UB.
    const uint64_t key = (static_cast<uint64_t>(ix) << 32) ^
                         (static_cast<uint64_t>(iy) & 0xffffffffULL);
    if (seen.insert(static_cast<int64_t>(key)).second) kept.push_back(p);
  }
  return kept;
}

LikelihoodGrid::LikelihoodGrid(const WeightedPoints2D& points_in_map,
                               const LikelihoodGridOptions& options)
    : resolution_(options.resolution_meters) {
  if (points_in_map.empty()) return;
  Eigen::Vector2d lo = points_in_map[0].point, hi = lo;
  for (const WeightedPoint2D& p : points_in_map) {
    lo = lo.cwiseMin(p.point);
    hi = hi.cwiseMax(p.point);
  }
  const double margin = options.padding_meters + 3 * options.sigma_meters;
  lo.array() -= margin;
  hi.array() += margin;
  origin_ = lo;
  width_ = static_cast<int>(std::ceil((hi.x() - lo.x()) / resolution_)) + 1;
  height_ = static_cast<int>(std::ceil((hi.y() - lo.y()) / resolution_)) + 1;
  values_.assign(static_cast<size_t>(width_) * height_, 0.f);

  // Stamp a Gaussian of radius 3 sigma around each point, keep the max.
  const double inv_two_sigma2 =
      1.0 / (2 * options.sigma_meters * options.sigma_meters);
  const int radius =
      static_cast<int>(std::ceil(3 * options.sigma_meters / resolution_));
  for (const WeightedPoint2D& p : points_in_map) {
    const Eigen::Vector2d cell = ToCell(p.point);
    const int cx = static_cast<int>(std::lround(cell.x()));
    const int cy = static_cast<int>(std::lround(cell.y()));
    for (int y = std::max(0, cy - radius);
         y <= std::min(height_ - 1, cy + radius);
         ++y) {
      const double dy = (y - cell.y()) * resolution_;
      float* row = &values_[static_cast<size_t>(y) * width_];
      for (int x = std::max(0, cx - radius);
           x <= std::min(width_ - 1, cx + radius);
           ++x) {
        const double dx = (x - cell.x()) * resolution_;
        const float v =
            static_cast<float>(std::exp(-(dx * dx + dy * dy) * inv_two_sigma2));
        row[x] = std::max(row[x], v);
      }
    }
  }
}

void LikelihoodGrid::EnsurePyramid(int levels) const {
  if (pyramid_.empty()) {
    Level base;
    base.width = width_;
    base.height = height_;
    base.values = values_;
    pyramid_.push_back(std::move(base));
  }
  while (static_cast<int>(pyramid_.size()) < levels) {
    const int level = static_cast<int>(pyramid_.size());
    const int half = 1 << (level - 1);
    Level next;
    next.shift = (1 << level) - 1;
    next.width = width_ + next.shift;
    next.height = height_ + next.shift;
    next.values.resize(static_cast<size_t>(next.width) * next.height);
    // max over [c, c + 2 half) = max of the two halves, in x and y.
    for (int y = 0; y < next.height; ++y) {
      const int cy = y - next.shift;
      for (int x = 0; x < next.width; ++x) {
        const int cx = x - next.shift;
        const int prev = level - 1;
        next.values[static_cast<size_t>(y) * next.width + x] =
            std::max(std::max(PyramidValue(prev, cx, cy),
                              PyramidValue(prev, cx + half, cy)),
                     std::max(PyramidValue(prev, cx, cy + half),
                              PyramidValue(prev, cx + half, cy + half)));
      }
    }
    pyramid_.push_back(std::move(next));
  }
}

}  // namespace stripeslam
