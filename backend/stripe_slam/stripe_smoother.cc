#include "backend/stripe_slam/stripe_smoother.h"

#include "backend/laser_slam/scan_slam.h"
#include "backend/map/stripe_map_points.h"
#include "backend/scan_matching/scan_matcher.h"
#include "backend/solver/solver_choice.h"
#include "backend/stripe_slam/floor_hits.h"
#include "backend/stripe_slam/point_associations.h"
#include "backend/stripe_slam/step_alignment.h"
#include "backend/stripe_slam/stripe_residuals.h"
#include "frontend/geometry/lift.h"
#include "frontend/io/calibration_file.h"
#include "frontend/io/input_error.h"
#include "frontend/io/recorded_run.h"
#include "frontend/io/time_series_smoothing.h"
#include "frontend/odometry/floor_features.h"
#include "frontend/odometry/odometry_motion_model.h"
#include "frontend/odometry/wall_features.h"
#include "frontend/range/triangulation_range_model.h"
#include "frontend/stripe/stripe_detector.h"
#include "frontend/util/progress.h"
#include "frontend/util/significant_digits.h"

#include <ceres/ceres.h>
#include <ceres/normal_prior.h>

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <fstream>
#include <limits>
#include <map>
#include <memory>
#include <optional>
#include <sys/resource.h>
#include <tuple>
#include <utility>

namespace stripeslam {
namespace {

using Clock = std::chrono::steady_clock;

constexpr double kNominalOdometry[kOdometrySize] = {1.0, 0.0, 0.0, 0.0};
// The odometry block's entries as report.json names them.
constexpr const char* kOdometryNames[kOdometrySize] = {
    "odometry_scale",
    "heading_drift_rad_per_m",
    "yaw_gain_correction",
    "lateral_drift_m_per_m"};

// The calibration problem's entries in covariance order: laser delta,
// mount, ground bias, odometry block.
constexpr int kCalibrationSize =
    kLaserDeltaSize + kMountSize + kGroundBiasSize + kOdometrySize;
constexpr const char* kCalibrationNames[kCalibrationSize] = {
    "laser_plane.tilt_a",
    "laser_plane.tilt_b",
    "laser_plane.d",
    "camera_mount.roll",
    "camera_mount.pitch",
    "camera_mount.yaw",
    "camera_mount.x",
    "camera_mount.y",
    "camera_mount.z",
    "ground_bias.body_height",
    "ground_bias.body_pitch",
    "ground_bias.body_roll",
    "odometry_scale",
    "heading_drift_rad_per_m",
    "yaw_gain_correction",
    "lateral_drift_m_per_m"};
// Above this |correlation| report.json lists a pair as tied by the data.
constexpr double kStrongCorrelation = 0.8;

double SecondsSince(Clock::time_point start) {
  return std::chrono::duration<double>(Clock::now() - start).count();
}

// A processed camera frame.
struct FrameRecord {
  int64_t timestamp_ns = 0;
  std::vector<double> joints;
  BodyAttitude<double> ground;
  double pan_radians = 0;
  int submap = -1;    // stage 1
  int keyframe = -1;  // joint rounds
  std::vector<int> observations;
  int run_frame = 0;         // index in the run's frames
  cv::Mat tracking_channel;  // floor / wall features only, until tracked
};

// Frames of one stretch of time, placed relative to their middle (anchor)
// frame by odometry: a stage-1 submap or a keyframe of the joint rounds.
struct FrameGroup {
  int anchor_frame = 0;
  std::vector<int> frames;
};

// The variables of the problem.
struct Variables {
  std::vector<std::array<double, 3>> poses;  // world_from_anchor per keyframe
  std::array<double, kLaserDeltaSize> laser{0, 0, 0};
  std::array<double, kMountSize> mount{0, 0, 0, 0, 0, 0};
  std::array<double, kGroundBiasSize> ground{0, 0, 0};
  // scale, heading drift, yaw gain, lateral drift (kOdometrySize)
  std::array<double, kOdometrySize> odometry{1.0, 0.0, 0.0, 0.0};
};

SE2d PoseOf(const std::array<double, 3>& p) { return SE2d(p[0], p[1], p[2]); }

Eigen::Matrix3d UpperSqrtInformation(const Eigen::Matrix3d& information) {
  const Eigen::LLT<Eigen::Matrix3d> llt(
      0.5 * (information + information.transpose()));
  return llt.matrixU();  // SᵀS = Ω
}

// Which keyframes a solve sees: [0, end) take part, those before
// first_free are held (keyframe 0 always: the gauge); calibrate false
// holds the calibration blocks (not the odometry block).
struct RoundScope {
  int first_free = 1;
  int end = std::numeric_limits<int>::max();
  bool calibrate = true;
};

// The front end keeps triangulated points up to this multiple of
// max_range_m at the nominal calibration; the limit itself is applied at
// the current one.
constexpr double kFrontEndRangeSlack = 2.0;

// Stripe points this high over the floor (at the current calibration) or
// higher are walls for the wall features: the map's floor band.
constexpr double kWallFeatureMinHeightM = 0.03;

// Readings (joints0, ground0) smoothed with one half window for every
// column (>= 0; 0 keeps them) or, for "auto" (< 0), each column with its
// window of least estimated error (time_series_smoothing.h); `windows`
// receives the half window used per column, for the report.
TimeSeries SmoothReadings(const TimeSeries& readings,
                          double half_window_seconds,
                          std::map<std::string, double>* windows) {
  std::vector<double> chosen(readings.columns.size(), half_window_seconds);
  TimeSeries smoothed = half_window_seconds >= 0
                            ? SmoothTimeSeries(readings, half_window_seconds)
                            : SmoothTimeSeriesAdaptively(
                                  readings, kAutoSmoothingHalfWindows, &chosen);
  for (size_t j = 0; j < chosen.size(); ++j) {
    (*windows)[readings.columns[j]] = chosen[j];
  }
  return smoothed;
}

// A parameter is constrained by the data when the data shrank its prior's
// sigma by at least half.
bool ConstrainedByData(double posterior_sigma, double prior_sigma) {
  return posterior_sigma < 0.5 * prior_sigma;
}

// The pairs of calibration entries whose estimates the data ties
// together (|correlation| >= kStrongCorrelation) in `covariance`,
// strongest first: the data fixes their combination, and each alone only
// as well as the other's prior. Entries held constant (zero variance) are
// left out.
nlohmann::json StrongCorrelations(
    const Eigen::Matrix<double, kCalibrationSize, kCalibrationSize>& c) {
  nlohmann::json pairs = nlohmann::json::array();
  std::vector<std::tuple<double, int, int>> strong;
  for (int i = 0; i < kCalibrationSize; ++i) {
    for (int j = i + 1; j < kCalibrationSize; ++j) {
      const double scale = std::sqrt(c(i, i) * c(j, j));
      if (!(scale > 0)) continue;
      const double rho = RoundToSignificant(c(i, j) / scale, 3);
      if (std::abs(rho) >= kStrongCorrelation) strong.emplace_back(rho, i, j);
    }
  }
  std::stable_sort(
      strong.begin(), strong.end(), [](const auto& x, const auto& y) {
        return std::abs(std::get<0>(x)) > std::abs(std::get<0>(y));
      });
  for (const auto& [rho, i, j] : strong) {
    pairs.push_back({{"a", kCalibrationNames[i]},
                     {"b", kCalibrationNames[j]},
                     {"correlation", rho}});
  }
  return pairs;
}

// Two sightings of one point (a floor or wall feature), linearized.
struct LinearizedPointPair {
  LinearizedPoint a, b;
};

// A frame's camera (base_from_cam0) and wall stripe at the current
// calibration: where its wall features are placed.
struct FrameWalls {
  Rigid3d camera;
  std::vector<WallStripePoint> walls;
};

class StripeSmoother {
 public:
  StripeSmoother(const std::string& folder,
                 const StripeSmoothingOptions& options)
      : options_(options) {
    const auto start = Clock::now();
    run_ = ReadRecordedRun(folder);
    SmoothJoints();
    SmoothGround();
    geometry_.chain = run_.config.chain;
    geometry_.laser = LaserPlaneParameterization(run_.laser.plane);
    geometry_.laser_frame = run_.laser.frame;
    if (!options_.calibration_file.empty()) {
      prior_file_ = ReadCalibrationFile(options_.calibration_file);
      const StripeCalibrationState state =
          CalibrationStateOf(geometry_, prior_file_->values);
      prior_.laser = state.laser_delta;
      prior_.mount = state.mount;
      prior_.ground = state.ground_bias;
    }
    motion_ = MakeMotionModel(run_, options_.motion_file);
    stage_seconds_["read"] = SecondsSince(start);
  }

  // Head encoders read with white noise. A head laser moves with the
  // camera, so a joint error only turns the frame's scan; a body laser's
  // stripe is where the camera's ray meets a plane the head does not
  // carry, and the same error moves the point along the ray by range^2 /
  // baseline times it (2.5 cm at 0.5 m for 0.2 degrees). "auto" (< 0)
  // therefore smooths only a body laser's joints, each with the window of
  // least estimated error (time_series_smoothing.h).
  void SmoothJoints() {
    const double half_window = options_.joint_smoothing_seconds;
    if (half_window < 0 && run_.laser.frame != "body") return;
    run_.joints = SmoothReadings(run_.joints, half_window, &joint_smoothing_);
  }

  // ground0's height noise (2 mm a sample in the simulator) is metric while
  // the point and floor residuals are scale-free: growing the whole run
  // (plane offset, camera height, odometry scale together) shrinks the
  // noise's share of every floor residual, so noisier readings pull the
  // run's scale further (the rooms runaway, docs/results.md). The walk
  // moves the body slowly next to 30 Hz readings, so auto smooths every
  // column with its window of least estimated error.
  void SmoothGround() {
    if (!run_.ground) return;
    run_.ground = SmoothReadings(
        *run_.ground, options_.ground_smoothing_seconds, &ground_smoothing_);
  }

