#include "calibration/plane_fit.h"

#include <Eigen/Geometry>
#include <Eigen/SVD>

#include <cmath>
#include <random>
#include <stdexcept>

namespace stripeslam {
namespace {

PlaneFit FitSubset(const std::vector<Eigen::Vector3d>& points,
                   const std::vector<int>& subset) {
  if (subset.size() < 3) {
    throw std::invalid_argument("a plane fit needs at least 3 points");
  }
  Eigen::Vector3d centroid = Eigen::Vector3d::Zero();
  for (int i : subset) centroid += points[i];
  centroid /= static_cast<double>(subset.size());
  Eigen::MatrixXd centred(subset.size(), 3);
  for (size_t k = 0; k < subset.size(); ++k) {
    centred.row(k) = (points[subset[k]] - centroid).transpose();
  }
  const Eigen::JacobiSVD<Eigen::MatrixXd> svd(centred, Eigen::ComputeFullV);
  PlaneFit fit;
  Eigen::Vector3d normal = svd.matrixV().col(2);
  double d = -normal.dot(centroid);
  if (d < 0) {
    normal = -normal;
    d = -d;
  }
  fit.plane.normal = normal;
  fit.plane.d = d;
  fit.inliers = subset;
  fit.spread_meters =
      svd.singularValues() / std::sqrt(static_cast<double>(subset.size()));
  double sum_squares = 0;
  for (int i : subset) {
    const double e = fit.plane.Distance(points[i]);
    sum_squares += e * e;
  }
  fit.rms_meters = std::sqrt(sum_squares / subset.size());
  return fit;
}

std::vector<int> Inliers(const std::vector<Eigen::Vector3d>& points,
                         const LaserPlaned& plane,
                         double threshold) {
  std::vector<int> inliers;
  for (size_t i = 0; i < points.size(); ++i) {
    if (std::abs(plane.Distance(points[i])) <= threshold) {
      inliers.push_back(static_cast<int>(i));
    }
  }
  return inliers;
}

}  // namespace

PlaneFit FitPlaneLeastSquares(const std::vector<Eigen::Vector3d>& points) {
  std::vector<int> all(points.size());
  for (size_t i = 0; i < points.size(); ++i) all[i] = static_cast<int>(i);
  return FitSubset(points, all);
}

PlaneFit FitPlaneRansac(const std::vector<Eigen::Vector3d>& points,
                        const RansacOptions& options) {
  if (points.size() < 3) {
    throw std::invalid_argument("a plane fit needs at least 3 points");
  }
  std::mt19937 rng(options.seed);
  std::uniform_int_distribution<size_t> pick(0, points.size() - 1);
  std::vector<int> best;
  for (int iteration = 0; iteration < options.iterations; ++iteration) {
    const size_t a = pick(rng), b = pick(rng), c = pick(rng);
    if (a == b || b == c || a == c) continue;
    const Eigen::Vector3d n =
        (points[b] - points[a]).cross(points[c] - points[a]);
    if (n.norm() < 1e-12) continue;
    LaserPlaned candidate;
    candidate.normal = n.normalized();
    candidate.d = -candidate.normal.dot(points[a]);
    std::vector<int> inliers =
        Inliers(points, candidate, options.inlier_threshold_meters);
    if (inliers.size() > best.size()) best = std::move(inliers);
  }
  if (best.size() < 3) return FitPlaneLeastSquares(points);
  PlaneFit fit = FitSubset(points, best);
  for (int round = 0; round < 2; ++round) {
    std::vector<int> inliers =
        Inliers(points, fit.plane, options.inlier_threshold_meters);
    if (inliers.size() < 3) break;
    fit = FitSubset(points, inliers);
  }
  return fit;
}

}  // namespace stripeslam
