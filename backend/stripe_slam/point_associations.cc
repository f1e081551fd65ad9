#include "backend/stripe_slam/point_associations.h"

#include <Eigen/Eigenvalues>

#include <cmath>
#include <cstdint>
#include <unordered_map>

namespace stripeslam {
namespace {

// A uniform hash grid over the points; cells are as big as the largest
// query radius, so a query looks at the 3x3 cells around it.
class PointGrid {
 public:
  PointGrid(const std::vector<Eigen::Vector2d>& points,
            const std::vector<bool>& usable,
            double cell_m)
      : points_(points), cell_m_(cell_m) {
    for (size_t i = 0; i < points.size(); ++i) {
      if (usable[i]) cells_[Key(points[i])].push_back(static_cast<int>(i));
    }
  }

  template <typename Visit>
  void ForNeighbours(const Eigen::Vector2d& p, Visit visit) const {
    const int64_t cx = Cell(p.x()), cy = Cell(p.y());
    for (int64_t dx = -1; dx <= 1; ++dx) {
      for (int64_t dy = -1; dy <= 1; ++dy) {
        const auto it = cells_.find(Pack(cx + dx, cy + dy));
        if (it == cells_.end()) continue;
        for (int index : it->second) visit(index);
      }
    }
  }

 private:
  int64_t Cell(double v) const {
    return static_cast<int64_t>(std::floor(v / cell_m_));
  }
  static int64_t Pack(int64_t x, int64_t y) {
    // Shift as unsigned: a left shift of a negative signed value is UB.
    return static_cast<int64_t>((static_cast<uint64_t>(x) << 32) ^
                                (static_cast<uint64_t>(y) & 0xffffffffULL));
  }
  int64_t Key(const Eigen::Vector2d& p) const {
    return Pack(Cell(p.x()), Cell(p.y()));
  }

  const std::vector<Eigen::Vector2d>& points_;
  double cell_m_;
  std::unordered_map<int64_t, std::vector<int>> cells_;
};

}  // namespace

std::vector<PointAssociation> AssociatePoints(
    const std::vector<StripeObservation>& observations,
    const std::vector<Eigen::Vector2d>& points,
    const std::vector<bool>& usable,
    const AssociationOptions& options) {
  const PointGrid grid(
      points, usable, std::max(options.radius_m, options.normal_radius_m));
  const double radius2 = options.radius_m * options.radius_m;
  const double normal_radius2 =
      options.normal_radius_m * options.normal_radius_m;

  // Local line at a target point, cached: the normal or NaN if the
  // neighbourhood is not a thin line.
  std::unordered_map<int, Eigen::Vector2d> line_cache;
  const auto line_normal = [&](int b) -> Eigen::Vector2d {
    const auto cached = line_cache.find(b);
    if (cached != line_cache.end()) return cached->second;
    Eigen::Vector2d mean = Eigen::Vector2d::Zero();
    int count = 0;
    std::vector<int> members;
    grid.ForNeighbours(points[b], [&](int j) {
      if (observations[j].keyframe != observations[b].keyframe) return;
      if ((points[j] - points[b]).squaredNorm() > normal_radius2) return;
      members.push_back(j);
      mean += points[j];
      ++count;
    });
    Eigen::Vector2d normal(std::nan(""), std::nan(""));
    if (count >= options.min_line_points) {
      mean /= count;
      Eigen::Matrix2d scatter = Eigen::Matrix2d::Zero();
      for (int j : members) {
        const Eigen::Vector2d d = points[j] - mean;
        scatter += d * d.transpose();
      }
      const Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d> eigen(scatter);
      const double thin = eigen.eigenvalues()(0), wide = eigen.eigenvalues()(1);
      if (wide > 0 &&
          std::sqrt(std::max(thin, 0.0) / wide) < options.max_line_thickness) {
        normal = eigen.eigenvectors().col(0);
      }
    }
    line_cache.emplace(b, normal);
    return normal;
  };

  std::vector<PointAssociation> associations;
  for (size_t a = 0; a < observations.size(); ++a) {
    if (!usable[a]) continue;
    const StripeObservation& oa = observations[a];
    int best = -1;
    double best_d2 = radius2;
    grid.ForNeighbours(points[a], [&](int b) {
      const StripeObservation& ob = observations[b];
      if (ob.frame == oa.frame) return;
      if (ob.keyframe == oa.keyframe &&
          std::abs(ob.pan_radians - oa.pan_radians) <
              options.min_pan_separation_rad) {
        return;
      }
      const double d2 = (points[b] - points[a]).squaredNorm();
      if (d2 < best_d2) {
        best_d2 = d2;
        best = b;
      }
    });
    if (best < 0) continue;
    const Eigen::Vector2d normal = line_normal(best);
    if (!normal.allFinite()) continue;
    const double var_a = normal.dot(oa.covariance * normal);
    const double var_b = normal.dot(observations[best].covariance * normal);
    PointAssociation association;
    association.a = static_cast<int>(a);
    association.b = best;
    association.normal = normal;
    association.sigma_m = std::sqrt(
        var_a + var_b + options.model_sigma_m * options.model_sigma_m);
    associations.push_back(association);
  }
  return associations;
}

}  // namespace stripeslam
