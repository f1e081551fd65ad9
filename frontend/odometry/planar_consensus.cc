#include "frontend/odometry/planar_consensus.h"

#include <algorithm>
#include <cmath>
#include <random>

namespace stripeslam {
namespace {

// The rigid motion of the plane taking points b onto points a.
struct Motion2 {
  Eigen::Matrix2d rotation = Eigen::Matrix2d::Identity();
  Eigen::Vector2d translation = Eigen::Vector2d::Zero();
  Eigen::Vector2d operator*(const Eigen::Vector2d& p) const {
    return rotation * p + translation;
  }
};

// Least squares over the points `use` (Kabsch in 2D).
Motion2 FitMotion(const std::vector<Eigen::Vector2d>& a,
                  const std::vector<Eigen::Vector2d>& b,
                  const std::vector<int>& use) {
  Eigen::Vector2d mean_a = Eigen::Vector2d::Zero();
  Eigen::Vector2d mean_b = Eigen::Vector2d::Zero();
  for (int i : use) {
    mean_a += a[i];
    mean_b += b[i];
  }
  mean_a /= static_cast<double>(use.size());
  mean_b /= static_cast<double>(use.size());
  double s_cos = 0, s_sin = 0;
  for (int i : use) {
    const Eigen::Vector2d pa = a[i] - mean_a, pb = b[i] - mean_b;
    s_cos += pb.dot(pa);
    s_sin += pb.x() * pa.y() - pb.y() * pa.x();
  }
  const double angle = std::atan2(s_sin, s_cos);
  Motion2 m;
  m.rotation << std::cos(angle), -std::sin(angle), std::sin(angle),
      std::cos(angle);
  m.translation = mean_a - m.rotation * mean_b;
  return m;
}

}  // namespace

std::vector<int> PlanarConsensus(const std::vector<Eigen::Vector2d>& a,
                                 const std::vector<Eigen::Vector2d>& b,
                                 const PlanarConsensusOptions& options) {
  const int n = static_cast<int>(a.size());
  if (n < 2 || b.size() != a.size()) return {};
  std::mt19937_64 rng(options.seed);
  std::uniform_int_distribution<int> pick(0, n - 1);
  const double max_e2 = options.max_disagreement_m * options.max_disagreement_m;
  const auto inliers_of = [&](const Motion2& m) {
    std::vector<int> in;
    for (int i = 0; i < n; ++i) {
      if ((m * b[i] - a[i]).squaredNorm() <= max_e2) in.push_back(i);
    }
    return in;
  };
  std::vector<int> best;
  for (int round = 0; round < options.rounds; ++round) {
    const int i = pick(rng), j = pick(rng);
    if (i == j || (a[i] - a[j]).norm() < options.min_sample_separation_m) {
      continue;
    }
    std::vector<int> in = inliers_of(FitMotion(a, b, {i, j}));
    if (in.size() > best.size()) best = std::move(in);
  }
  const size_t enough = std::max(2, options.min_inliers);
  if (best.size() < enough) return {};
  best = inliers_of(FitMotion(a, b, best));
  if (best.size() < enough) return {};
  return best;
}

}  // namespace stripeslam
