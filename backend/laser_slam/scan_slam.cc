#include "backend/laser_slam/scan_slam.h"

#include "backend/laser_slam/laser_pose_graph.h"
#include "backend/laser_slam/loop_closure.h"
#include "backend/scan_matching/point_to_line_matcher.h"
#include "backend/scan_matching/scan_matcher.h"
#include "frontend/util/progress.h"

#include <Eigen/Geometry>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <list>
#include <map>
#include <memory>
#include <sys/resource.h>

namespace stripeslam {
namespace {

using Clock = std::chrono::steady_clock;

double SecondsSince(Clock::time_point start) {
  return std::chrono::duration<double>(Clock::now() - start).count();
}

Eigen::Matrix3d OdometryInformation(const SE2d& motion,
                                    const LaserSlamOptions& o) {
  const double distance = std::hypot(motion.x, motion.y);
  const double sigma_xy =
      o.odometry_sigma_meters + o.odometry_sigma_per_meter * distance;
  const double sigma_theta =
      o.odometry_sigma_radians +
      o.odometry_sigma_radians_per_radian * std::abs(motion.theta);
  Eigen::Matrix3d information = Eigen::Matrix3d::Zero();
  information(0, 0) = information(1, 1) = 1.0 / (sigma_xy * sigma_xy);
  information(2, 2) = 1.0 / (sigma_theta * sigma_theta);
  return information;
}

// Blends two pose estimates: a at fraction 0, b at 1.
SE2d Blend(const SE2d& a, const SE2d& b, double fraction) {
  return SE2d(
      a.x + fraction * (b.x - a.x),
      a.y + fraction * (b.y - a.y),
      NormalizeAngle(a.theta + fraction * NormalizeAngle(b.theta - a.theta)));
}

// A refinement is kept only when it moves the pose less than 0.1 m and 3
// degrees: a larger jump is a wrong match, not a correction.
bool SmallCorrection(const SE2d& correction) {
  return std::hypot(correction.x, correction.y) < 0.1 &&
         std::abs(correction.theta) < DegreesToRadians(3.0);
}

std::vector<Eigen::Vector2d> HitsOf(const SlamScan& scan) {
  std::vector<Eigen::Vector2d> hits(scan.hits_in_base.size());
  for (size_t i = 0; i < hits.size(); ++i) {
    hits[i] = scan.hits_in_base[i].cast<double>();
  }
  return hits;
}

class Pipeline {
 public:
  Pipeline(std::vector<SlamScan> scans, const LaserSlamOptions& options)
      : options_(options), scans_(std::move(scans)) {}

  SmoothingResult Run();

 private:
  // Points of keyframes [first, last] in the frame `frame_from_world`,
  // limited to `radius` around that frame's origin (0: no limit).
  WeightedPoints2D GatherPoints(int first,
                                int last,
                                const SE2d& frame_from_world,
                                double radius) const {
    WeightedPoints2D points;
    for (int k = std::max(first, 0);
         k <= std::min(last, static_cast<int>(keyframes_.size()) - 1);
         ++k) {
      const SE2d frame_from_base = frame_from_world * poses_[k];
      for (const WeightedPoint2D& p : scans_[keyframes_[k]].match_points) {
        const Eigen::Vector2d q = frame_from_base * p.point;
        if (radius > 0 && q.norm() > radius) continue;
        points.push_back({q, p.weight});
      }
    }
    return points;
  }

  // The submap centred on keyframe `anchor`, in the anchor's frame.
  const LikelihoodGrid& Submap(int anchor) {
    for (auto it = submaps_.begin(); it != submaps_.end(); ++it) {
      if (it->first == anchor) {
        submaps_.splice(submaps_.begin(), submaps_, it);
        return *submaps_.front().second;
      }
    }
    const WeightedPoints2D points =
        GatherPoints(anchor - options_.submap_half_keyframes,
                     anchor + options_.submap_half_keyframes,
                     poses_[anchor].inverse(),
                     options_.max_usable_range_meters / 2);
    submaps_.emplace_front(
        anchor, std::make_unique<LikelihoodGrid>(points, options_.grid));
    if (submaps_.size() > 24) submaps_.pop_back();
    return *submaps_.front().second;
  }