  SmoothingResult Run() {
    auto start = Clock::now();
    ExtractObservations();
    stage_seconds_["frontend"] = SecondsSince(start);
    if (frames_.empty()) {
      throw InputError(run_.path,
                       0,
                       "no usable frame: all " +
                           std::to_string(run_.frames.size()) +
                           " images are missing or undecodable");
    }
    BuildFrameGroups();
    InitializeVariables();
    start = Clock::now();
    FindFloorHitsFirst();
    TrackTexture();
    PlaceKeyframesInSubmaps(SubmapSlam());
    stage_seconds_["submap_slam"] = SecondsSince(start);
    start = Clock::now();
    Optimize();
    joint_odometry_ = variables_.odometry;
    stage_seconds_["optimize"] = SecondsSince(start);
    start = Clock::now();
    ComputeCovariance();
    stage_seconds_["covariance"] = SecondsSince(start);
    if (!options_.joint_trajectory && options_.em_iterations > 0) {
      // The trajectory from stage 1 again, at the refined calibration:
      // on corridors the joint rounds bend the path worse than odometry
      // (docs/results.md), so they only calibrate by default.
      start = Clock::now();
      std::copy(kNominalOdometry,
                kNominalOdometry + kOdometrySize,
                variables_.odometry.begin());
      PlaceKeyframesInSubmaps(SubmapSlam());
      stage_seconds_["submap_slam_final"] = SecondsSince(start);
    }
    return MakeResult();
  }

 private:
  bool Refining() const {
    return options_.calibration == "refine" &&
           options_.range_model == "triangulation";
  }

  void ExtractObservations() {
    StripeDetectorOptions detector_options;
    detector_options.color = LaserColor::Parse(run_.laser.color);
    const StripeDetector detector(detector_options);
    RangeModelOptions range_options;
    range_options.max_range_m = options_.max_range_m;
    if (options_.range_model == "triangulation") {
      // The range limit is applied at the current calibration
      // (PointInBase): at the nominal one, a plane a few degrees off puts
      // the points of a whole run up to half as far again as they are
      // (seed 101: 1.25 m for 0.83 m), and a cut there would drop them.
      range_options.max_range_m *= kFrontEndRangeSlack;
    }
    std::unique_ptr<RangeModel> model;
    StripeCalibrationState state;
    state.laser_delta = prior_.laser;
    state.mount = prior_.mount;
    state.ground_bias = prior_.ground;
    if (options_.range_model == "triangulation") {
      model = std::make_unique<TriangulationRangeModel>(
          run_.camera.camera, geometry_, state, range_options);
    } else {
      model = MakeRangeModel(options_.range_model,
                             run_,
                             prior_file_ ? &prior_file_->values : nullptr,
                             range_options,
                             options_.table_file);
    }
    const int pan_index = run_.config.chain.JointIndex("head_pan");
    // Wall features between keyframes alone track only the keyframes'
    // anchor frames: the other frames' images go as soon as their keyframe
    // is complete, so memory does not grow with the run.
    const bool anchors_only = options_.floor_features <= 0 &&
                              options_.wall_features > 0 &&
                              options_.wall_feature_pairs == "keyframes";
    size_t open_keyframe = 0;  // first frame of the keyframe being filled
    Progress progress("front end", run_.frames.size());
    StripeDetections detections;
    for (size_t i = 0; i < run_.frames.size(); ++i) {
      progress.Update(i + 1);  // frames started
      std::string why;
      const auto image = LoadFrameImage(run_, i, &why);
      if (image && (image->cols != run_.camera.camera.width ||
                    image->rows != run_.camera.camera.height)) {
        why = run_.ImagePath(i) + ": image size differs from cam0/sensor.yaml";
      }
      if (!image || !why.empty()) {
        ++bad_frames_;
        if (bad_frame_reasons_.size() < 10) bad_frame_reasons_.push_back(why);
        continue;
      }
      FrameRecord frame;
      frame.timestamp_ns = run_.frames[i].timestamp_ns;
      frame.joints = run_.JointsAt(frame.timestamp_ns);
      frame.ground = run_.GroundAt(frame.timestamp_ns);
      frame.pan_radians = pan_index >= 0 ? frame.joints[pan_index] : 0.0;
      detector.Detect(*image, &detections);
      const int frame_index = static_cast<int>(frames_.size());
      int kept = 0;
      for (const StripeDetection& d : detections.detections) {
        if (d.quality < options_.min_quality) continue;
        RangeMeasurement m;
        if (!model->Measure(
                frame.joints, frame.ground, Eigen::Vector2d(d.u, d.v), &m)) {
          continue;
        }
        StripeObservation obs;
        obs.ray_in_cam = m.ray_in_cam;
        obs.ground = frame.ground;
        obs.covariance = m.covariance;
        obs.height_variance = m.height_variance;
        obs.floor_hit = m.floor_hit;
        obs.frame = frame_index;
        obs.pan_radians = frame.pan_radians;
        if (options_.range_model != "triangulation") {
          obs.use_fixed_point = true;
          obs.fixed_point_in_base =
              Eigen::Vector3d(m.xy_in_base.x(), m.xy_in_base.y(), m.z_in_base);
        }
        // Every detection is kept for the map; every n-th one enters the
        // problem.
        in_problem_.push_back(kept++ % options_.column_stride == 0);
        frame.observations.push_back(static_cast<int>(observations_.size()));
        observations_.push_back(obs);
        ++detected_points_;
      }
      frame.run_frame = static_cast<int>(i);
      if (anchors_only && open_keyframe < frames_.size() &&
          StartsNewGroup(frames_[open_keyframe].timestamp_ns,
                         frame.timestamp_ns,
                         options_.keyframe_seconds)) {
        ReleaseAllButAnchor(open_keyframe, frames_.size());
        open_keyframe = frames_.size();
      }
      if (options_.floor_features > 0 || options_.wall_features > 0) {
        // Kept until the floor search has placed the stripe
        // (TrackTexture); in anchors_only mode, the anchors' alone.
        frame.tracking_channel =
            TrackingChannel(*image, detector_options.color.bgr_channel);
      }
      frames_.push_back(std::move(frame));
    }
    progress.Finish();
    // The frames vector no longer moves: point observations at its joints.
    for (StripeObservation& obs : observations_) {
      obs.joints = frames_[obs.frame].joints.data();
    }
  }

  // Floor and wall texture tracked from every frame to the next
  // (run-consecutive) once the floor search has said which stripe points
  // are floor (TrackFloor, TrackWall). The frames' tracking channels are
  // released.
  void TrackTexture() {
    if (options_.floor_features <= 0 && options_.wall_features <= 0) return;
    FloorFeatureOptions floor_options;
    floor_options.max_features = 2 * options_.floor_features;
    const FloorFeatureTracker floor_tracker(run_.camera.camera, floor_options);
    wall_options_.max_features = 2 * options_.wall_features;
    const WallFeatureTracker wall_tracker(run_.camera.camera, wall_options_);
    Progress progress("texture", frames_.size());
    const bool wall_frames =
        options_.wall_features > 0 && options_.wall_feature_pairs == "frames";
    const bool wall_keyframes = options_.wall_features > 0 &&
                                options_.wall_feature_pairs == "keyframes";
    // Frame b's walls serve again as frame a's in the next pair.
    FrameWalls walls_of_previous;
    int previous_with_walls = -1;
    // The last keyframe anchor's walls, its image kept until the next.
    FrameWalls walls_of_anchor;
    int anchor = -1;
    if (wall_keyframes && !frames_.empty() &&
        keyframes_[frames_[0].keyframe].anchor_frame == 0) {
      anchor = 0;
      walls_of_anchor = WallsOf(0);
    }
    for (size_t b = 1; b < frames_.size(); ++b) {
      progress.Update(b + 1);
      if (frames_[b].run_frame == frames_[b - 1].run_frame + 1) {
        const int a = static_cast<int>(b) - 1;
        if (options_.floor_features > 0) {
          TrackFloor(floor_tracker, a, static_cast<int>(b));
        }
        if (wall_frames) {
          const FrameWalls walls_a = previous_with_walls == a
                                         ? std::move(walls_of_previous)
                                         : WallsOf(a);
          walls_of_previous = WallsOf(static_cast<int>(b));
          previous_with_walls = static_cast<int>(b);
          TrackWall(
              wall_tracker, a, static_cast<int>(b), walls_a, walls_of_previous);
        }
      }
      if (wall_keyframes) {
        const int k = frames_[b].keyframe;
        if (keyframes_[k].anchor_frame == static_cast<int>(b)) {
          FrameWalls walls_b = WallsOf(static_cast<int>(b));
          if (anchor >= 0 && frames_[anchor].keyframe == k - 1) {
            TrackWall(wall_tracker,
                      anchor,
                      static_cast<int>(b),
                      walls_of_anchor,
                      walls_b);
          }
          if (anchor >= 0) frames_[anchor].tracking_channel.release();
          anchor = static_cast<int>(b);
          walls_of_anchor = std::move(walls_b);
        }
      }
      if (static_cast<int>(b) - 1 != anchor) {
        frames_[b - 1].tracking_channel.release();
      }
    }
    if (!frames_.empty()) frames_.back().tracking_channel.release();
    if (anchor >= 0) frames_[anchor].tracking_channel.release();
    progress.Finish();
    for (FloorFeature& feature : floor_features_) {
      for (StripeObservation* obs : {&feature.a, &feature.b}) {
        obs->joints = frames_[obs->frame].joints.data();
        obs->anchor_from_frame = anchor_from_frame_[obs->frame];
        obs->keyframe = frames_[obs->frame].keyframe;
      }
    }
  }

  // base_from_cam0 of frame f at the current calibration.
  Rigid3d CameraInBase(int f) const {
    return BaseFromCamera<double>(geometry_.chain,
                                  frames_[f].joints.data(),
                                  frames_[f].ground,
                                  variables_.mount.data(),
                                  variables_.ground.data());
  }

