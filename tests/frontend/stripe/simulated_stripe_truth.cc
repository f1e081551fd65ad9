#include "tests/frontend/stripe/simulated_stripe_truth.h"

#include "frontend/io/calibration_file.h"

#include <opencv2/imgcodecs.hpp>

#include <cmath>
#include <stdexcept>

namespace stripeslam::testing {
namespace {

// f(v) = plane distance - surface distance along the ray of (u, v).
double RayGap(const World& world,
              const PinholeCamera& camera,
              const LaserPlaned& plane,
              const Rigid3d& world_from_cam,
              double u,
              double v,
              RayHit* hit) {
  const auto ray = camera.PixelRay(Eigen::Vector2d(u, v));
  if (!ray) return NAN;
  const double t_plane = -plane.d / plane.normal.dot(*ray);
  *hit =
      world.RayCast(world_from_cam.translation, world_from_cam.rotation * *ray);
  if (!(t_plane > 0) || !std::isfinite(hit->t)) return NAN;
  return t_plane - hit->t;
}

// The renderer's lighting test (simulation/renderer.cc): the emitter at
// the foot of the plane's normal from the optical centre, its fan along
// the optical axis within the plane.
bool Lit(const World& world,
         const LaserPlaned& plane_in_cam,
         const Rigid3d& world_from_cam,
         double fan_half_angle_radians,
         const RayHit& hit) {
  const Eigen::Vector3d emitter_in_world =
      world_from_cam * Eigen::Vector3d(-plane_in_cam.d * plane_in_cam.normal);
  const Eigen::Vector3d forward_in_cam =
      Eigen::Vector3d::UnitZ() - plane_in_cam.normal * plane_in_cam.normal.z();
  const Eigen::Vector3d fan_forward =
      (world_from_cam.rotation * forward_in_cam).normalized();
  const Eigen::Vector3d direction =
      (hit.point_in_world - emitter_in_world).normalized();
  return direction.dot(fan_forward) > std::cos(fan_half_angle_radians) &&
         -direction.dot(hit.normal_in_world) > 0 &&
         !world.Occluded(emitter_in_world, hit.point_in_world);
}

}  // namespace

void StripeScore::Add(const StripeScore& other) {
  visible += other.visible;
  found += other.found;
  false_detections += other.false_detections;
  ranged += other.ranged;
  row_squares += other.row_squares;
  row_sum += other.row_sum;
  range_squares += other.range_squares;
}

SimulatedStripeFrames MakeSimulatedStripeFrames(
    const SimulationOptions& options, const std::string& dir) {
  SimulatedStripeFrames frames;
  frames.options = options;
  SimulateRun(options, dir, &frames.truth);
  frames.run = ReadRecordedRun(dir);
  const CalibrationFile calibration = ReadCalibrationFile(TruthFilePath(dir));
  frames.true_model =
      MakeRangeModel("triangulation", frames.run, &calibration.values);
  const Scene scene = RunScene(options);
  const World& world = scene.world;
  const PinholeCamera& camera = frames.truth.calibration.camera;
  const LaserPlaned& plane = frames.truth.calibration.laser_plane;
  const double fan = options.render.laser_fan_half_angle_radians;
  for (size_t frame = 0; frame < frames.run.frames.size(); ++frame) {
    std::string why;
    auto image = LoadFrameImage(frames.run, frame, &why);
    if (!image) throw std::runtime_error(why);
    frames.images.push_back(*image);
    const Rigid3d& world_from_cam = frames.truth.world_from_camera[frame];
    const SE2d base_from_world = frames.truth.world_from_base[frame].inverse();
    std::vector<double> rows(camera.width, NAN);
    std::vector<TrueStripeColumn> columns(camera.width);
    for (int u = 0; u < camera.width; ++u) {
      RayHit hit;
      double previous =
          RayGap(world, camera, plane, world_from_cam, u, 0, &hit);
      for (int v = 1; v < camera.height; ++v) {
        const double gap =
            RayGap(world, camera, plane, world_from_cam, u, v, &hit);
        if (std::isfinite(previous) && std::isfinite(gap) &&
            (previous < 0) != (gap < 0)) {
          double low = v - 1, high = v, low_gap = previous;
          for (int i = 0; i < 40; ++i) {
            const double middle = 0.5 * (low + high);
            const double g =
                RayGap(world, camera, plane, world_from_cam, u, middle, &hit);
            if ((g < 0) == (low_gap < 0)) {
              low = middle;
              low_gap = g;
            } else {
              high = middle;
            }
          }
          const double row = 0.5 * (low + high);
          RayGap(world, camera, plane, world_from_cam, u, row, &hit);
          // A real crossing (not a jump at an occluding edge), lit.
          if (std::abs(low_gap) < 1e-3 && hit.surface != RayHit::kNothing &&
              Lit(world, plane, world_from_cam, fan, hit)) {
            rows[u] = row;
            TrueStripeColumn& column = columns[u];
            column.row = row;
            column.xy_in_base =
                base_from_world *
                Eigen::Vector2d(hit.point_in_world.x(), hit.point_in_world.y());
            column.near_depth_edge = false;
            column.on_floor = hit.surface == RayHit::kFloor;
            for (int dv = -3; dv <= 3; ++dv) {
              RayHit other;
              RayGap(world, camera, plane, world_from_cam, u, row + dv, &other);
              if (other.surface != hit.surface) column.near_depth_edge = true;
            }
            for (int du : {-1, 1}) {
              RayHit other;
              RayGap(world, camera, plane, world_from_cam, u + du, row, &other);
              if (other.surface != hit.surface) column.near_depth_edge = true;
            }
          }
        }
        previous = gap;
      }
    }
    frames.true_rows.push_back(std::move(rows));
    frames.true_columns.push_back(std::move(columns));
  }
  return frames;
}

StripeScore ScoreFrame(const SimulatedStripeFrames& frames,
                       size_t frame,
                       const std::vector<StripeDetection>& detections,
                       bool skip_near_edges) {
  StripeScore score;
  const std::vector<double>& rows = frames.true_rows[frame];
  const std::vector<TrueStripeColumn>& columns = frames.true_columns[frame];
  const auto skipped = [&](int u) {
    return skip_near_edges && !std::isnan(rows[u]) &&
           columns[u].near_depth_edge;
  };
  for (size_t u = 0; u < rows.size(); ++u) {
    score.visible += !std::isnan(rows[u]) && !skipped(u);
  }
  BodyAttitude<double> reported = frames.truth.body[frame];
  const Eigen::Vector3d& bias = frames.truth.calibration.ground_bias;
  reported.height += bias(0);
  reported.pitch += bias(1);
  reported.roll += bias(2);
  for (const StripeDetection& d : detections) {
    if (d.column < 0 || d.column >= static_cast<int>(rows.size())) continue;
    if (skipped(d.column)) continue;
    const double row = rows[d.column];
    if (std::isnan(row) || std::abs(d.v - row) > 1.0) {
      ++score.false_detections;
      continue;
    }
    ++score.found;
    score.row_squares += (d.v - row) * (d.v - row);
    score.row_sum += d.v - row;
    const Eigen::Vector2d& true_xy = columns[d.column].xy_in_base;
    if (true_xy.norm() < 0.25 || true_xy.norm() > 0.9) continue;
    RangeMeasurement m;
    if (!frames.true_model->Measure(frames.truth.joints[frame],
                                    reported,
                                    Eigen::Vector2d(d.u, d.v),
                                    &m)) {
      continue;
    }
    ++score.ranged;
    score.range_squares += (m.xy_in_base - true_xy).squaredNorm();
  }
  return score;
}

}  // namespace stripeslam::testing