  // Lines of keyframes [first, last] but `skip`, placed by `poses`.
  // With `extra`, those keyframes as well.
  std::unique_ptr<PointToLineMap> LineMap(
      int first,
      int last,
      int skip,
      const std::vector<SE2d>& poses,
      const std::vector<int>& extra = {}) const {
    const int num_keyframes = static_cast<int>(keyframes_.size());
    std::vector<const std::vector<Eigen::Vector2d>*> points, normals;
    std::vector<SE2d> placed;
    const auto add = [&](int k) {
      points.push_back(&keyframe_hits_[k]);
      normals.push_back(&keyframe_normals_[k]);
      placed.push_back(poses[k]);
    };
    for (int k = std::max(first, 0); k <= std::min(last, num_keyframes - 1);
         ++k) {
      if (k != skip) add(k);
    }
    for (int k : extra) add(k);
    return std::make_unique<PointToLineMap>(
        points,
        normals,
        placed,
        options_.point_to_line.max_correspondence_meters);
  }

  // Point-to-line ICP of a scan's hits (beam order) from `pose`; kept when
  // the correction is small (SmallCorrection).
  SE2d RefineOnLines(const PointToLineMap& map,
                     const std::vector<Eigen::Vector2d>& hits,
                     const SE2d& pose,
                     Eigen::Matrix3d* hessian = nullptr) const {
    const PointToLineResult refined =
        RefinePointToLine(map, hits, pose, options_.point_to_line);
    if (refined.success &&
        SmallCorrection(pose.between(refined.world_from_scan))) {
      if (hessian != nullptr) *hessian = refined.hessian;
      return refined.world_from_scan;
    }
    return pose;
  }

  // The information of the relative pose previous -> current from the
  // point-to-line Hessian over the current world pose: the relative
  // translation is the world one rotated by -theta_previous.
  Eigen::Matrix3d SequentialLineInformation(const Eigen::Matrix3d& hessian,
                                            double previous_theta) const {
    Eigen::Matrix3d b = Eigen::Matrix3d::Identity();
    b.topLeftCorner<2, 2>() =
        Eigen::Rotation2Dd(previous_theta).toRotationMatrix();
    const double sigma = options_.sequential_point_to_line_sigma_meters;
    Eigen::Matrix3d information = b.transpose() * hessian * b / (sigma * sigma);
    information.diagonal().array() += 1e-6;
    Eigen::Matrix3d covariance = information.inverse();
    const CeresScanMatcherOptions& floor = options_.sequential.ceres;
    covariance(0, 0) += floor.min_sigma_meters * floor.min_sigma_meters;
    covariance(1, 1) += floor.min_sigma_meters * floor.min_sigma_meters;
    covariance(2, 2) += floor.min_sigma_radians * floor.min_sigma_radians;
    information = covariance.inverse();
    return 0.5 * (information + information.transpose());
  }

  void SelectKeyframes();
  void FrontEnd(nlohmann::json* report);
  void TryLoopClosure(int k);
  void Optimize(bool final_pass, nlohmann::json* report);
  std::vector<StampedPose> ScanPoses() const;

