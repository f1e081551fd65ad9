#include "backend/laser_slam/laser_slam_options.h"

#include "frontend/io/input_error.h"

namespace stripeslam {
namespace {

template <typename T>
void Read(const YAML::Node& node,
          const char* key,
          const std::string& source,
          T* value) {
  const YAML::Node child = node[key];
  if (!child) return;
  try {
    *value = child.as<T>();
  } catch (const YAML::Exception&) {
    throw InputError(source,
                     child.Mark().line + 1,
                     std::string("'") + key + "' has the wrong type");
  }
}

void ReadGrid(const YAML::Node& node,
              const std::string& source,
              LikelihoodGridOptions* grid) {
  if (!node) return;
  Read(node, "resolution_meters", source, &grid->resolution_meters);
  Read(node, "sigma_meters", source, &grid->sigma_meters);
  Read(node, "padding_meters", source, &grid->padding_meters);
  if (!(grid->resolution_meters > 0) || !(grid->sigma_meters > 0)) {
    throw InputError(source,
                     node.Mark().line + 1,
                     "grid resolution_meters and sigma_meters must be > 0");
  }
}

void ReadMatcher(const YAML::Node& node,
                 const std::string& source,
                 ScanMatcherOptions* matcher) {
  if (!node) return;
  Read(node, "min_score", source, &matcher->min_score);
  Read(node,
       "linear_window_meters",
       source,
       &matcher->correlative.linear_window_meters);
  Read(node,
       "angular_window_radians",
       source,
       &matcher->correlative.angular_window_radians);
  Read(node,
       "max_angular_step_radians",
       source,
       &matcher->correlative.max_angular_step_radians);
  Read(node, "translation_weight", source, &matcher->ceres.translation_weight);
  Read(node, "rotation_weight", source, &matcher->ceres.rotation_weight);
  Read(node, "max_iterations", source, &matcher->ceres.max_iterations);
  Read(node, "residual_sigma", source, &matcher->ceres.residual_sigma);
  Read(node, "min_sigma_meters", source, &matcher->ceres.min_sigma_meters);
  Read(node, "min_sigma_radians", source, &matcher->ceres.min_sigma_radians);
}

void ReadPointToLine(const YAML::Node& node,
                     const std::string& source,
                     PointToLineOptions* p) {
  if (!node) return;
  Read(node, "normal_radius_meters", source, &p->normal_radius_meters);
  Read(node, "normal_half_window", source, &p->normal_half_window);
  Read(node, "max_normal_flatness", source, &p->max_normal_flatness);
  Read(
      node, "max_correspondence_meters", source, &p->max_correspondence_meters);
  Read(node, "huber_meters", source, &p->huber_meters);
  Read(node, "max_iterations", source, &p->max_iterations);
  Read(node, "min_matched_fraction", source, &p->min_matched_fraction);
  if (!(p->max_correspondence_meters > 0) || !(p->huber_meters > 0) ||
      !(p->normal_radius_meters > 0)) {
    throw InputError(source,
                     node.Mark().line + 1,
                     "point_to_line max_correspondence_meters, huber_meters "
                     "and normal_radius_meters must be > 0");
  }
}

}  // namespace

LaserSlamOptions LoadLaserSlamOptions(const YAML::Node& root,
                                      const std::string& source) {
  LaserSlamOptions o;
  if (!root || root.IsNull()) return o;
  // Accept the options at the top level or under `laser_slam:`.
  const YAML::Node node = root["laser_slam"] ? root["laser_slam"] : root;
  if (!node.IsMap()) {
    throw InputError(
        source, node.Mark().line + 1, "laser_slam options must be a mapping");
  }
  Read(node, "min_range_meters", source, &o.min_range_meters);
  Read(node, "max_usable_range_meters", source, &o.max_usable_range_meters);
  Read(node, "free_ray_range_meters", source, &o.free_ray_range_meters);
  Read(node, "voxel_filter_meters", source, &o.voxel_filter_meters);
  Read(node, "keyframe_distance_meters", source, &o.keyframe_distance_meters);
  Read(node, "keyframe_rotation_radians", source, &o.keyframe_rotation_radians);
  Read(node, "local_map_keyframes", source, &o.local_map_keyframes);
  ReadGrid(node["grid"], source, &o.grid);
  ReadMatcher(node["sequential"], source, &o.sequential);
  Read(node, "odometry_sigma_meters", source, &o.odometry_sigma_meters);
  Read(node, "odometry_sigma_per_meter", source, &o.odometry_sigma_per_meter);
  Read(node, "odometry_sigma_radians", source, &o.odometry_sigma_radians);
  Read(node,
       "odometry_sigma_radians_per_radian",
       source,
       &o.odometry_sigma_radians_per_radian);
  Read(node, "loop_closure", source, &o.loop_closure);
  Read(node,
       "loop_closure_every_n_keyframes",
       source,
       &o.loop_closure_every_n_keyframes);
  Read(node, "submap_stride", source, &o.submap_stride);
  Read(node, "submap_half_keyframes", source, &o.submap_half_keyframes);
  Read(node, "loop_min_keyframe_gap", source, &o.loop_min_keyframe_gap);
  Read(node,
       "loop_min_travel_gap_meters",
       source,
       &o.loop_min_travel_gap_meters);
  Read(node, "loop_search_radius_meters", source, &o.loop_search_radius_meters);
  Read(node, "loop_drift_per_meter", source, &o.loop_drift_per_meter);
  Read(node,
       "loop_max_search_radius_meters",
       source,
       &o.loop_max_search_radius_meters);
  Read(node,
       "loop_angular_window_radians",
       source,
       &o.loop_angular_window_radians);
  Read(node, "loop_max_candidates", source, &o.loop_max_candidates);
  Read(node, "loop_min_score", source, &o.loop_min_score);
  Read(node,
       "loop_consistency_keyframes",
       source,
       &o.loop_consistency_keyframes);
  Read(node, "loop_consistency_meters", source, &o.loop_consistency_meters);
  Read(node, "loop_consistency_radians", source, &o.loop_consistency_radians);
  Read(node, "loop_point_to_line", source, &o.loop_point_to_line);
  Read(node,
       "loop_point_to_line_information",
       source,
       &o.loop_point_to_line_information);
  Read(node, "loop_information_scale", source, &o.loop_information_scale);
  Read(node, "loop_loss_scale", source, &o.loop_loss_scale);
  Read(node, "rejection_chi2", source, &o.rejection_chi2);
  Read(node,
       "optimize_every_n_loop_closures",
       source,
       &o.optimize_every_n_loop_closures);
  Read(node, "max_iterations", source, &o.max_iterations);
  Read(node, "num_threads", source, &o.num_threads);
  Read(node, "refine_all_scans", source, &o.refine_all_scans);
  Read(node, "sequential_point_to_line", source, &o.sequential_point_to_line);
  Read(node,
       "sequential_point_to_line_information",
       source,
       &o.sequential_point_to_line_information);
  Read(node,
       "sequential_point_to_line_sigma_meters",
       source,
       &o.sequential_point_to_line_sigma_meters);
  Read(node, "point_to_line_refinement", source, &o.point_to_line_refinement);
  Read(node, "refine_keyframes", source, &o.refine_keyframes);
  Read(node, "refinement_half_keyframes", source, &o.refinement_half_keyframes);
  Read(node, "refinement_passes", source, &o.refinement_passes);
  Read(node,
       "refinement_revisit_radius_meters",
       source,
       &o.refinement_revisit_radius_meters);
  Read(node,
       "refinement_revisit_keyframes",
       source,
       &o.refinement_revisit_keyframes);
  ReadPointToLine(node["point_to_line"], source, &o.point_to_line);
  if (!(o.keyframe_distance_meters > 0) || o.local_map_keyframes < 1 ||
      o.submap_stride < 1 || o.loop_closure_every_n_keyframes < 1) {
    throw InputError(source,
                     node.Mark().line + 1,
                     "keyframe_distance_meters, local_map_keyframes, "
                     "submap_stride and loop_closure_every_n_keyframes must "
                     "be positive");
  }
  return o;
}

}  // namespace stripeslam