  // The motion model's step from frame a to frame b, as the trackers'
  // guess.
  Rigid3d ModelStep(int a, int b) const {
    return Lift(
        motion_->MotionBetween(frames_[a].timestamp_ns, frames_[b].timestamp_ns)
            .mean);
  }

  // Frame f's stripe points at the current calibration, with the pixel
  // each was detected at (the point re-projected); camera is
  // CameraInBase(f).
  std::vector<StripePixelPoint> StripePixels(int f,
                                             const Rigid3d& camera) const {
    const Rigid3d camera_from_base = camera.inverse();
    std::vector<StripePixelPoint> stripe;
    for (int o : frames_[f].observations) {
      StripePixelPoint q;
      if (!ObservationPointInBase(geometry_,
                                  observations_[o],
                                  variables_.laser.data(),
                                  variables_.mount.data(),
                                  variables_.ground.data(),
                                  &q.point_in_floor)) {
        continue;
      }
      q.pixel = run_.camera.camera.Project(
          Eigen::Vector3d(camera_from_base * q.point_in_floor));
      q.on_floor = floor_[o];
      stripe.push_back(q);
    }
    return stripe;
  }

  // Frame f's stripe points on walls at the current calibration: not floor
  // hits, and above the map's floor band; camera is CameraInBase(f).
  std::vector<WallStripePoint> WallStripe(int f, const Rigid3d& camera) const {
    std::vector<WallStripePoint> walls;
    for (const StripePixelPoint& q : StripePixels(f, camera)) {
      if (q.on_floor || q.point_in_floor.z() < kWallFeatureMinHeightM) {
        continue;
      }
      walls.push_back({q.pixel, q.point_in_floor.head<2>()});
    }
    return walls;
  }

  FrameWalls WallsOf(int f) const {
    const Rigid3d camera = CameraInBase(f);
    return {camera, WallStripe(f, camera)};
  }

  // Floor texture from frame a to b: the stripe's walls masked
  // (ClearFloorRows at the current calibration), the cameras guessed at it
  // and the motion model's step. Each correspondence becomes a
  // FloorFeature.
  void TrackFloor(const FloorFeatureTracker& tracker, int a, int b) {
    const FrameRecord& fa = frames_[a];
    const FrameRecord& fb = frames_[b];
    const Rigid3d camera_a = CameraInBase(a);
    const std::vector<FloorCorrespondence> found = tracker.Track(
        fa.tracking_channel,
        fb.tracking_channel,
        camera_a,
        ModelStep(a, b) * CameraInBase(b),
        ClearFloorRows(
            run_.camera.camera, camera_a, StripePixels(a, camera_a)));
    const int n = std::min<int>(found.size(), options_.floor_features);
    if (n == 0) return;
    ++floor_feature_pairs_;
    for (int k = 0; k < n; ++k) {
      // Every n-th of the found, quality first: spread over the region.
      const FloorCorrespondence& c = found[k * found.size() / n];
      Eigen::Vector3d p;
      if (!RayOnFloor(camera_a, c.ray_a, &p)) continue;
      // The angle's error carried to the floor: along the view it grows
      // with distance^2 / height.
      const double distance = (p - camera_a.translation).norm();
      const double sigma = options_.floor_feature_sigma_rad * distance *
                           distance / camera_a.translation.z();
      const auto sighting = [&](int f, const Eigen::Vector3d& ray) {
        StripeObservation obs;
        obs.floor_feature = true;
        obs.ray_in_cam = ray;
        obs.ground = frames_[f].ground;
        obs.frame = f;
        obs.pan_radians = frames_[f].pan_radians;
        return obs;
      };
      floor_features_.push_back(
          {sighting(a, c.ray_a), sighting(b, c.ray_b), sigma, n});
    }
  }

  // Wall texture from frame a to b, each feature on the wall its frame's
  // stripe gives at the current calibration; kept as rays and columns, so
  // that every round places it again (WallFeaturePoint).
  void TrackWall(const WallFeatureTracker& tracker,
                 int a,
                 int b,
                 const FrameWalls& walls_a,
                 const FrameWalls& walls_b) {
    const std::vector<WallCorrespondence> found =
        tracker.Track(frames_[a].tracking_channel,
                      frames_[b].tracking_channel,
                      walls_a.camera,
                      walls_b.camera,
                      ModelStep(a, b),
                      walls_a.walls,
                      walls_b.walls);
    const int n = std::min<int>(found.size(), options_.wall_features);
    if (n == 0) return;
    ++wall_feature_pairs_;
    for (int k = 0; k < n; ++k) {
      // Every n-th of the found, quality first: spread over the walls.
      const WallCorrespondence& c = found[k * found.size() / n];
      WallFeature feature;
      feature.frame_a = a;
      feature.frame_b = b;
      feature.ray_a = c.ray_a;
      feature.ray_b = c.ray_b;
      feature.column_a = c.pixel_a.x();
      feature.column_b = c.pixel_b.x();
      feature.in_frame_pair = n;
      wall_features_.push_back(feature);
    }
  }

  // A wall feature's sighting in frame f (ray, image column) at the
  // current calibration, as a fixed point of `base` for one round.
  bool WallFeaturePoint(int f,
                        const Eigen::Vector3d& ray,
                        double column,
                        const FrameWalls& at,
                        StripeObservation* obs) const {
    WallPlane wall;
    Eigen::Vector3d point;
    if (!WallAt(at.walls, column, wall_options_, &wall) ||
        !RayOnWall(at.camera, ray, wall, &point)) {
      return false;
    }
    obs->use_fixed_point = true;
    obs->fixed_point_in_base = point;
    obs->frame = f;
    obs->keyframe = frames_[f].keyframe;
    obs->anchor_from_frame = anchor_from_frame_[f];
    return true;
  }

  // Each wall feature's two sightings must be one point: point-to-point
  // (x and y) for the pairs whose keyframes are all below `end`, sigma
  // wall_feature_sigma_m times sqrt(features of its frame pair). Placed
  // at the current calibration and held in the round: the walk along the
  // walls at the current range scale. A pair of two anchor frames whose
  // keyframes are both held (below first_free) depends on no free
  // variable and is left out: in the incremental pass the past's pairs
  // would otherwise be evaluated in every window.
  void AddWallFeatureResiduals(int first_free,
                               int end,
                               ceres::LossFunction* loss,
                               ceres::Problem* problem) {
    if (wall_features_.empty()) return;
    std::map<int, FrameWalls> frame_walls;
    const auto walls_of = [&](int f) -> const FrameWalls& {
      auto it = frame_walls.find(f);
      if (it == frame_walls.end()) {
        it = frame_walls.emplace(f, WallsOf(f)).first;
      }
      return it->second;
    };
    wall_observations_.assign(wall_features_.size(), {});
    wall_linearized_.assign(wall_features_.size(), {});
    StripeCalibrationState around;
    around.laser_delta = variables_.laser;
    around.mount = variables_.mount;
    around.ground_bias = variables_.ground;
    for (size_t i = 0; i < wall_features_.size(); ++i) {
      const WallFeature& feature = wall_features_[i];
      const int keyframe_a = frames_[feature.frame_a].keyframe;
      const int keyframe_b = frames_[feature.frame_b].keyframe;
      if (std::max(keyframe_a, keyframe_b) >= end) continue;
      if (std::max(keyframe_a, keyframe_b) < first_free &&
          keyframes_[keyframe_a].anchor_frame == feature.frame_a &&
          keyframes_[keyframe_b].anchor_frame == feature.frame_b) {
        continue;
      }
      std::pair<StripeObservation, StripeObservation>& obs =
          wall_observations_[i];
      if (!WallFeaturePoint(feature.frame_a,
                            feature.ray_a,
                            feature.column_a,
                            walls_of(feature.frame_a),
                            &obs.first) ||
          !WallFeaturePoint(feature.frame_b,
                            feature.ray_b,
                            feature.column_b,
                            walls_of(feature.frame_b),
                            &obs.second)) {
        continue;
      }
      LinearizedPointPair& linearized = wall_linearized_[i];
      linearized.a = LinearizePoint(geometry_, obs.first, around);
      linearized.b = LinearizePoint(geometry_, obs.second, around);
      if (!linearized.a.valid || !linearized.b.valid) continue;
      const double sigma =
          options_.wall_feature_sigma_m *
          std::sqrt(static_cast<double>(feature.in_frame_pair));
      AddPointToPoint(linearized, keyframe_a, keyframe_b, sigma, loss, problem);
    }
  }

  // A frame at `timestamp_ns` opens a new stretch of `seconds` (every
  // frame its own when 0) after the one that began at `first_ns`.
  static bool StartsNewGroup(int64_t first_ns,
                             int64_t timestamp_ns,
                             double seconds) {
    const int64_t span_ns = static_cast<int64_t>(seconds * 1e9);
    return timestamp_ns - first_ns >= std::max<int64_t>(span_ns, 1);
  }

  // The middle frame of the group [begin, end) of frames_.
  static int AnchorOf(size_t begin, size_t end) {
    return static_cast<int>(begin + (end - begin) / 2);
  }

  // The tracking images of frames [begin, end), one keyframe, but its
  // anchor's (ExtractObservations).
  void ReleaseAllButAnchor(size_t begin, size_t end) {
    const int anchor = AnchorOf(begin, end);
    for (size_t f = begin; f < end; ++f) {
      if (static_cast<int>(f) != anchor) frames_[f].tracking_channel.release();
    }
  }

  // Frames in stretches of `seconds` (every frame alone when 0).
  std::vector<FrameGroup> GroupFrames(double seconds) const {
    std::vector<FrameGroup> groups;
    for (size_t i = 0; i < frames_.size(); ++i) {
      if (groups.empty() ||
          StartsNewGroup(frames_[groups.back().frames.front()].timestamp_ns,
                         frames_[i].timestamp_ns,
                         seconds)) {
        groups.emplace_back();
      }
      groups.back().frames.push_back(static_cast<int>(i));
    }
    for (FrameGroup& group : groups) {
      // Frames of a group are consecutive indices.
      group.anchor_frame =
          AnchorOf(group.frames.front(), group.frames.back() + 1);
    }
    return groups;
  }