  const LaserSlamOptions& options_;
  std::vector<SlamScan> scans_;  // in time order
  std::vector<int> keyframes_;   // scan index of each keyframe
  std::vector<double> travel_;   // odometry path length at keyframes
  std::vector<SE2d> poses_;      // keyframe world_from_base
  // Hits in beam order and their line normals, per keyframe (empty unless
  // a point-to-line stage is on).
  std::vector<std::vector<Eigen::Vector2d>> keyframe_hits_;
  std::vector<std::vector<Eigen::Vector2d>> keyframe_normals_;
  std::vector<PoseGraphEdge> edges_;
  std::vector<std::string> edge_kinds_;
  std::vector<bool> active_;
  int loop_closures_since_solve_ = 0;
  int loop_attempts_ = 0;
  int loop_rejected_by_verification_ = 0;
  int solves_ = 0;
  int sequential_failures_ = 0;
  std::list<std::pair<int, std::unique_ptr<LikelihoodGrid>>> submaps_;
};

void Pipeline::SelectKeyframes() {
  double travel = 0.0;
  for (int i = 0; i < static_cast<int>(scans_.size()); ++i) {
    if (keyframes_.empty()) {
      keyframes_.push_back(i);
      travel_.push_back(0.0);
      continue;
    }
    const SE2d motion =
        scans_[keyframes_.back()].odometry.between(scans_[i].odometry);
    if (std::hypot(motion.x, motion.y) >= options_.keyframe_distance_meters ||
        std::abs(motion.theta) >= options_.keyframe_rotation_radians) {
      travel += std::hypot(motion.x, motion.y);
      keyframes_.push_back(i);
      travel_.push_back(travel);
    }
  }
  if ((options_.refine_all_scans && options_.point_to_line_refinement) ||
      (options_.sequential_matching && options_.sequential_point_to_line) ||
      options_.loop_point_to_line) {
    keyframe_hits_.resize(keyframes_.size());
    keyframe_normals_.resize(keyframes_.size());
    for (size_t k = 0; k < keyframes_.size(); ++k) {
      keyframe_hits_[k] = HitsOf(scans_[keyframes_[k]]);
      keyframe_normals_[k] =
          FitScanNormals(keyframe_hits_[k], options_.point_to_line);
    }
  }
}

void Pipeline::FrontEnd(nlohmann::json* report) {
  poses_.assign(keyframes_.size(), SE2d());
  poses_[0] = scans_[keyframes_[0]].odometry;
  Progress progress("laser slam: keyframes", keyframes_.size(), options_.quiet);
  for (int k = 1; k < static_cast<int>(keyframes_.size()); ++k) {
    const SE2d motion = scans_[keyframes_[k - 1]].odometry.between(
        scans_[keyframes_[k]].odometry);
    const SE2d predicted = poses_[k - 1] * motion;
    PoseGraphEdge odometry;
    odometry.from = k - 1;
    odometry.to = k;
    odometry.measurement = motion;
    const SlamScan& scan = scans_[keyframes_[k]];
    odometry.information =
        scan.has_odometry_covariance && keyframes_[k - 1] + 1 == keyframes_[k]
            ? (scan.odometry_covariance + 1e-9 * Eigen::Matrix3d::Identity())
                  .inverse()
            : OdometryInformation(motion, options_);
    edges_.push_back(odometry);
    edge_kinds_.push_back("odometry");
    active_.push_back(true);

    const SE2d world_from_previous = poses_[k - 1];
    ScanMatchResult match;
    if (options_.sequential_matching) {
      const LikelihoodGrid local_map(
          GatherPoints(k - options_.local_map_keyframes,
                       k - 1,
                       world_from_previous.inverse(),
                       0.0),
          options_.grid);
      match = MatchScan(local_map,
                        scans_[keyframes_[k]].match_points,
                        motion,
                        options_.sequential);
    }
    if (match.success) {
      poses_[k] = world_from_previous * match.map_from_scan;
      if (options_.sequential_point_to_line) {
        Eigen::Matrix3d hessian = Eigen::Matrix3d::Zero();
        poses_[k] = RefineOnLines(
            *LineMap(k - options_.local_map_keyframes, k - 1, -1, poses_),
            keyframe_hits_[k],
            poses_[k],
            &hessian);
        match.map_from_scan = world_from_previous.between(poses_[k]);
        if (options_.sequential_point_to_line_information &&
            !hessian.isZero()) {
          match.information =
              SequentialLineInformation(hessian, world_from_previous.theta);
        }
      }
      PoseGraphEdge edge;
      edge.from = k - 1;
      edge.to = k;
      edge.measurement = match.map_from_scan;
      edge.information = match.information;
      edges_.push_back(edge);
      edge_kinds_.push_back("scan_match");
      active_.push_back(true);
    } else {
      poses_[k] = predicted;
      if (options_.sequential_matching) ++sequential_failures_;
    }
    if (options_.loop_closure &&
        k % options_.loop_closure_every_n_keyframes == 0) {
      TryLoopClosure(k);
    }
    if (loop_closures_since_solve_ >= options_.optimize_every_n_loop_closures) {
      Optimize(false, report);
      loop_closures_since_solve_ = 0;
    }
    progress.Update(static_cast<size_t>(k + 1));
  }
  progress.Finish();
}

void Pipeline::TryLoopClosure(int k) {
  // Candidate anchors: old enough, near the current estimate within a
  // radius that grows with the travel since them.
  std::vector<std::pair<double, int>> candidates;
  for (int j = 0; j + options_.loop_min_keyframe_gap <= k;
       j += options_.submap_stride) {
    const double travel_gap = travel_[k] - travel_[j];
    if (travel_gap < options_.loop_min_travel_gap_meters) continue;
    const double radius =
        std::min(options_.loop_max_search_radius_meters,
                 options_.loop_search_radius_meters +
                     options_.loop_drift_per_meter * travel_gap);
    const double distance =
        (poses_[j].translation() - poses_[k].translation()).norm();
    if (distance <= radius) candidates.emplace_back(distance, j);
  }
  std::sort(candidates.begin(), candidates.end());
  if (static_cast<int>(candidates.size()) > options_.loop_max_candidates) {
    candidates.resize(static_cast<size_t>(options_.loop_max_candidates));
  }
  const WeightedPoints2D query =
      options_.loop_query_keyframes > 0
          ? GatherPoints(
                k - options_.loop_query_keyframes, k, poses_[k].inverse(), 0.0)
          : scans_[keyframes_[k]].match_points;
  std::vector<WeightedPoints2D> neighbours;
  std::vector<SE2d> scan_from_neighbour;
  for (int n = 1; n <= options_.loop_consistency_keyframes && k - n >= 0; ++n) {
    neighbours.push_back(scans_[keyframes_[k - n]].match_points);
    scan_from_neighbour.push_back(poses_[k].between(poses_[k - n]));
  }
  for (const auto& [distance, j] : candidates) {
    ++loop_attempts_;
    const double travel_gap = travel_[k] - travel_[j];
    const double radius =
        std::min(options_.loop_max_search_radius_meters,
                 options_.loop_search_radius_meters +
                     options_.loop_drift_per_meter * travel_gap);
    const LikelihoodGrid& submap = Submap(j);
    const LoopClosureCheck check =
        VerifyLoopClosure(submap,
                          query,
                          poses_[j].between(poses_[k]),
                          radius,
                          neighbours,
                          scan_from_neighbour,
                          options_);
    if (!check.accepted) {
      ++loop_rejected_by_verification_;
      continue;
    }
    SE2d submap_from_scan = check.submap_from_scan;
    Eigen::Matrix3d information = check.information;
    if (options_.loop_point_to_line && !keyframe_hits_.empty()) {
      Eigen::Matrix3d hessian = Eigen::Matrix3d::Zero();
      const SE2d world_from_scan =
          RefineOnLines(*LineMap(j - options_.submap_half_keyframes,
                                 j + options_.submap_half_keyframes,
                                 -1,
                                 poses_),
                        keyframe_hits_[k],
                        poses_[j] * submap_from_scan,
                        &hessian);
      submap_from_scan = poses_[j].between(world_from_scan);
      if (options_.loop_point_to_line_information && !hessian.isZero()) {
        information = options_.loop_information_scale *
                      SequentialLineInformation(hessian, poses_[j].theta);
      }
    }
    PoseGraphEdge edge;
    edge.from = j;
    edge.to = k;
    edge.measurement = submap_from_scan;
    edge.information = information;
    edge.loop_closure = true;
    edges_.push_back(edge);
    edge_kinds_.push_back("loop_closure");
    active_.push_back(true);
    ++loop_closures_since_solve_;
    break;  // one closure per keyframe is enough
  }
}

void Pipeline::Optimize(bool final_pass, nlohmann::json* report) {
  ++solves_;
  const int max_iterations = final_pass ? options_.max_iterations : 20;
  LaserGraphSolve solve = SolveLaserPoseGraph(edges_,
                                              active_,
                                              options_.loop_loss_scale,
                                              max_iterations,
                                              options_.num_threads,
                                              &poses_);
  if (!final_pass) return;
  (*report)["initial_cost"] = solve.initial_cost;
  // Rejection pass: drop loop closures the solution disagrees with, then
  // solve again without the robust loss: every survivor is an inlier.
  for (size_t e = 0; e < edges_.size(); ++e) {
    if (edges_[e].loop_closure && active_[e] &&
        EdgeChi2(edges_[e], poses_) > options_.rejection_chi2) {
      active_[e] = false;
      edge_kinds_[e] = "rejected_loop_closure";
    }
  }
  const double initial_cost = solve.initial_cost;
  const int iterations = solve.iterations;
  solve = SolveLaserPoseGraph(edges_,
                              active_,
                              0.0,
                              options_.max_iterations,
                              options_.num_threads,
                              &poses_);
  solve.initial_cost = initial_cost;
  solve.iterations += iterations;
  (*report)["final_cost"] = solve.final_cost;
  (*report)["solver_iterations"] = solve.iterations;
  (*report)["termination"] = solve.termination;
}

std::vector<StampedPose> Pipeline::ScanPoses() const {
  std::vector<StampedPose> trajectory(scans_.size());
  const int num_keyframes = static_cast<int>(keyframes_.size());
  const bool point_to_line =
      options_.refine_all_scans && options_.point_to_line_refinement;
  // The keyframe poses the line maps are built with: the graph's, then
  // (with more passes) each pass's refined keyframes, all at once.
  std::vector<SE2d> map_poses = poses_;
  // Keyframes of other visits near keyframe a (outside [first, last]),
  // nearest first, at most refinement_revisit_keyframes.
  auto revisits = [&](int a, int first, int last) {
    std::vector<std::pair<double, int>> near;
    const double radius = options_.refinement_revisit_radius_meters;
    if (radius <= 0 || options_.refinement_revisit_keyframes <= 0)
      return std::vector<int>{};
    for (int k = 0; k < num_keyframes; ++k) {
      if (k >= first && k <= last) continue;
      const double d =
          (map_poses[k].translation() - map_poses[a].translation()).norm();
      if (d <= radius) near.emplace_back(d, k);
    }
    std::sort(near.begin(), near.end());
    std::vector<int> extra;
    for (const auto& [d, k] : near) {
      if (static_cast<int>(extra.size()) >=
          options_.refinement_revisit_keyframes)
        break;
      extra.push_back(k);
    }
    return extra;
  };
  // The lines of keyframes [first, last] but `skip`, and of the revisits
  // near the keyframe refined (`skip`, or the window's centre).
  auto line_map = [&](int first, int last, int skip) {
    const int centre =
        std::clamp(skip >= 0 ? skip : (first + last) / 2, 0, num_keyframes - 1);
    return LineMap(first, last, skip, map_poses, revisits(centre, first, last));
  };
  const int line_half = options_.refinement_half_keyframes;

  if (point_to_line && options_.refine_keyframes) {
    for (int pass = 1; pass < options_.refinement_passes; ++pass) {
      std::vector<SE2d> refined(map_poses.size());
      for (int k = 0; k < num_keyframes; ++k) {
        refined[k] = RefineOnLines(*line_map(k - line_half, k + line_half, k),
                                   keyframe_hits_[k],
                                   poses_[k]);
      }
      map_poses = std::move(refined);
    }
  }

  int a = 0;  // last keyframe at or before scan i
  const LikelihoodGrid* grid = nullptr;
  std::unique_ptr<LikelihoodGrid> local;
  std::unique_ptr<PointToLineMap> lines;
  int grid_for = -1;
  int lines_for = -1;
  for (int i = 0; i < static_cast<int>(scans_.size()); ++i) {
    while (a + 1 < num_keyframes && keyframes_[a + 1] <= i) ++a;
    trajectory[i].timestamp_ns = scans_[i].timestamp_ns;
    if (keyframes_[a] == i) {
      SE2d pose = poses_[a];
      if (point_to_line && options_.refine_keyframes) {
        pose = RefineOnLines(*line_map(a - line_half, a + line_half, a),
                             keyframe_hits_[a],
                             pose);
      }
      trajectory[i].world_from_base = pose;
      continue;
    }
    const SE2d from_a =
        poses_[a] * scans_[keyframes_[a]].odometry.between(scans_[i].odometry);
    SE2d pose = from_a;
    if (a + 1 < num_keyframes) {
      const int b = a + 1;
      const SE2d from_b = poses_[b] * scans_[keyframes_[b]].odometry.between(
                                          scans_[i].odometry);
      const double ta = static_cast<double>(scans_[keyframes_[a]].timestamp_ns);
      const double tb = static_cast<double>(scans_[keyframes_[b]].timestamp_ns);
      const double fraction =
          tb > ta
              ? std::clamp((scans_[i].timestamp_ns - ta) / (tb - ta), 0.0, 1.0)
              : 0.0;
      pose = Blend(from_a, from_b, fraction);
    }
    if (options_.refine_all_scans && !scans_[i].match_points.empty()) {
      if (grid_for != a) {
        const int half = std::max(2, options_.submap_half_keyframes / 2);
        local = std::make_unique<LikelihoodGrid>(
            GatherPoints(a - half,
                         a + 1 + half,
                         poses_[a].inverse(),
                         options_.max_usable_range_meters / 2),
            options_.grid);
        grid = local.get();
        grid_for = a;
      }
      const SE2d a_from_scan = poses_[a].between(pose);
      const ScanRefinement refined = RefineScanMatch(*grid,
                                                     scans_[i].match_points,
                                                     a_from_scan,
                                                     options_.sequential.ceres);
      const SE2d correction = a_from_scan.between(refined.map_from_scan);
      if (refined.score >= options_.sequential.min_score &&
          SmallCorrection(correction)) {
        pose = poses_[a] * refined.map_from_scan;
      }
      if (point_to_line) {
        if (lines_for != a) {
          lines = line_map(a - line_half, a + 1 + line_half, -1);
          lines_for = a;
        }
        pose = RefineOnLines(*lines, HitsOf(scans_[i]), pose);
      }
    }
    trajectory[i].world_from_base = pose;
  }
  return trajectory;
}

SmoothingResult Pipeline::Run() {
  nlohmann::json report;
  nlohmann::json timings;
  SmoothingResult result;
  report["scans"] = scans_.size();
  if (scans_.empty()) {
    report["keyframes"] = 0;
    result.report = report;
    return result;
  }

  auto start = Clock::now();
  SelectKeyframes();
  FrontEnd(&report);
  timings["front_end_seconds"] = SecondsSince(start);

  start = Clock::now();
  Optimize(true, &report);
  timings["optimization_seconds"] = SecondsSince(start);

  start = Clock::now();
  result.trajectory = ScanPoses();
  timings["trajectory_seconds"] = SecondsSince(start);

  result.initial_trajectory.resize(scans_.size());
  result.scans.resize(scans_.size());
  for (size_t i = 0; i < scans_.size(); ++i) {
    result.initial_trajectory[i].timestamp_ns = scans_[i].timestamp_ns;
    result.initial_trajectory[i].world_from_base = scans_[i].odometry;
    MapScan& map_scan = result.scans[i];
    map_scan.timestamp_ns = scans_[i].timestamp_ns;
    map_scan.world_from_base = result.trajectory[i].world_from_base;
    map_scan.sensor_in_base = scans_[i].sensor_in_base;
    map_scan.hits_in_base = scans_[i].hits_in_base;
    map_scan.free_ends_in_base = scans_[i].free_ends_in_base;
  }

  for (size_t k = 0; k < poses_.size(); ++k) {
    result.graph.vertices[static_cast<int>(k)] = poses_[k];
  }
  result.graph.fixed.insert(0);
  std::map<std::string, int> counts = {{"odometry", 0},
                                       {"scan_match", 0},
                                       {"loop_closure", 0},
                                       {"rejected_loop_closure", 0}};
  for (size_t e = 0; e < edges_.size(); ++e) {
    ++counts[edge_kinds_[e]];
    if (active_[e]) result.graph.edges.push_back(edges_[e]);
  }
  report["keyframes"] = keyframes_.size();
  report["constraints"] = counts;
  report["loop_closure_attempts"] = loop_attempts_;
  report["loop_closures_failed_verification"] = loop_rejected_by_verification_;
  report["sequential_match_failures"] = sequential_failures_;
  report["pose_graph_solves"] = solves_;
  report["pose_graph_solver"] =
      "laser_slam internal (Cauchy on loop closures, chi2 rejection)";
  report["timings"] = timings;
  struct rusage usage;
  getrusage(RUSAGE_SELF, &usage);
  report["peak_memory_megabytes"] = usage.ru_maxrss / 1024.0;
  result.report = report;
  return result;
}

}  // namespace

SmoothingResult SmoothScans(std::vector<SlamScan> scans,
                            const LaserSlamOptions& options) {
  Pipeline pipeline(std::move(scans), options);
  return pipeline.Run();
}

}  // namespace stripeslam
