#include "backend/stripe_slam/floor_hits.h"

#include <Eigen/Dense>

#include <algorithm>
#include <cmath>
#include <numeric>
#include <random>
#include <utility>
#include <vector>

namespace stripeslam {
namespace {

// Where the observation's camera ray meets the floor (z = 0 in base), and
// the camera centre, both in the laser's frame; false if the ray does not
// reach the floor in range.
bool FloorPointInLaserFrame(const StripeGeometry& geometry,
                            const StripeObservation& obs,
                            const double* mount,
                            const double* ground_bias,
                            double max_distance_m,
                            Eigen::Vector3d* point,
                            Eigen::Vector3d* camera) {
  Rigid3d body_from_cam;
  const Rigid3d base_from_cam = BaseFromCamera(geometry.chain,
                                               obs.joints,
                                               obs.ground,
                                               mount,
                                               ground_bias,
                                               &body_from_cam);
  const Eigen::Vector3d direction = base_from_cam.rotation * obs.ray_in_cam;
  const Eigen::Vector3d& origin = base_from_cam.translation;
  if (direction.z() > -1e-6) return false;
  const double t = -origin.z() / direction.z();
  if (!(t > 0) || t * direction.head<2>().norm() > max_distance_m) {
    return false;
  }
  if (geometry.laser_frame == "body") {
    *camera = body_from_cam.translation;
    *point = *camera + t * (body_from_cam.rotation * obs.ray_in_cam);
  } else {
    *camera = Eigen::Vector3d::Zero();
    *point = t * obs.ray_in_cam;
  }
  return true;
}

// Least-squares plane through `points[i]` for the marked indices, its
// normal on the side of `orientation`.
LaserPlaned FitPlane(const std::vector<Eigen::Vector3d>& points,
                     const std::vector<int>& indices,
                     const Eigen::Vector3d& orientation) {
  Eigen::Vector3d mean = Eigen::Vector3d::Zero();
  for (int i : indices) mean += points[i];
  mean /= static_cast<double>(indices.size());
  Eigen::Matrix3d scatter = Eigen::Matrix3d::Zero();
  for (int i : indices) {
    const Eigen::Vector3d q = points[i] - mean;
    scatter += q * q.transpose();
  }
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eigen(scatter);
  LaserPlaned plane;
  plane.normal = eigen.eigenvectors().col(0);
  if (plane.normal.dot(orientation) < 0) plane.normal = -plane.normal;
  plane.d = -plane.normal.dot(mean);
  return plane;
}

}  // namespace

FloorHitSearch FindFloorHits(const StripeGeometry& geometry,
                             const std::vector<StripeObservation>& observations,
                             const double* mount,
                             const double* ground_bias,
                             const LaserPlaned& prior_plane,
                             const FloorHitSearchOptions& options) {
  FloorHitSearch search;
  search.floor_hit.assign(observations.size(), false);
  search.plane = prior_plane;
  std::vector<Eigen::Vector3d> points, cameras;
  std::vector<int> owner;  // observation of each candidate
  for (size_t i = 0; i < observations.size(); ++i) {
    if (observations[i].use_fixed_point) continue;
    Eigen::Vector3d p, camera;
    if (FloorPointInLaserFrame(geometry,
                               observations[i],
                               mount,
                               ground_bias,
                               options.max_floor_distance_m,
                               &p,
                               &camera)) {
      points.push_back(p);
      cameras.push_back(camera);
      owner.push_back(static_cast<int>(i));
    }
  }
  search.candidates = static_cast<int>(points.size());
  if (search.candidates < options.min_inliers) return search;

  const auto plausible = [&](const LaserPlaned& plane) {
    const double cos_tilt =
        std::clamp(plane.normal.dot(prior_plane.normal), -1.0, 1.0);
    return std::acos(cos_tilt) <= options.max_tilt_from_prior_rad &&
           std::abs(plane.d - prior_plane.d) <= options.max_offset_from_prior_m;
  };
  // Inliers of a plane among `indices` (candidates) and their score, or
  // none when the plane is impossible: a pixel whose ray meets the floor
  // before it meets the laser plane would be a stripe seen under the floor.
  // Walls put the floor point beyond the plane, a wrong plane fitted
  // through such points puts others before it. The score weighs each
  // inlier by how close it lies (1 - (distance / band)^2, the truncated
  // quadratic of MSAC): a plane through the floor holds its points at the
  // noise, a tilted one through a hallway's wall points spreads them over
  // the whole band.
  struct Inliers {
    std::vector<int> indices;
    double score = 0;
  };
  const auto inliers_among = [&](const LaserPlaned& plane,
                                 const std::vector<int>& indices) {
    Inliers inliers;
    int violations = 0;
    for (int i : indices) {
      const double distance = plane.Distance(points[i]);
      if (std::abs(distance) < options.inlier_distance_m) {
        inliers.indices.push_back(i);
        inliers.score +=
            options.score_by_closeness
                ? 1 - std::pow(distance / options.inlier_distance_m, 2)
                : 1;
      } else if (distance * plane.Distance(cameras[i]) > 0 &&
                 std::abs(distance) > options.violation_distance_m) {
        ++violations;
      }
    }
    if (violations > options.max_violation_fraction * indices.size()) {
      inliers = {};
    }
    return inliers;
  };
  std::vector<int> all(search.candidates);
  std::iota(all.begin(), all.end(), 0);
  // Floor hits come in runs of columns within a frame, and in runs of
  // frames while the head looks down. A triple of one candidate, another
  // of its frame and one of a nearby frame (where the head has panned, so
  // the three do not lie on one line) is all floor far more often than
  // three independent draws: a shallow laser meets the floor far away,
  // where the floor hits are only 6-15 % of the candidates (seeds 101,
  // 201, 203), and three independent draws all hit it once in 300-5000.
  std::vector<int> slot_of(search.candidates);
  std::vector<std::pair<int, int>> slots;  // [begin, end) per frame
  for (int i = 0; i < search.candidates; ++i) {
    if (i == 0 ||
        observations[owner[i]].frame != observations[owner[i - 1]].frame) {
      slots.push_back({i, i});
    }
    slots.back().second = i + 1;
    slot_of[i] = static_cast<int>(slots.size()) - 1;
  }
  // Hypotheses are ranked on an evenly spread subset of the candidates;
  // the best few are then scored on all of them.
  const int stride =
      std::max(1, search.candidates / std::max(1, options.scoring_subset));
  std::vector<int> subset;
  for (int i = 0; i < search.candidates; i += stride) subset.push_back(i);
  std::mt19937 random(options.seed);
  const auto uniform = [&](int begin, int end) {
    return std::uniform_int_distribution<int>(begin, end - 1)(random);
  };
  const int num_slots = static_cast<int>(slots.size());
  // The best few hypotheses on the subset: (score, plane).
  std::vector<std::pair<double, LaserPlaned>> finalists;
  // The prior plane itself competes, so a run with too few floor points
  // for a sampled plane to win keeps it.
  Inliers best = inliers_among(prior_plane, all);
  LaserPlaned best_plane = prior_plane;
  const auto enough = [&](size_t inliers) {
    return static_cast<int>(inliers) >= options.min_inliers &&
           static_cast<double>(inliers) >=
               options.min_inlier_fraction * search.candidates;
  };
  // A far floor can hide from one round of draws (seed-101 loop: 2,000
  // triples found no plane on two of three random seeds). More rounds
  // continue the same random sequence only while no plane is enough, so a
  // run whose floor the first round finds is unchanged.
  const int rounds = std::max(1, options.ransac_rounds);
  for (int round = 0;
       round == 0 || (round < rounds && !enough(best.indices.size()));
       ++round) {
    search.rounds = round + 1;
    for (int iteration = 0; iteration < options.ransac_iterations;
         ++iteration) {
      const int a = uniform(0, search.candidates);
      const auto [begin, end] = slots[slot_of[a]];
      if (end - begin < 2) continue;
      const int b = uniform(begin, end);
      const int offset = uniform(1, std::max(1, options.neighbour_frames) + 1) *
                         (uniform(0, 2) == 0 ? -1 : 1);
      const int slot = std::clamp(slot_of[a] + offset, 0, num_slots - 1);
      if (slot == slot_of[a]) continue;
      const int c = uniform(slots[slot].first, slots[slot].second);
      Eigen::Vector3d normal =
          (points[b] - points[a]).cross(points[c] - points[a]);
      if (normal.norm() < 1e-9) continue;
      LaserPlaned plane;
      plane.normal = normal.normalized();
      if (plane.normal.dot(prior_plane.normal) < 0)
        plane.normal = -plane.normal;
      plane.d = -plane.normal.dot(points[a]);
      if (!plausible(plane)) continue;
      const double score = inliers_among(plane, subset).score;
      if (score <= 0) continue;
      if (static_cast<int>(finalists.size()) < options.finalists) {
        finalists.push_back({score, plane});
      } else {
        auto worst = std::min_element(
            finalists.begin(),
            finalists.end(),
            [](const auto& x, const auto& y) { return x.first < y.first; });
        if (score > worst->first) *worst = {score, plane};
      }
    }
    for (const auto& [score, plane] : finalists) {
      Inliers inliers = inliers_among(plane, all);
      if (inliers.score > best.score) {
        best = std::move(inliers);
        best_plane = plane;
      }
    }
  }
  if (!enough(best.indices.size())) return search;
  // Polish: refit to the inliers, re-collect, refit.
  for (int pass = 0; pass < 2; ++pass) {
    const LaserPlaned refit =
        FitPlane(points, best.indices, prior_plane.normal);
    if (!plausible(refit)) break;
    Inliers inliers = inliers_among(refit, all);
    if (!enough(inliers.indices.size())) break;
    best_plane = refit;
    best = std::move(inliers);
  }
  double sum_squares = 0;
  for (int i : best.indices) {
    search.floor_hit[owner[i]] = true;
    sum_squares += std::pow(best_plane.Distance(points[i]), 2);
  }
  search.found = true;
  search.plane = best_plane;
  search.inliers = static_cast<int>(best.indices.size());
  search.rms_m =
      std::sqrt(sum_squares / static_cast<double>(best.indices.size()));
  return search;
}

void ClearFloorHitsNextToWalls(
    const std::vector<StripeObservation>& observations,
    const std::vector<bool>& wall,
    int margin,
    std::vector<bool>* floor) {
  if (margin <= 0) return;
  const int n = static_cast<int>(observations.size());
  std::vector<bool> clear(n, false);
  for (int i = 0; i < n; ++i) {
    if (!wall[i]) continue;
    const int frame = observations[i].frame;
    for (int j = std::max(0, i - margin); j <= std::min(n - 1, i + margin);
         ++j) {
      if (observations[j].frame == frame) clear[j] = true;
    }
  }
  for (int i = 0; i < n; ++i) {
    if (clear[i]) (*floor)[i] = false;
  }
}

}  // namespace stripeslam