  // Stage 1 matches 2 s submaps: enough wall for a scan. The joint rounds
  // give each short keyframe its own pose, since odometry inside a long
  // submap is off by ~1 degree at its ends, ~1 cm on a wall 0.6 m away:
  // rigid submaps would bias the point residuals.
  void BuildFrameGroups() {
    submaps_ = GroupFrames(options_.submap_seconds);
    keyframes_ = GroupFrames(options_.keyframe_seconds);
    submap_from_frame_.resize(frames_.size());
    anchor_from_frame_.resize(frames_.size());
    for (size_t k = 0; k < submaps_.size(); ++k) {
      for (int f : submaps_[k].frames) {
        frames_[f].submap = static_cast<int>(k);
        submap_from_frame_[f] = OdometryBetween(submaps_[k].anchor_frame, f);
      }
    }
    for (size_t k = 0; k < keyframes_.size(); ++k) {
      for (int f : keyframes_[k].frames) {
        frames_[f].keyframe = static_cast<int>(k);
        anchor_from_frame_[f] = OdometryBetween(keyframes_[k].anchor_frame, f);
        for (int o : frames_[f].observations) {
          observations_[o].anchor_from_frame = anchor_from_frame_[f];
          observations_[o].keyframe = static_cast<int>(k);
        }
      }
    }
  }

  SE2d OdometryBetween(int from_frame, int to_frame) const {
    return motion_
        ->MotionBetween(frames_[from_frame].timestamp_ns,
                        frames_[to_frame].timestamp_ns)
        .mean;
  }

  void InitializeVariables() {
    variables_.laser = prior_.laser;
    variables_.mount = prior_.mount;
    variables_.ground = prior_.ground;
    initial_poses_ = OdometryChain(keyframes_, &odometry_steps_);
    initial_submap_poses_ = OdometryChain(submaps_, &submap_steps_);
    variables_.poses = initial_poses_;
  }

  // The groups' anchors chained by odometry from the first one, and the
  // steps between consecutive anchors.
  std::vector<std::array<double, 3>> OdometryChain(
      const std::vector<FrameGroup>& groups,
      std::vector<RelativeMotion>* steps) const {
    std::vector<std::array<double, 3>> poses(groups.size());
    steps->clear();
    SE2d world_from_anchor;
    for (size_t k = 0; k < groups.size(); ++k) {
      if (k > 0) {
        const RelativeMotion step = motion_->MotionBetween(
            AnchorTime(groups[k - 1]), AnchorTime(groups[k]));
        world_from_anchor = world_from_anchor * step.mean;
        steps->push_back(step);
      }
      poses[k] = {
          world_from_anchor.x, world_from_anchor.y, world_from_anchor.theta};
    }
    return poses;
  }

  int64_t AnchorTime(const FrameGroup& group) const {
    return frames_[group.anchor_frame].timestamp_ns;
  }

  // Floor hits pin the laser plane before any pose is known (see
  // floor_hits.h): they start the plane at its floor estimate and mark the
  // points that are free space, not walls.
  void FindFloorHitsFirst() {
    floor_.assign(observations_.size(), false);
    if (!Refining()) {
      std::vector<Eigen::Vector2d> points;
      std::vector<bool> valid;
      std::vector<double> heights;
      ProjectAll(&points, &valid, &heights);
      for (size_t i = 0; i < observations_.size(); ++i) {
        floor_[i] = valid[i] && std::abs(heights[i]) < options_.floor_height_m;
      }
      return;
    }
    // Search within two prior sigmas of the nominal plane.
    FloorHitSearchOptions search_options;
    search_options.max_tilt_from_prior_rad = 2 * options_.prior_plane_tilt_rad;
    search_options.max_offset_from_prior_m = 2 * options_.prior_plane_offset_m;
    const FloorHitSearch search =
        FindFloorHits(geometry_,
                      observations_,
                      variables_.mount.data(),
                      variables_.ground.data(),
                      geometry_.laser.Apply(variables_.laser.data()),
                      search_options);
    floor_search_candidates_ = search.candidates;
    floor_search_inliers_ = search.inliers;
    floor_search_rounds_ = search.rounds;
    if (!search.found) return;
    floor_plane_found_ = true;
    floor_ = search.floor_hit;
    const Eigen::Vector3d delta = geometry_.laser.DeltaOf(search.plane);
    std::copy(delta.data(), delta.data() + 3, variables_.laser.begin());
  }

  // Stage 1: the submaps as 2D scans through the laser SLAM core
  // (odometry between submaps, verified loop closures, robust pose graph)
  // at the current calibration, from `submap_odometry` (default: the
  // motion model's). Sets the loop closures and returns the solved submap
  // poses; the caller places the keyframes.
  std::vector<SE2d> SubmapSlam(const std::vector<SE2d>& submap_odometry = {}) {
    std::vector<SlamScan> scans(submaps_.size());
    for (size_t k = 0; k < submaps_.size(); ++k) {
      scans[k].timestamp_ns = AnchorTime(submaps_[k]);
      scans[k].odometry = submap_odometry.empty()
                              ? PoseOf(initial_submap_poses_[k])
                              : submap_odometry[k];
      if (k > 0) {
        scans[k].has_odometry_covariance = true;
        scans[k].odometry_covariance = submap_steps_[k - 1].covariance;
      }
    }
    std::vector<WeightedPoints2D> points(submaps_.size());
    for (size_t i = 0; i < observations_.size(); ++i) {
      if (floor_[i]) continue;
      const StripeObservation& obs = observations_[i];
      Eigen::Vector3d in_base;
      if (!PointInBase(obs, &in_base) || !IsWallHeight(in_base.z())) continue;
      points[frames_[obs.frame].submap].push_back(
          {submap_from_frame_[obs.frame] * Eigen::Vector2d(in_base.head<2>()),
           1.0});
    }
    for (size_t k = 0; k < submaps_.size(); ++k) {
      scans[k].match_points = VoxelFilter(points[k], options_.submap_voxel_m);
    }
    LaserSlamOptions slam = options_.submap_slam;
    slam.keyframe_distance_meters = 0;  // every submap is a keyframe
    slam.keyframe_rotation_radians = 0;
    slam.refine_all_scans = false;
    slam.quiet = true;
    slam.loop_closure = options_.loop_closure;
    slam.num_threads = options_.threads;
    const SmoothingResult result = SmoothScans(std::move(scans), slam);
    // Loop closures between submap anchors, moved to the keyframes holding
    // those anchor frames.
    loop_closures_.clear();
    for (PoseGraphEdge edge : result.graph.edges) {
      if (!edge.loop_closure) continue;
      const int from = submaps_[edge.from].anchor_frame;
      const int to = submaps_[edge.to].anchor_frame;
      edge.measurement = anchor_from_frame_[from] * edge.measurement *
                         anchor_from_frame_[to].inverse();
      edge.from = frames_[from].keyframe;
      edge.to = frames_[to].keyframe;
      if (edge.from != edge.to) loop_closures_.push_back(edge);
    }
    slam_report_ = result.report;
    std::vector<SE2d> solved;
    for (const auto& pose : result.trajectory) {
      solved.push_back(pose.world_from_base);
    }
    return solved;
  }

  // Each keyframe placed by odometry in the solved submap of its anchor
  // frame.
  void PlaceKeyframesInSubmaps(const std::vector<SE2d>& solved_submaps) {
    for (size_t k = 0; k < keyframes_.size(); ++k) {
      const int f = keyframes_[k].anchor_frame;
      const SE2d pose =
          solved_submaps[frames_[f].submap] * submap_from_frame_[f];
      variables_.poses[k] = {pose.x, pose.y, pose.theta};
    }
  }

  // Wall points are those the map draws as hits: a floor point's height
  // error grows to centimetres at 1 m, and floor points taken for walls
  // move with the robot, so across frames they say it stood still.
  static bool IsWallHeight(double z_in_base) {
    return z_in_base > StripeMapPointOptions().min_obstacle_height_meters;
  }

  // The observation's point in base at the current calibration; false
  // where its ray misses the plane or the point lies beyond max_range_m.
  bool PointInBase(const StripeObservation& obs, Eigen::Vector3d* p) const {
    return ObservationPointInBase(geometry_,
                                  obs,
                                  variables_.laser.data(),
                                  variables_.mount.data(),
                                  variables_.ground.data(),
                                  p) &&
           (obs.use_fixed_point || p->head<2>().norm() <= options_.max_range_m);
  }

  // An observation's point in world and its height above the floor at the
  // current variables; false where the ray misses the plane.
  bool Project(const StripeObservation& obs,
               Eigen::Vector2d* in_world,
               double* height) const {
    Eigen::Vector3d in_base;
    if (!PointInBase(obs, &in_base)) return false;
    *in_world = BaseToWorld(obs,
                            variables_.poses[obs.keyframe].data(),
                            variables_.odometry.data(),
                            Eigen::Vector2d(in_base.head<2>()));
    *height = in_base.z();
    return true;
  }

  // Project for every observation.
  void ProjectAll(std::vector<Eigen::Vector2d>* points,
                  std::vector<bool>* valid,
                  std::vector<double>* heights) const {
    points->assign(observations_.size(), Eigen::Vector2d::Zero());
    valid->assign(observations_.size(), false);
    heights->assign(observations_.size(), 0.0);
    for (size_t i = 0; i < observations_.size(); ++i) {
      (*valid)[i] = Project(observations_[i], &(*points)[i], &(*heights)[i]);
    }
  }

