#include "backend/stripe_slam/stripe_slam_options.h"

#include "frontend/io/input_error.h"

#include <functional>
#include <map>
#include <sstream>

namespace stripeslam {
namespace {

// One table of every option: name -> (read, write), so loading and the
// defaults listing cannot drift apart.
struct Field {
  std::function<void(StripeSmoothingOptions*, const YAML::Node&)> read;
  std::function<std::string(const StripeSmoothingOptions&)> write;
};

template <typename T>
Field MakeField(T StripeSmoothingOptions::*member) {
  return {[member](StripeSmoothingOptions* o, const YAML::Node& n) {
            o->*member = n.as<T>();
          },
          [member](const StripeSmoothingOptions& o) {
            std::ostringstream s;
            if constexpr (std::is_same_v<T, bool>) {
              s << (o.*member ? "true" : "false");
            } else if constexpr (std::is_same_v<T, std::string>) {
              s << "\"" << o.*member << "\"";
            } else {
              s << o.*member;
            }
            return s.str();
          }};
}

const std::map<std::string, Field>& Fields() {
  using O = StripeSmoothingOptions;
  static const std::map<std::string, Field> fields = {
      {"calibration", MakeField(&O::calibration)},
      {"range_model", MakeField(&O::range_model)},
      {"calibration_file", MakeField(&O::calibration_file)},
      {"motion_file", MakeField(&O::motion_file)},
      {"table_file", MakeField(&O::table_file)},
      {"column_stride", MakeField(&O::column_stride)},
      {"min_quality", MakeField(&O::min_quality)},
      {"max_range_m", MakeField(&O::max_range_m)},
      {"joint_smoothing_seconds", MakeField(&O::joint_smoothing_seconds)},
      {"ground_smoothing_seconds", MakeField(&O::ground_smoothing_seconds)},
      {"submap_seconds", MakeField(&O::submap_seconds)},
      {"keyframe_seconds", MakeField(&O::keyframe_seconds)},
      {"incremental_step_seconds", MakeField(&O::incremental_step_seconds)},
      {"incremental_window_seconds", MakeField(&O::incremental_window_seconds)},
      {"em_iterations", MakeField(&O::em_iterations)},
      {"association_radius_start_m", MakeField(&O::association_radius_start_m)},
      {"association_radius_end_m", MakeField(&O::association_radius_end_m)},
      {"normal_radius_m", MakeField(&O::normal_radius_m)},
      {"min_pan_separation_rad", MakeField(&O::min_pan_separation_rad)},
      {"model_sigma_m", MakeField(&O::model_sigma_m)},
      {"floor_sigma_m", MakeField(&O::floor_sigma_m)},
      {"floor_features", MakeField(&O::floor_features)},
      {"floor_feature_sigma_rad", MakeField(&O::floor_feature_sigma_rad)},
      {"wall_features", MakeField(&O::wall_features)},
      {"wall_feature_sigma_m", MakeField(&O::wall_feature_sigma_m)},
      {"wall_feature_pairs", MakeField(&O::wall_feature_pairs)},
      {"floor_height_m", MakeField(&O::floor_height_m)},
      {"floor_wall_margin_columns", MakeField(&O::floor_wall_margin_columns)},
      {"robust_scale", MakeField(&O::robust_scale)},
      {"max_points_per_submap", MakeField(&O::max_points_per_submap)},
      {"loop_closure", MakeField(&O::loop_closure)},
      {"submap_voxel_m", MakeField(&O::submap_voxel_m)},
      {"joint_trajectory", MakeField(&O::joint_trajectory)},
      {"prior_plane_tilt_rad", MakeField(&O::prior_plane_tilt_rad)},
      {"prior_plane_offset_m", MakeField(&O::prior_plane_offset_m)},
      {"prior_mount_rotation_rad", MakeField(&O::prior_mount_rotation_rad)},
      {"refine_mount_translation", MakeField(&O::refine_mount_translation)},
      {"prior_mount_translation_m", MakeField(&O::prior_mount_translation_m)},
      {"prior_ground_height_m", MakeField(&O::prior_ground_height_m)},
      {"prior_ground_angle_rad", MakeField(&O::prior_ground_angle_rad)},
      {"prior_odometry_scale", MakeField(&O::prior_odometry_scale)},
      {"prior_heading_drift_rad_per_m",
       MakeField(&O::prior_heading_drift_rad_per_m)},
      {"prior_yaw_gain", MakeField(&O::prior_yaw_gain)},
      {"prior_lateral_drift_m_per_m",
       MakeField(&O::prior_lateral_drift_m_per_m)},
      {"max_solver_iterations", MakeField(&O::max_solver_iterations)},
  };
  return fields;
}

}  // namespace

LaserSlamOptions SubmapSlamDefaults() {
  LaserSlamOptions o;
  o.max_usable_range_meters = 1.5;
  o.voxel_filter_meters = 0.01;
  o.local_map_keyframes = 6;
  o.grid.resolution_meters = 0.01;
  o.grid.sigma_meters = 0.02;
  o.grid.padding_meters = 0.5;
  o.sequential.correlative.linear_window_meters = 0.15;
  o.sequential.correlative.angular_window_radians = DegreesToRadians(10.0);
  o.sequential.correlative.max_angular_step_radians = DegreesToRadians(0.5);
  o.sequential.correlative.translation_penalty_per_m2 = 4.0;
  o.sequential.correlative.rotation_penalty_per_rad2 = 1.3;
  // A submap sees ~1 m of wall and the next one adds ~0.25 m: a
  // likelihood-field match pulls it back onto the mapped part (partial
  // overlap bias), so sequential edges stay odometry; loop closures
  // revisit whole submaps and are matched.
  o.sequential_matching = false;
  o.loop_closure_every_n_keyframes = 1;
  o.submap_stride = 2;
  o.submap_half_keyframes = 3;
  o.loop_min_keyframe_gap = 10;
  o.loop_min_travel_gap_meters = 2.0;
  o.loop_search_radius_meters = 0.4;
  o.loop_drift_per_meter = 0.05;
  o.loop_max_search_radius_meters = 1.5;
  o.loop_angular_window_radians = DegreesToRadians(25.0);
  o.loop_query_keyframes = 3;
  o.loop_consistency_keyframes = 0;
  o.loop_min_score = 0.7;
  o.loop_consistency_meters = 0.05;
  o.loop_consistency_radians = DegreesToRadians(3.0);
  return o;
}

StripeSmoothingOptions LoadStripeSmoothingOptions(const YAML::Node& node,
                                                  const std::string& path) {
  StripeSmoothingOptions options;
  if (!node) return options;
  if (!node.IsMap()) {
    throw InputError(path,
                     node.Mark().line + 1,
                     "'stripe_slam' must be a mapping of option: value");
  }
  for (const auto& item : node) {
    const std::string key = item.first.as<std::string>();
    const auto it = Fields().find(key);
    if (it == Fields().end()) {
      throw InputError(path,
                       item.first.Mark().line + 1,
                       "unknown option 'stripe_slam." + key +
                           "' (see stripeslam config --defaults)");
    }
    try {
      it->second.read(&options, item.second);
    } catch (const YAML::Exception&) {
      throw InputError(path,
                       item.second.Mark().line + 1,
                       "option 'stripe_slam." + key + "' has the wrong type");
    }
  }
  if (options.calibration != "refine" && options.calibration != "fixed") {
    throw InputError(path, 0, "stripe_slam.calibration must be refine|fixed");
  }
  if (options.column_stride < 1 || options.submap_seconds <= 0 ||
      options.keyframe_seconds < 0 || options.em_iterations < 0) {
    throw InputError(path,
                     0,
                     "stripe_slam: column_stride and submap_seconds must be "
                     "positive, keyframe_seconds >= 0 (0: a pose per frame), "
                     "em_iterations >= 0 (0: submap SLAM only)");
  }
  if (options.floor_features < 0 || !(options.floor_feature_sigma_rad > 0)) {
    throw InputError(path,
                     0,
                     "stripe_slam: floor_features must be >= 0 (0: off) and "
                     "floor_feature_sigma_rad positive");
  }
  if (options.wall_features < 0 || !(options.wall_feature_sigma_m > 0)) {
    throw InputError(path,
                     0,
                     "stripe_slam: wall_features must be >= 0 (0: off) and "
                     "wall_feature_sigma_m positive");
  }
  if (options.wall_feature_pairs != "frames" &&
      options.wall_feature_pairs != "keyframes") {
    throw InputError(
        path, 0, "stripe_slam.wall_feature_pairs must be frames|keyframes");
  }
  return options;
}

std::string StripeSmoothingDefaultsYaml() {
  const StripeSmoothingOptions defaults;
  std::string text = "stripe_slam:\n";
  for (const auto& [name, field] : Fields()) {
    text += "  " + name + ": " + field.write(defaults) + "\n";
  }
  return text;
}

}  // namespace stripeslam
