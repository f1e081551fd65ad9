#include "simulation/robot_model.h"

#include <algorithm>
#include <cmath>

namespace stripeslam {

RunConfig Ers7RunConfig(const std::string& run_name) {
  RunConfig config;
  config.name = run_name;
  config.robot = "ers7-simulated";
  config.body = {0.18, 0.0, 0.0};
  std::vector<ChainLink> links(4);
  links[0] = {"head_tilt", true, {0.067, 0, 0.110}, {0, 0, 0}, {0, 1, 0}};
  links[1] = {"head_pan", true, {0, 0, 0}, {0, 0, 0}, {0, 0, 1}};
  links[2] = {"head_nod", true, {0, 0, 0.080}, {0, 0, 0}, {0, 1, 0}};
  links[3] = {"cam0",
              false,
              {0.081, 0, -0.015},
              {-1.5707963, 0, -1.5707963},
              {0, 0, 1}};
  config.chain = KinematicChain(links);
  return config;
}

PinholeCamera Ers7Camera() {
  PinholeCamera c;
  c.width = 208;
  c.height = 160;
  c.fx = 198.807;
  c.fy = 200.333;
  c.cx = 102.689;
  c.cy = 85.0399;
  c.k1 = -0.147005;
  c.k2 = 0.38485;
  c.p1 = -0.00347777;
  c.p2 = 0.00012873;
  return c;
}

LaserPlaned NominalLaserPlane() {
  LaserPlaned plane;
  plane.normal = Eigen::Vector3d(0.0, -0.9976, 0.0698).normalized();
  plane.d = 0.035;
  return plane;
}

std::vector<double> HeadJointsAt(const HeadMotionOptions& o, double t) {
  const double pan =
      o.pan_amplitude_radians * std::sin(2 * kPi * t / o.pan_period_seconds);
  const double tilt =
      o.tilt_center_radians +
      o.tilt_amplitude_radians * std::sin(2 * kPi * t / o.tilt_period_seconds);
  return {tilt, pan, o.nod_radians};
}

BodyAttitude<double> BodyAttitudeAt(const GaitOptions& o,
                                    double t,
                                    double walking) {
  const double phase = 2 * kPi * o.frequency_hz * t;
  BodyAttitude<double> a;
  // Trot: pitch and bob twice per stride, roll once.
  a.height = o.body_height_meters +
             walking * o.bob_amplitude_meters * std::sin(2 * phase + 0.4);
  a.pitch = walking * o.pitch_amplitude_radians * std::sin(2 * phase);
  a.roll = walking * o.roll_amplitude_radians * std::sin(phase + 1.1);
  return a;
}

MotionTruth DrawMotionTruth(const MotionTruthOptions& o, Rng* rng) {
  MotionTruth t;
  t.speed_scale = o.speed_scale * (1 + rng->Gaussian(o.speed_scale_std));
  t.yaw_drift_per_meter =
      o.yaw_drift_per_meter + rng->Gaussian(o.yaw_drift_std);
  t.lateral_drift_per_meter =
      o.lateral_drift_per_meter + rng->Gaussian(o.lateral_drift_std);
  t.turn_gain = o.turn_gain * (1 + rng->Gaussian(o.turn_gain_std));
  return t;
}

Eigen::Vector3d TrueMotion::PoseAt(int64_t t_ns) const {
  if (poses.empty()) return Eigen::Vector3d::Zero();
  if (t_ns <= start_ns) return poses.front();
  const int64_t offset = t_ns - start_ns;
  const size_t index = static_cast<size_t>(offset / step_ns);
  if (index + 1 >= poses.size()) return poses.back();
  const double f =
      static_cast<double>(offset - static_cast<int64_t>(index) * step_ns) /
      static_cast<double>(step_ns);
  return poses[index] + f * (poses[index + 1] - poses[index]);
}

SE2d TrueMotion::WorldFromBase(int64_t t_ns) const {
  const Eigen::Vector3d p = PoseAt(t_ns);
  return SE2d(p.x(), p.y(), p.z());
}

double TrueMotion::WalkingAt(int64_t t_ns) const {
  if (route_done_ns < 0 || t_ns <= route_done_ns) return 1.0;
  return std::max(0.0, 1.0 - (t_ns - route_done_ns) * 1e-9 / 0.5);
}

namespace {

// The route as one polyline with arc lengths; closed routes are unrolled
// for enough laps.
struct Path {
  std::vector<Eigen::Vector2d> points;
  std::vector<double> arc;  // arc length at each point
  double goal = 0;          // arc length where the drive ends

  Eigen::Vector2d At(double s) const {
    s = std::clamp(s, 0.0, arc.back());
    const size_t i = static_cast<size_t>(
        std::upper_bound(arc.begin(), arc.end(), s) - arc.begin());
    if (i >= arc.size()) return points.back();
    const size_t k = i - 1;
    const double f = (s - arc[k]) / std::max(1e-12, arc[k + 1] - arc[k]);
    return points[k] + f * (points[k + 1] - points[k]);
  }