  // One E-step: the problem's points (every column_stride-th) projected at
  // the current estimate, split into floor hits (returned in `floor`) and
  // wall points, the wall points associated within `radius_m`.
  std::vector<PointAssociation> AssociateAtCurrentEstimate(
      double radius_m,
      std::vector<bool>* floor,
      const RoundScope& scope = RoundScope()) const {
    std::vector<Eigen::Vector2d> points;
    std::vector<bool> valid;
    std::vector<double> heights;
    ProjectAll(&points, &valid, &heights);
    std::vector<bool> wall(observations_.size(), false);
    // Every point (not only the problem's) above the map's floor band.
    std::vector<bool> above_floor(observations_.size(), false);
    const double floor_band = StripeMapPointOptions().max_floor_height_meters;
    floor->assign(observations_.size(), false);
    for (size_t i = 0; i < observations_.size(); ++i) {
      if (!valid[i]) continue;
      above_floor[i] = heights[i] > floor_band;
      if (!in_problem_[i] || observations_[i].keyframe >= scope.end) continue;
      (*floor)[i] = std::abs(heights[i]) < options_.floor_height_m;
      wall[i] = IsWallHeight(heights[i]);
    }
    ClearFloorHitsNextToWalls(
        observations_, above_floor, options_.floor_wall_margin_columns, floor);
    AssociationOptions association;
    association.radius_m = radius_m;
    association.normal_radius_m = options_.normal_radius_m;
    association.min_pan_separation_rad = options_.min_pan_separation_rad;
    association.model_sigma_m = options_.model_sigma_m;
    std::vector<PointAssociation> associations =
        AssociatePoints(observations_, points, wall, association);
    // Pairs between held keyframes only would constrain nothing.
    associations.erase(
        std::remove_if(associations.begin(),
                       associations.end(),
                       [&](const PointAssociation& a) {
                         return std::max(observations_[a.a].keyframe,
                                         observations_[a.b].keyframe) <
                                scope.first_free;
                       }),
        associations.end());
    return associations;
  }

  // Stage 1 again, its odometry replaced by the incremental pass's
  // trajectory: that has the heading drift of the walk mostly removed, so
  // revisits land within the loop search radius that raw odometry (degrees
  // off per metre) leaves them outside of, and the pose graph starts from
  // the pass's poses.
  void SubmapSlamFromCurrentPoses() {
    std::vector<SE2d> submap_odometry;
    submap_odometry.reserve(submaps_.size());
    for (const FrameGroup& submap : submaps_) {
      submap_odometry.push_back(FramePose(
          variables_.poses, submap.anchor_frame, variables_.odometry.data()));
    }
    const std::vector<SE2d> solved = SubmapSlam(submap_odometry);
    // Each keyframe keeps its place from the pass inside its submap and
    // moves with the submap's correction: PlaceKeyframesInSubmaps (by
    // odometry from the submap's anchor) would undo the pass every 2 s.
    for (size_t k = 0; k < keyframes_.size(); ++k) {
      const int j = frames_[keyframes_[k].anchor_frame].submap;
      const SE2d moved = solved[j] * submap_odometry[j].inverse() *
                         PoseOf(variables_.poses[k]);
      variables_.poses[k] = {moved.x, moved.y, moved.theta};
    }
  }

  // Before the EM rounds, the keyframes are brought in a few seconds at a
  // time: each new stretch is placed by odometry from the already-solved
  // past, then the last window is solved against everything before it
  // (calibration held, the odometry block free: with the nominal heading
  // drift held the windows inherit its bias). Over a whole room odometry
  // drifts by degrees, centimetres on a wall a metre away: outside the
  // association radius, so the full problem started from odometry keeps
  // that drift; over a few seconds it does not.
  void IncrementalPass() {
    const double step_s = options_.incremental_step_seconds;
    if (step_s <= 0 || keyframes_.size() < 3) return;
    const int64_t step_ns = static_cast<int64_t>(step_s * 1e9);
    const int64_t window_ns =
        static_cast<int64_t>(options_.incremental_window_seconds * 1e9);
    const int n = static_cast<int>(keyframes_.size());
    Progress progress("incremental", n);
    int end = 1;
    while (end < n) {
      const int first_new = end;
      const int64_t end_ns = AnchorTime(keyframes_[end - 1]) + step_ns;
      while (end < n && AnchorTime(keyframes_[end]) <= end_ns) ++end;
      AlignNewStretch(first_new, end, 2 * window_ns);
      RoundScope scope;
      scope.end = end;
      scope.calibrate = false;
      while (scope.first_free < end - 1 &&
             AnchorTime(keyframes_[scope.first_free]) <
                 AnchorTime(keyframes_[end - 1]) - window_ns) {
        ++scope.first_free;
      }
      const SE2d before = PoseOf(variables_.poses[end - 1]);
      std::vector<bool> floor;
      const std::vector<PointAssociation> associations =
          AssociateAtCurrentEstimate(
              options_.association_radius_start_m, &floor, scope);
      SolveRound(associations, floor, scope);
      // Later keyframes follow the last solved one rigidly.
      MoveKeyframesFrom(end,
                        PoseOf(variables_.poses[end - 1]) * before.inverse());
      progress.Update(end);
    }
    progress.Finish();
  }

  // Moves keyframes [first_new, n) rigidly by the match of the wall points
  // of [first_new, end) against those of the keyframes solved in the
  // `past_ns` before them (step_alignment.h).
  void AlignNewStretch(int first_new, int end, int64_t past_ns) {
    const int64_t since = AnchorTime(keyframes_[first_new - 1]) - past_ns;
    WeightedPoints2D past, stretch;
    for (const StripeObservation& obs : observations_) {
      const int k = obs.keyframe;
      const bool in_stretch = k >= first_new && k < end;
      if (!in_stretch &&
          (k >= first_new || AnchorTime(keyframes_[k]) < since)) {
        continue;
      }
      Eigen::Vector2d in_world;
      double height;
      if (!Project(obs, &in_world, &height) || !IsWallHeight(height)) continue;
      (in_stretch ? stretch : past).push_back({in_world, 1.0});
    }
    const StepAlignment alignment = AlignStretchToPast(
        past, stretch, PoseOf(variables_.poses[first_new - 1]));
    if (!alignment.applied) return;
    ++aligned_stretches_;
    MoveKeyframesFrom(first_new, alignment.correction);
  }

  // Keyframes [first, n) as correction * pose.
  void MoveKeyframesFrom(int first, const SE2d& correction) {
    for (size_t k = first; k < keyframes_.size(); ++k) {
      const SE2d moved = correction * PoseOf(variables_.poses[k]);
      variables_.poses[k] = {moved.x, moved.y, moved.theta};
    }
  }

  void Optimize() {
    // The pass holds the calibration, so it needs one the floor has
    // anchored: from the nominal one (plane 3.9 degrees off on seed 31,
    // `--calibration fixed` or no floor hits) the windows inherit its bias
    // and the run drifts 0.1-0.3 m (docs/results.md).
    incremental_pass_ = Refining() && floor_plane_found_ &&
                        options_.em_iterations > 0 &&
                        options_.incremental_step_seconds > 0;
    if (incremental_pass_) {
      // Stage 1's loop closures were searched from raw odometry, which
      // misses revisits on new seeds (whole loop route, seed 73: 1 closure,
      // 0.19 m). The pass holds the past, so it cannot spread a closure
      // over its loop: it runs without them, and they are searched again
      // from its trajectory.
      loop_closures_.clear();
      IncrementalPass();
      pass_odometry_ = variables_.odometry;
      if (options_.loop_closure) SubmapSlamFromCurrentPoses();
    }
    const int rounds = options_.em_iterations;
    Progress progress("smoothing", rounds);
    for (int round = 0; round < rounds; ++round) {
      progress.Update(round + 1);  // rounds started
      const double w =
          rounds > 1 ? static_cast<double>(round) / (rounds - 1) : 1.0;
      std::vector<bool> floor;
      const std::vector<PointAssociation> associations =
          AssociateAtCurrentEstimate(
              (1 - w) * options_.association_radius_start_m +
                  w * options_.association_radius_end_m,
              &floor);
      SolveRound(associations, floor);
      last_associations_ = associations.size();
      last_floor_hits_ = std::count(floor.begin(), floor.end(), true);
    }
    progress.Finish();
  }

  // A round's problem and the robust losses it uses (declared first, so
  // they outlive the problem, which does not own them).
  struct RoundProblem {
    ceres::CauchyLoss loop_loss{1.0};
    ceres::CauchyLoss point_loss;
    ceres::Problem problem;
    explicit RoundProblem(double robust_scale)
        : point_loss(robust_scale), problem(NotOwningLosses()) {}
    static ceres::Problem::Options NotOwningLosses() {
      ceres::Problem::Options options;
      options.loss_function_ownership = ceres::DO_NOT_TAKE_OWNERSHIP;
      return options;
    }
  };

  // One round's problem over the keyframes of `scope`: odometry, loop
  // closures (robust), point-to-line pairs and floor hits (robust), priors.
  // Shared by SolveRound and the covariance, which must see the same
  // problem; `frame_counts_once` as in AddMeasurementResiduals.
  void BuildRound(const std::vector<PointAssociation>& associations,
                  const std::vector<bool>& floor,
                  const RoundScope& scope,
                  bool frame_counts_once,
                  RoundProblem* round) {
    ceres::Problem* problem = &round->problem;
    problem->AddParameterBlock(variables_.laser.data(), 3);
    problem->AddParameterBlock(variables_.mount.data(), 6);
    problem->AddParameterBlock(variables_.ground.data(), 3);
    problem->AddParameterBlock(variables_.odometry.data(), kOdometrySize);
    const int end = std::min<int>(scope.end, variables_.poses.size());
    for (int k = 0; k < end; ++k) {
      problem->AddParameterBlock(variables_.poses[k].data(), 3);
      if (k < scope.first_free) {
        problem->SetParameterBlockConstant(variables_.poses[k].data());
      }
    }
    AddOdometryResiduals(end, problem);
    AddLoopClosureResiduals(scope.first_free, end, &round->loop_loss, problem);
    AddMeasurementResiduals(
        associations,
        Refining() && scope.calibrate ? floor : std::vector<bool>(),
        &round->point_loss,
        problem,
        frame_counts_once);
    AddFloorFeatureResiduals(
        end, &round->point_loss, problem, frame_counts_once);
    AddWallFeatureResiduals(scope.first_free, end, &round->point_loss, problem);
    AddPriors(problem);
  }

  void SolveRound(const std::vector<PointAssociation>& associations,
                  const std::vector<bool>& floor,
                  const RoundScope& scope = RoundScope()) {
    RoundProblem round(options_.robust_scale);
    BuildRound(associations, floor, scope, /*frame_counts_once=*/false, &round);
    ceres::Problem& problem = round.problem;
    double* laser = variables_.laser.data();
    double* mount = variables_.mount.data();
    double* ground = variables_.ground.data();
    BoundToPriors(&problem);
    if (!Refining() || !scope.calibrate) {
      problem.SetParameterBlockConstant(laser);
      problem.SetParameterBlockConstant(mount);
      problem.SetParameterBlockConstant(ground);
    } else if (!options_.refine_mount_translation) {
      problem.SetManifold(mount, new ceres::SubsetManifold(6, {3, 4, 5}));
    }
    ceres::Solver::Options solver = DefaultSolverOptions(options_.threads);
    solver.max_num_iterations = options_.max_solver_iterations;
    solver.function_tolerance = 1e-8;
    ceres::Solver::Summary summary;
    ceres::Solve(solver, &problem, &summary);
    last_summary_ = summary.BriefReport();
    iterations_ += static_cast<int>(summary.iterations.size());
    // The report's initial cost is the whole problem's, not a window's.
    if (first_cost_ < 0 && scope.calibrate) first_cost_ = summary.initial_cost;
    final_cost_ = summary.final_cost;
    termination_ = ceres::TerminationTypeToString(summary.termination_type);
  }

  // Odometry between consecutive anchors [0, end) (Gaussian: odometry is
  // not where outliers come from). Between held keyframes too: those
  // residuals constrain only the odometry block, and they are how a window
  // of the incremental pass remembers the turns and drifts the past has
  // shown (otherwise a straight window pulls the yaw gain back to its
  // prior).
  void AddOdometryResiduals(int end, ceres::Problem* problem) {
    for (int k = 0; k + 1 < end; ++k) {
      const RelativeMotion& step = odometry_steps_[k];
      const Eigen::Matrix3d information =
          (step.covariance + 1e-8 * Eigen::Matrix3d::Identity()).inverse();
      problem->AddResidualBlock(
          OdometryResidual::Create(step.mean,
                                   step.mean.translation().norm(),
                                   UpperSqrtInformation(information)),
          nullptr,
          variables_.poses[k].data(),
          variables_.poses[k + 1].data(),
          variables_.odometry.data());
    }
  }

  // Loop closures with an end in [first_free, end) and none beyond.
  void AddLoopClosureResiduals(int first_free,
                               int end,
                               ceres::LossFunction* loss,
                               ceres::Problem* problem) {
    for (const PoseGraphEdge& closure : loop_closures_) {
      if (std::max(closure.from, closure.to) >= end ||
          std::max(closure.from, closure.to) < first_free) {
        continue;
      }
      problem->AddResidualBlock(
          RelativePoseResidual::Create(
              closure.measurement, UpperSqrtInformation(closure.information)),
          loss,
          variables_.poses[closure.from].data(),
          variables_.poses[closure.to].data());
    }
  }

  // Keeps every calibration and odometry parameter within three prior
  // sigmas: without a metric anchor (no floor hits) shrinking the plane
  // offset and the odometry scale together would shrink every point
  // residual, and the many point residuals would outvote the priors.
  void BoundToPriors(ceres::Problem* problem) {
    for (const PriorBlock& prior : PriorBlocks()) {
      for (int i = 0; i < prior.bounded; ++i) {
        const double width = 3 * prior.sigmas[i];
        problem->SetParameterLowerBound(prior.block, i, prior.mean[i] - width);
        problem->SetParameterUpperBound(prior.block, i, prior.mean[i] + width);
      }
    }
  }

  // The point-to-line residuals of `associations` and a floor-hit residual
  // for every observation marked in `floor` (may be empty), with `loss`
  // (null: plain squares). Shared by the solve and the covariance problem.
  // `frame_counts_once`: the covariance's weighting. A frame's wall pairs
  // together count as one pair and its floor hits as one hit: they share
  // the frame's joint and ground0 readings and its gait wobble, errors the
  // per-point sigmas treat as independent.
  void AddMeasurementResiduals(
      const std::vector<PointAssociation>& associations,
      const std::vector<bool>& floor,
      ceres::LossFunction* loss,
      ceres::Problem* problem,
      bool frame_counts_once = false) {
    double* laser = variables_.laser.data();
    double* mount = variables_.mount.data();
    double* ground = variables_.ground.data();
    // Every point the residuals use, linearized at the current calibration
    // (the problem's residuals point into linearized_ until the next call).
    StripeCalibrationState around;
    around.laser_delta = variables_.laser;
    around.mount = variables_.mount;
    around.ground_bias = variables_.ground;
    linearized_.assign(observations_.size(), LinearizedPoint());
    const auto linearized = [&](int i) -> const LinearizedPoint* {
      LinearizedPoint& p = linearized_[i];
      if (p.observation == nullptr) {
        p = LinearizePoint(geometry_, observations_[i], around);
      }
      return p.valid ? &p : nullptr;
    };
    // sigma * sqrt(n) for the n measurements of one frame.
    std::vector<int> pairs_in_frame, floor_hits_in_frame;
    if (frame_counts_once) {
      pairs_in_frame.assign(frames_.size(), 0);
      floor_hits_in_frame.assign(frames_.size(), 0);
      for (const PointAssociation& a : associations) {
        ++pairs_in_frame[observations_[a.a].frame];
      }
      for (size_t i = 0; i < floor.size(); ++i) {
        if (floor[i]) ++floor_hits_in_frame[observations_[i].frame];
      }
    }
    const auto inflation = [&](const std::vector<int>& in_frame, int i) {
      return frame_counts_once ? std::sqrt(static_cast<double>(
                                     in_frame[observations_[i].frame]))
                               : 1.0;
    };
    for (const PointAssociation& a : associations) {
      const LinearizedPoint* la = linearized(a.a);
      const LinearizedPoint* lb = linearized(a.b);
      if (la == nullptr || lb == nullptr) continue;
      const double pair_sigma = a.sigma_m * inflation(pairs_in_frame, a.a);
      AddPointPair(la,
                   lb,
                   observations_[a.a].keyframe,
                   observations_[a.b].keyframe,
                   a.normal,
                   pair_sigma,
                   loss,
                   problem);
    }
    for (size_t i = 0; i < floor.size(); ++i) {
      if (!floor[i]) continue;
      const LinearizedPoint* p = linearized(static_cast<int>(i));
      if (p == nullptr) continue;
      // The pixel's noise in height (growing with range, like a wall
      // point's) beside the floor's own unevenness, floor_sigma_m.
      const double sigma =
          std::sqrt(options_.floor_sigma_m * options_.floor_sigma_m +
                    observations_[i].height_variance) *
          inflation(floor_hits_in_frame, static_cast<int>(i));
      problem->AddResidualBlock(
          FloorHitResidual::Create(p, sigma), loss, laser, mount, ground);
    }
  }

  // Each floor feature's two sightings must be one point on the floor:
  // point-to-point in world (two point-to-line residuals, x and y), for
  // the pairs whose keyframes are all below `end`. The floor point moves
  // with the mount and the ground bias, so they are differentiated like a
  // stripe point's (LinearizedPoint); `frame_counts_once` counts a pair's
  // features as one (they share its ground0 readings).
  void AddFloorFeatureResiduals(int end,
                                ceres::LossFunction* loss,
                                ceres::Problem* problem,
                                bool frame_counts_once) {
    if (floor_features_.empty()) return;
    StripeCalibrationState around;
    around.laser_delta = variables_.laser;
    around.mount = variables_.mount;
    around.ground_bias = variables_.ground;
    floor_linearized_.resize(floor_features_.size());
    for (size_t i = 0; i < floor_features_.size(); ++i) {
      const FloorFeature& feature = floor_features_[i];
      LinearizedPointPair& linearized = floor_linearized_[i];
      linearized.a = LinearizePoint(geometry_, feature.a, around);
      linearized.b = LinearizePoint(geometry_, feature.b, around);
      if (!linearized.a.valid || !linearized.b.valid) continue;
      const int keyframe_a = feature.a.keyframe;
      const int keyframe_b = feature.b.keyframe;
      if (std::max(keyframe_a, keyframe_b) >= end) continue;
      const double sigma =
          feature.sigma_m *
          (frame_counts_once
               ? std::sqrt(static_cast<double>(feature.in_frame_pair))
               : 1.0);
      AddPointToPoint(linearized, keyframe_a, keyframe_b, sigma, loss, problem);
    }
  }

  // Two sightings of one point must coincide: point-to-line along x and
  // along y.
  void AddPointToPoint(const LinearizedPointPair& pair,
                       int keyframe_a,
                       int keyframe_b,
                       double sigma,
                       ceres::LossFunction* loss,
                       ceres::Problem* problem) {
    for (const Eigen::Vector2d& normal :
         {Eigen::Vector2d(1, 0), Eigen::Vector2d(0, 1)}) {
      AddPointPair(&pair.a,
                   &pair.b,
                   keyframe_a,
                   keyframe_b,
                   normal,
                   sigma,
                   loss,
                   problem);
    }
  }