  // The arc length of the closest point within [s_low, s_high].
  double Project(const Eigen::Vector2d& p, double s_low, double s_high) const {
    double best_s = s_low, best_d = std::numeric_limits<double>::infinity();
    for (size_t k = 0; k + 1 < points.size(); ++k) {
      if (arc[k + 1] < s_low || arc[k] > s_high) continue;
      const Eigen::Vector2d e = points[k + 1] - points[k];
      const double length2 = std::max(1e-12, e.squaredNorm());
      double f = std::clamp((p - points[k]).dot(e) / length2, 0.0, 1.0);
      double s = arc[k] + f * (arc[k + 1] - arc[k]);
      s = std::clamp(s, s_low, s_high);
      const double d = (At(s) - p).squaredNorm();
      if (d < best_d) {
        best_d = d;
        best_s = s;
      }
    }
    return best_s;
  }
};

Path MakePath(const Scene& scene) {
  Path path;
  const auto& w = scene.route;
  if (!scene.route_closed) {
    path.points = w;
  } else {
    const int repeats = static_cast<int>(std::ceil(scene.laps)) + 1;
    for (int r = 0; r < repeats; ++r) {
      path.points.insert(path.points.end(), w.begin(), w.end());
    }
    path.points.push_back(w.front());
  }
  path.arc.push_back(0);
  for (size_t i = 1; i < path.points.size(); ++i) {
    path.arc.push_back(path.arc.back() +
                       (path.points[i] - path.points[i - 1]).norm());
  }
  if (scene.route_closed) {
    double perimeter = 0;
    for (size_t i = 0; i < w.size(); ++i) {
      perimeter += (w[(i + 1) % w.size()] - w[i]).norm();
    }
    path.goal = scene.laps * perimeter;
  } else {
    path.goal = path.arc.back();
  }
  return path;
}

}  // namespace

TrueMotion SimulateMotion(const Scene& scene,
                          const MotionTruthOptions& o,
                          const MotionTruth& truth,
                          uint64_t seed,
                          int64_t start_ns,
                          int64_t duration_ns) {
  TrueMotion motion;
  motion.start_ns = start_ns;
  const Path path = MakePath(scene);
  Rng rng(HashCombine(seed, 0x30710));
  const SE2d start = scene.StartPose();
  Eigen::Vector3d pose(start.x, start.y, start.theta);
  motion.poses.push_back(pose);
  const double dt = motion.step_ns * 1e-9;
  const int64_t command_period_ns =
      static_cast<int64_t>(std::llround(1e9 / o.command_rate_hz));
  const int64_t noise_period_ns =
      static_cast<int64_t>(std::llround(o.noise_interval_seconds * 1e9));
  const double nominal_speed = o.commanded_speed * o.speed_scale;
  // Velocity pushes, held for one noise interval, sized so that the
  // displacement scatter grows with the square root of the distance.
  const double segment_length = nominal_speed * o.noise_interval_seconds;
  const double push_scale =
      std::sqrt(segment_length) / o.noise_interval_seconds;
  double progress = 0;
  Eigen::Vector2d command(0, 0);
  Eigen::Vector3d push(0, 0, 0);  // along, lateral, yaw rate
  const int64_t max_ns =
      duration_ns > 0 ? duration_ns : int64_t{7200} * 1000000000;
  bool done = false;
  for (int64_t t = 0; t < max_ns; t += motion.step_ns) {
    if (t % command_period_ns == 0) {
      // Controller tick: pure pursuit on the true pose.
      const Eigen::Vector2d position = pose.head<2>();
      progress = path.Project(position, progress - 0.1, progress + 0.6);
      if (!done && progress >= path.goal - 0.03) {
        done = true;
        motion.route_done_ns = start_ns + t;
      }
      if (done) {
        command.setZero();
        if (duration_ns <= 0) break;
      } else {
        const Eigen::Vector2d target =
            path.At(std::min(progress + o.lookahead_meters, path.goal + 0.3));
        const Eigen::Vector2d delta = target - position;
        const double alpha =
            NormalizeAngle(std::atan2(delta.y(), delta.x()) - pose.z());
        const double distance = std::max(0.05, delta.norm());
        const double curvature = 2 * std::sin(alpha) / distance;
        command.x() = o.commanded_speed;
        command.y() = std::clamp(curvature * nominal_speed,
                                 -o.max_command_omega,
                                 o.max_command_omega);
      }
      motion.command_ns.push_back(start_ns + t);
      motion.commands.push_back(command);
    }
    if (t % noise_period_ns == 0) {
      push.setZero();
      if (command.x() > 0) {
        push = Eigen::Vector3d(rng.Gaussian(o.along_noise_per_sqrt_meter),
                               rng.Gaussian(o.lateral_noise_per_sqrt_meter),
                               rng.Gaussian(o.heading_noise_per_sqrt_meter)) *
               push_scale;
      }
    }
    const double v = command.x() * truth.speed_scale;
    const double forward = v + push.x();
    const double lateral = v * truth.lateral_drift_per_meter + push.y();
    const double yaw_rate = truth.turn_gain * command.y() +
                            v * truth.yaw_drift_per_meter + push.z();
    const double c = std::cos(pose.z()), s = std::sin(pose.z());
    pose.x() += (forward * c - lateral * s) * dt;
    pose.y() += (forward * s + lateral * c) * dt;
    pose.z() += yaw_rate * dt;  // unwrapped
    motion.poses.push_back(pose);
  }
  return motion;
}

}  // namespace stripeslam