  // One point-to-line residual between linearized points a and b of
  // keyframes keyframe_a and keyframe_b (one pose block when they are the
  // same keyframe: Ceres forbids passing a block twice).
  void AddPointPair(const LinearizedPoint* a,
                    const LinearizedPoint* b,
                    int keyframe_a,
                    int keyframe_b,
                    const Eigen::Vector2d& normal,
                    double sigma,
                    ceres::LossFunction* loss,
                    ceres::Problem* problem) {
    double* pose_a = variables_.poses[keyframe_a].data();
    double* laser = variables_.laser.data();
    double* mount = variables_.mount.data();
    double* ground = variables_.ground.data();
    double* odometry = variables_.odometry.data();
    if (keyframe_a == keyframe_b) {
      problem->AddResidualBlock(
          SameKeyframePointToLineResidual::Create(a, b, normal, sigma),
          loss,
          pose_a,
          laser,
          mount,
          ground,
          odometry);
    } else {
      problem->AddResidualBlock(
          PointToLineResidual::Create(a, b, normal, sigma),
          loss,
          pose_a,
          variables_.poses[keyframe_b].data(),
          laser,
          mount,
          ground,
          odometry);
    }
  }

  // The Gaussian prior of every calibration and odometry block: its mean,
  // its per-coordinate sigmas from the options, and how many leading
  // coordinates BoundToPriors bounds (not the mount translation).
  struct PriorBlock {
    double* block;
    const double* mean;
    std::vector<double> sigmas;
    int bounded;
  };

  std::vector<double> OdometryPriorSigmas() const {
    return {options_.prior_odometry_scale,
            options_.prior_heading_drift_rad_per_m,
            options_.prior_yaw_gain,
            options_.prior_lateral_drift_m_per_m};
  }

  std::vector<PriorBlock> PriorBlocks() {
    const StripeSmoothingOptions& o = options_;
    return {
        {variables_.laser.data(),
         prior_.laser.data(),
         {o.prior_plane_tilt_rad,
          o.prior_plane_tilt_rad,
          o.prior_plane_offset_m},
         3},
        {variables_.mount.data(),
         prior_.mount.data(),
         {o.prior_mount_rotation_rad,
          o.prior_mount_rotation_rad,
          o.prior_mount_rotation_rad,
          o.prior_mount_translation_m,
          o.prior_mount_translation_m,
          o.prior_mount_translation_m},
         3},
        {variables_.ground.data(),
         prior_.ground.data(),
         {o.prior_ground_height_m,
          o.prior_ground_angle_rad,
          o.prior_ground_angle_rad},
         3},
        {variables_.odometry.data(),
         kNominalOdometry,
         OdometryPriorSigmas(),
         kOdometrySize},
    };
  }

  void AddPriors(ceres::Problem* problem) {
    for (const PriorBlock& prior : PriorBlocks()) {
      const int n = static_cast<int>(prior.sigmas.size());
      Eigen::MatrixXd a = Eigen::MatrixXd::Zero(n, n);
      Eigen::VectorXd b(n);
      for (int i = 0; i < n; ++i) {
        a(i, i) = 1.0 / prior.sigmas[i];
        b(i) = prior.mean[i];
      }
      problem->AddResidualBlock(
          new ceres::NormalPrior(a, b), nullptr, prior.block);
    }
  }

  // Standard deviations of the calibration from the final problem (the
  // inverse Hessian at the optimum); a parameter is constrained by the data
  // when its posterior sigma is well below its prior sigma.
  void ComputeCovariance() {
    if (!Refining()) return;
    std::vector<bool> floor;
    const std::vector<PointAssociation> associations =
        AssociateAtCurrentEstimate(options_.association_radius_end_m, &floor);

    // The whole problem of the last round, poses and odometry block free
    // (the first pose holds the gauge): the run's scale is shared by the
    // plane offset, the body height, the mount's nod and the odometry
    // scale, and a camera yaw on the head looks like the walk's sideways
    // slip. With poses and odometry held, and every point counted as
    // independent, the reported sigmas were 4-25 times smaller than the
    // errors (median over 48 simulated runs, docs/results.md).
    RoundProblem round(options_.robust_scale);
    BuildRound(
        associations, floor, RoundScope(), /*frame_counts_once=*/true, &round);
    ceres::Problem& problem = round.problem;
    double* laser = variables_.laser.data();
    double* mount = variables_.mount.data();
    double* ground = variables_.ground.data();
    double* odometry = variables_.odometry.data();
    ceres::Covariance::Options covariance_options;
    // SPARSE_QR, not DENSE_SVD: Debian's libceres instantiates Eigen's
    // BDCSVD with other alignment settings than ours, which ASan reports as
    // a bad free. The priors keep the Jacobian full rank.
    covariance_options.algorithm_type = ceres::SPARSE_QR;
    ceres::Covariance covariance(covariance_options);
    // Every block pair, so the correlations between blocks are known too:
    // the body pitch bias and the camera's nod turn the camera alike at
    // the head's centre pan, and only the pan sweep tells them apart.
    const std::array<const double*, 4> block = {laser, mount, ground, odometry};
    const std::array<int, 4> size = {
        kLaserDeltaSize, kMountSize, kGroundBiasSize, kOdometrySize};
    std::vector<std::pair<const double*, const double*>> blocks;
    for (size_t i = 0; i < block.size(); ++i) {
      for (size_t j = i; j < block.size(); ++j) {
        blocks.emplace_back(block[i], block[j]);
      }
    }
    if (!covariance.Compute(blocks, &problem)) return;
    Eigen::Matrix<double, kCalibrationSize, kCalibrationSize> full;
    for (size_t i = 0, row = 0; i < block.size(); row += size[i], ++i) {
      for (size_t j = i, col = row; j < block.size(); col += size[j], ++j) {
        Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>
            c(size[i], size[j]);
        covariance.GetCovarianceBlock(block[i], block[j], c.data());
        full.block(row, col, size[i], size[j]) = c;
        full.block(col, row, size[j], size[i]) = c.transpose();
      }
    }
    const Eigen::Matrix<double, kCalibrationSize, 1> sigma =
        full.diagonal().cwiseMax(0).cwiseSqrt();
    laser_std_ = sigma.segment<kLaserDeltaSize>(0);
    mount_std_ = sigma.segment<kMountSize>(kLaserDeltaSize);
    ground_std_ = sigma.segment<kGroundBiasSize>(kLaserDeltaSize + kMountSize);
    odometry_std_ = sigma.tail<kOdometrySize>();
    strongly_correlated_ = StrongCorrelations(full);
  }

  CalibrationValues ValuesOf(const Variables& v) const {
    CalibrationValues values;
    values.laser_frame = run_.laser.frame;
    values.laser_plane = geometry_.laser.Apply(v.laser.data());
    values.camera_mount_rpy =
        Eigen::Vector3d(v.mount[0], v.mount[1], v.mount[2]);
    values.camera_mount_xyz =
        Eigen::Vector3d(v.mount[3], v.mount[4], v.mount[5]);
    values.ground_bias = Eigen::Vector3d(v.ground[0], v.ground[1], v.ground[2]);
    values.camera = run_.camera.camera;
    return values;
  }

  std::string CalibrationYaml(std::vector<std::string>* constrained) const {
    CalibrationFile file;
    file.values = ValuesOf(variables_);
    Variables prior_variables;
    prior_variables.laser = prior_.laser;
    prior_variables.mount = prior_.mount;
    prior_variables.ground = prior_.ground;
    file.prior = ValuesOf(prior_variables);
    const StripeSmoothingOptions& o = options_;
    file.prior->laser_plane_std = Eigen::Vector3d(
        o.prior_plane_tilt_rad, o.prior_plane_tilt_rad, o.prior_plane_offset_m);
    file.prior->camera_mount_std_rpy =
        Eigen::Vector3d::Constant(o.prior_mount_rotation_rad);
    file.prior->camera_mount_std_xyz =
        Eigen::Vector3d::Constant(o.prior_mount_translation_m);
    file.prior->ground_bias_std = Eigen::Vector3d(o.prior_ground_height_m,
                                                  o.prior_ground_angle_rad,
                                                  o.prior_ground_angle_rad);
    if (laser_std_) {
      file.values.laser_plane_std = laser_std_;
      file.values.camera_mount_std_rpy = mount_std_->head<3>();
      file.values.camera_mount_std_xyz = mount_std_->tail<3>();
      file.values.ground_bias_std = ground_std_;
      if (ConstrainedByData((*laser_std_)(0), o.prior_plane_tilt_rad) ||
          ConstrainedByData((*laser_std_)(1), o.prior_plane_tilt_rad) ||
          ConstrainedByData((*laser_std_)(2), o.prior_plane_offset_m)) {
        constrained->push_back("laser_plane");
      }
      if (ConstrainedByData(mount_std_->head<3>().maxCoeff(),
                            o.prior_mount_rotation_rad) ||
          ConstrainedByData(mount_std_->head<3>().minCoeff(),
                            o.prior_mount_rotation_rad)) {
        constrained->push_back("camera_mount");
      }
      const char* ground_names[3] = {"ground_bias.body_height",
                                     "ground_bias.body_pitch",
                                     "ground_bias.body_roll"};
      const double ground_priors[3] = {o.prior_ground_height_m,
                                       o.prior_ground_angle_rad,
                                       o.prior_ground_angle_rad};
      for (int i = 0; i < 3; ++i) {
        if (ConstrainedByData((*ground_std_)(i), ground_priors[i])) {
          constrained->push_back(ground_names[i]);
        }
      }
    }
    file.constrained_by_data = *constrained;
    return FormatCalibrationFile(file);
  }

  SE2d FramePose(const std::vector<std::array<double, 3>>& poses,
                 int f,
                 const double* odometry) const {
    return PoseOf(poses[frames_[f].keyframe]) *
           CorrectedAnchorFromFrame(anchor_from_frame_[f], odometry);
  }

  // The odometry block as report.json shows it.
  static nlohmann::json OdometryReport(
      const std::array<double, kOdometrySize>& odometry) {
    nlohmann::json report;
    for (int i = 0; i < kOdometrySize; ++i) {
      report[kOdometryNames[i]] = odometry[i];
    }
    return report;
  }

  SmoothingResult MakeResult() const {
    SmoothingResult result;
    result.input = run_.path;
    for (size_t f = 0; f < frames_.size(); ++f) {
      const int frame = static_cast<int>(f);
      result.trajectory.push_back(
          {frames_[f].timestamp_ns,
           FramePose(variables_.poses, frame, variables_.odometry.data())});
      result.initial_trajectory.push_back(
          {frames_[f].timestamp_ns,
           FramePose(initial_poses_, frame, kNominalOdometry)});
    }
    // Map scans from every detection, re-projected with the final
    // calibration.
    for (size_t f = 0; f < frames_.size(); ++f) {
      MapScan scan;
      scan.timestamp_ns = frames_[f].timestamp_ns;
      scan.world_from_base = result.trajectory[f].world_from_base;
      const Rigid3d base_from_camera = BaseFromCamera(geometry_.chain,
                                                      frames_[f].joints.data(),
                                                      frames_[f].ground,
                                                      variables_.mount.data(),
                                                      variables_.ground.data());
      scan.sensor_in_base = base_from_camera.translation.head<2>();
      for (int o : frames_[f].observations) {
        Eigen::Vector3d p;
        if (!PointInBase(observations_[o], &p)) continue;
        scan.points_in_base.push_back(p.cast<float>());
        AddStripePoint(p, StripeMapPointOptions(), &scan);
      }
      result.scans.push_back(std::move(scan));
    }
    // The keyframe graph.
    for (size_t k = 0; k < keyframes_.size(); ++k) {
      result.graph.vertices[static_cast<int>(k)] = PoseOf(variables_.poses[k]);
    }
    for (size_t k = 0; k + 1 < keyframes_.size(); ++k) {
      PoseGraphEdge edge;
      edge.from = static_cast<int>(k);
      edge.to = static_cast<int>(k + 1);
      const SE2d& m = odometry_steps_[k].mean;
      edge.measurement = SE2d(
          m.x * variables_.odometry[0], m.y * variables_.odometry[0], m.theta);
      edge.information =
          (odometry_steps_[k].covariance + 1e-8 * Eigen::Matrix3d::Identity())
              .inverse();
      result.graph.edges.push_back(edge);
    }
    result.graph.edges.insert(
        result.graph.edges.end(), loop_closures_.begin(), loop_closures_.end());
    std::vector<std::string> constrained;
    result.calibration_yaml = CalibrationYaml(&constrained);

    nlohmann::json& report = result.report;
    report["input"] = run_.path;
    report["kind"] = "recorded-run";
    report["counts"] = {{"frames", run_.frames.size()},
                        {"bad_frames", bad_frames_},
                        {"scans", frames_.size()},
                        {"keyframes", keyframes_.size()},
                        {"submaps", submaps_.size()},
                        {"stripe_points", detected_points_},
                        {"floor_hits", last_floor_hits_}};
    report["bad_frame_reasons"] = bad_frame_reasons_;
    report["constraints"] = {
        {"odometry", keyframes_.empty() ? 0 : keyframes_.size() - 1},
        {"scan_match", last_associations_},
        {"loop_closure", loop_closures_.size()},
        {"rejected_loop_closure", 0}};
    report["solver"] = {{"initial_cost", first_cost_},
                        {"final_cost", final_cost_},
                        {"iterations", iterations_},
                        {"termination", termination_},
                        {"last_round", last_summary_}};
    report["calibration"] = {
        {"mode", Refining() ? "refine" : "fixed"},
        {"range_model", options_.range_model},
        {"constrained_by_data", constrained},
        {"trajectory_from",
         options_.joint_trajectory || options_.em_iterations == 0
             ? (options_.em_iterations == 0 ? "submap SLAM" : "joint rounds")
             : "submap SLAM at the refined calibration"}};
    report["calibration"].update(OdometryReport(joint_odometry_));
    if (odometry_std_) {
      // Where the walls do not constrain the odometry scale (a straight
      // corridor), the walk's length is only as good as the motion model.
      const std::vector<double> prior = OdometryPriorSigmas();
      std::array<double, kOdometrySize> sigma;
      nlohmann::json by_data = nlohmann::json::array();
      for (int i = 0; i < kOdometrySize; ++i) {
        // Six significant digits: the sparse QR's last digits vary from run
        // to run (as in calibration.yaml, which keeps twelve).
        sigma[i] = RoundToSignificant((*odometry_std_)(i), 6);
        if (ConstrainedByData(sigma[i], prior[i])) {
          by_data.push_back(kOdometryNames[i]);
        }
      }
      report["calibration"]["odometry_std"] = OdometryReport(sigma);
      report["calibration"]["odometry_constrained_by_data"] = by_data;
      report["calibration"]["strongly_correlated"] = strongly_correlated_;
    }
    report["submap_slam"] = slam_report_;
    report["floor_features"] = {
        {"frame_pairs", floor_feature_pairs_},
        {"features", static_cast<int>(floor_features_.size())}};
    report["wall_features"] = {
        {"frame_pairs", wall_feature_pairs_},
        {"features", static_cast<int>(wall_features_.size())}};
    report["floor_search"] = {{"candidates", floor_search_candidates_},
                              {"inliers", floor_search_inliers_},
                              {"rounds", floor_search_rounds_}};
    report["joint_smoothing_seconds"] = joint_smoothing_;
    report["ground_smoothing_seconds"] = ground_smoothing_;
    report["incremental_pass"] = incremental_pass_;
    report["incremental_aligned_stretches"] = aligned_stretches_;
    if (incremental_pass_) {
      report["incremental_odometry"] = OdometryReport(pass_odometry_);
    }
    report["scale_fixed_by"] = Refining() && last_floor_hits_ > 0
                                   ? "floor hits"
                                   : "motion model prior";
    for (const auto& [stage, seconds] : stage_seconds_) {
      report["seconds"][stage] = seconds;
    }
    struct rusage usage;
    getrusage(RUSAGE_SELF, &usage);
    report["peak_memory_mb"] = usage.ru_maxrss / 1024.0;
    return result;
  }

  StripeSmoothingOptions options_;
  // The wall tracker's and every round's placing of its features.
  WallFeatureOptions wall_options_;
  RecordedRun run_;
  StripeGeometry geometry_;
  std::optional<CalibrationFile> prior_file_;
  Variables prior_;
  std::unique_ptr<MotionModel> motion_;

  std::vector<FrameRecord> frames_;
  std::vector<StripeObservation> observations_;
  std::vector<bool> in_problem_;
  std::vector<bool> floor_;         // floor hits (free space, metric anchor)
  bool floor_plane_found_ = false;  // the floor-hit search fitted a plane
  bool incremental_pass_ = false;   // IncrementalPass ran
  int aligned_stretches_ = 0;       // stretches AlignNewStretch moved
  std::vector<LinearizedPoint> linearized_;  // per observation, one round
  // The odometry block at the end of the incremental pass (reported).
  std::array<double, kOdometrySize> pass_odometry_{1.0, 0.0, 0.0, 0.0};
  // The odometry block the joint rounds estimated (reported).
  std::array<double, kOdometrySize> joint_odometry_{1.0, 0.0, 0.0, 0.0};
  int floor_search_candidates_ = 0, floor_search_inliers_ = 0;
  // Floor features (TrackFloor), frame pair by frame pair.
  struct FloorFeature {
    StripeObservation a, b;  // its sightings in the two frames
    double sigma_m = 0;      // on the floor
    // Features of its frame pair: they share the frames' ground0 readings.
    int in_frame_pair = 1;
  };
  std::vector<FloorFeature> floor_features_;
  std::vector<LinearizedPointPair> floor_linearized_;  // per feature, a round
  int floor_feature_pairs_ = 0;
  // Wall features (TrackWall), frame pair by frame pair: the sightings as
  // rays and image columns; their points are placed each round.
  struct WallFeature {
    int frame_a = 0, frame_b = 0;
    Eigen::Vector3d ray_a = Eigen::Vector3d::UnitZ();
    Eigen::Vector3d ray_b = Eigen::Vector3d::UnitZ();
    double column_a = 0, column_b = 0;
    int in_frame_pair = 1;  // they share the frames' joint readings
  };
  std::vector<WallFeature> wall_features_;
  // One round's placement of them (the residuals point into these).
  std::vector<std::pair<StripeObservation, StripeObservation>>
      wall_observations_;
  std::vector<LinearizedPointPair> wall_linearized_;
  int wall_feature_pairs_ = 0;
  int floor_search_rounds_ = 0;
  nlohmann::json slam_report_;
  std::vector<FrameGroup> submaps_;    // stage 1
  std::vector<FrameGroup> keyframes_;  // the joint rounds' poses
  std::vector<SE2d> submap_from_frame_, anchor_from_frame_;  // per frame
  std::vector<RelativeMotion> submap_steps_, odometry_steps_;
  Variables variables_;
  std::vector<std::array<double, 3>> initial_poses_, initial_submap_poses_;
  std::vector<PoseGraphEdge> loop_closures_;  // from stage 1, keyframes
  std::optional<Eigen::Vector3d> laser_std_, ground_std_;
  std::optional<Eigen::Matrix<double, 6, 1>> mount_std_;
  std::optional<Eigen::Matrix<double, kOdometrySize, 1>> odometry_std_;
  nlohmann::json strongly_correlated_ = nlohmann::json::array();

  int bad_frames_ = 0;
  std::vector<std::string> bad_frame_reasons_;
  size_t detected_points_ = 0;
  size_t last_associations_ = 0;
  size_t last_floor_hits_ = 0;
  int iterations_ = 0;
  double first_cost_ = -1, final_cost_ = 0;
  std::string termination_, last_summary_;
  std::map<std::string, double> stage_seconds_;
  std::map<std::string, double> joint_smoothing_;   // half window per joint
  std::map<std::string, double> ground_smoothing_;  // per ground0 column
};

}  // namespace

SmoothingResult SmoothRecordedRun(const std::string& run_folder,
                                  const StripeSmoothingOptions& options) {
  StripeSmoother smoother(run_folder, options);
  return smoother.Run();
}

}  // namespace stripeslam
