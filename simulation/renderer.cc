#include "simulation/renderer.h"

#include "simulation/random.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace stripeslam {
namespace {

// A standard normal from a hash (Box-Muller on two derived uniforms).
double HashGaussian(uint64_t hash) {
  const double u1 = std::max(1e-300, HashToUnit(hash));
  const double u2 = HashToUnit(MixBits(hash ^ 0xA5A5A5A5ull));
  return std::sqrt(-2.0 * std::log(u1)) * std::cos(6.283185307179586 * u2);
}

}  // namespace

std::vector<Eigen::Vector3d> MakeRayTable(const PinholeCamera& camera) {
  std::vector<Eigen::Vector3d> rays(static_cast<size_t>(camera.width) *
                                    camera.height);
  for (int v = 0; v < camera.height; ++v) {
    for (int u = 0; u < camera.width; ++u) {
      const auto ray = camera.PixelRay(Eigen::Vector2d(u, v));
      // Where the distortion polynomial does not invert (never inside the
      // ERS-7 image), fall back to the undistorted pinhole ray.
      rays[static_cast<size_t>(v) * camera.width + u] =
          ray ? *ray
              : Eigen::Vector3d((u - camera.cx) / camera.fx,
                                (v - camera.cy) / camera.fy,
                                1.0)
                    .normalized();
    }
  }
  return rays;
}

void StripeProfile(const std::vector<double>& plane_distance,
                   const std::vector<int>& surface,
                   int width,
                   int height,
                   double sigma_pixels,
                   std::vector<float>* profile) {
  profile->assign(plane_distance.size(), 0.0f);
  const auto index = [width](int u, int v) {
    return static_cast<size_t>(v) * width + u;
  };
  // The smaller one-sided difference along an axis within one surface;
  // infinity when neither neighbour is on the same surface.
  const auto difference = [&](size_t i, int u, int v, int du, int dv) {
    double best = std::numeric_limits<double>::infinity();
    for (const int sign : {-1, 1}) {
      const int nu = u + sign * du, nv = v + sign * dv;
      if (nu < 0 || nv < 0 || nu >= width || nv >= height) continue;
      const size_t j = index(nu, nv);
      if (surface[j] != surface[i]) continue;
      best = std::min(best, std::abs(plane_distance[j] - plane_distance[i]));
    }
    return best;
  };
  for (int v = 0; v < height; ++v) {
    for (int u = 0; u < width; ++u) {
      const size_t i = index(u, v);
      if (surface[i] == RayHit::kNothing) continue;
      const double d = plane_distance[i];
      const double gu = difference(i, u, v, 1, 0);
      const double gv = difference(i, u, v, 0, 1);
      double gradient;
      if (std::isfinite(gu) && std::isfinite(gv)) {
        gradient = std::hypot(gu, gv);
      } else if (std::isfinite(gu)) {
        gradient = gu;
      } else if (std::isfinite(gv)) {
        gradient = gv;
      } else {
        continue;
      }
      if (gradient < 1e-12) continue;
      const double x = d / (sigma_pixels * gradient);
      if (std::abs(x) > 4.0) continue;
      (*profile)[i] = static_cast<float>(std::exp(-0.5 * x * x));
    }
  }
}

void AddLaserLight(const Eigen::Vector3d& albedo_bgr,
                   double laser_dn,
                   float* bgr) {
  // 650 nm light: mostly the red filter, a little crosstalk into green and
  // blue; past saturation the red charge blooms into its neighbours.
  double b = bgr[0] + 0.10 * laser_dn * albedo_bgr(0);
  double g = bgr[1] + 0.06 * laser_dn * albedo_bgr(1);
  double r = bgr[2] + laser_dn * albedo_bgr(2);
  if (r > 255) {
    const double excess = r - 255;
    g += 0.45 * excess;
    b += 0.55 * excess;
    r = 255;
  }
  bgr[0] = static_cast<float>(b);
  bgr[1] = static_cast<float>(g);
  bgr[2] = static_cast<float>(r);
}

cv::Mat QuantizeImage(const std::vector<float>& bgr,
                      int width,
                      int height,
                      double noise_std,
                      uint64_t noise_seed) {
  cv::Mat image(height, width, CV_8UC3);
  Rng rng(noise_seed);
  for (int v = 0; v < height; ++v) {
    uint8_t* row = image.ptr<uint8_t>(v);
    for (int u = 0; u < width; ++u) {
      for (int c = 0; c < 3; ++c) {
        double value = bgr[(static_cast<size_t>(v) * width + u) * 3 + c];
        if (noise_std > 0) value += rng.Gaussian(noise_std);
        row[3 * u + c] =
            static_cast<uint8_t>(std::clamp(std::lround(value), 0L, 255L));
      }
    }
  }
  return image;
}

Renderer::Renderer(const PinholeCamera& camera,
                   const World& world,
                   const RenderOptions& options,
                   uint64_t texture_seed)
    : camera_(camera),
      world_(world),
      options_(options),
      texture_seed_(texture_seed),
      rays_(MakeRayTable(camera)) {}

cv::Mat Renderer::Render(const std::vector<Rigid3d>& world_from_camera,
                         const LaserPlaned* plane_in_camera,
                         uint64_t noise_seed) const {
  std::vector<float> accumulator(rays_.size() * 3, 0.0f);
  for (const Rigid3d& pose : world_from_camera) {
    RenderSubframe(pose, plane_in_camera, noise_seed, &accumulator);
  }
  const float scale = 1.0f / static_cast<float>(world_from_camera.size());
  for (float& value : accumulator) value *= scale;
  return QuantizeImage(accumulator,
                       camera_.width,
                       camera_.height,
                       options_.sensor_noise,
                       HashCombine(noise_seed, 0x5E45));
}

void Renderer::RenderSubframe(const Rigid3d& world_from_camera,
                              const LaserPlaned* plane_in_camera,
                              uint64_t noise_seed,
                              std::vector<float>* accumulator) const {
  const size_t n = rays_.size();
  std::vector<RayHit> hits(n);
  std::vector<int> surface(n);
  std::vector<double> plane_distance(n, 0.0);
  const Eigen::Matrix3d& rotation = world_from_camera.rotation;
  const Eigen::Vector3d& origin = world_from_camera.translation;
  LaserPlaned plane_in_world;
  if (plane_in_camera) {
    plane_in_world = TransformPlane(world_from_camera, *plane_in_camera);
  }
  for (size_t i = 0; i < n; ++i) {
    hits[i] = world_.RayCast(origin, rotation * rays_[i]);
    surface[i] = hits[i].surface;
    if (plane_in_camera && hits[i].hit()) {
      plane_distance[i] = plane_in_world.Distance(hits[i].point_in_world);
    }
  }
  std::vector<float> profile;
  Eigen::Vector3d emitter_in_world = origin, fan_forward = rotation.col(2);
  if (plane_in_camera) {
    StripeProfile(plane_distance,
                  surface,
                  camera_.width,
                  camera_.height,
                  options_.stripe_sigma_pixels,
                  &profile);
    // The emitter sits at the foot of the plane's normal from the optical
    // centre; its fan points along the optical axis within the plane.
    const Eigen::Vector3d emitter_in_camera =
        -plane_in_camera->d * plane_in_camera->normal;
    emitter_in_world = world_from_camera * emitter_in_camera;
    Eigen::Vector3d forward =
        Eigen::Vector3d::UnitZ() -
        plane_in_camera->normal * plane_in_camera->normal.z();
    fan_forward = (rotation * forward).normalized();
  }
  const double cos_fan = std::cos(options_.laser_fan_half_angle_radians);
  for (size_t i = 0; i < n; ++i) {
    float* out = accumulator->data() + 3 * i;
    const RayHit& hit = hits[i];
    if (!hit.hit()) {
      const double level =
          options_.background_level * (1.0 - 0.5 * rays_[i].y());
      for (int c = 0; c < 3; ++c) out[c] += static_cast<float>(level);
      continue;
    }
    const Eigen::Vector3d albedo = world_.Albedo(hit, texture_seed_);
    const Eigen::Vector3d ray = rotation * rays_[i];
    const double facing = std::abs(hit.normal_in_world.dot(ray));
    const double light = options_.light_level * (0.55 + 0.45 * facing);
    float bgr[3] = {static_cast<float>(light * albedo(0)),
                    static_cast<float>(light * albedo(1)),
                    static_cast<float>(light * albedo(2))};
    if (plane_in_camera && profile[i] > 1e-3f) {
      const Eigen::Vector3d to_point = hit.point_in_world - emitter_in_world;
      const double range = to_point.norm();
      const Eigen::Vector3d direction = to_point / range;
      const double incidence = -direction.dot(hit.normal_in_world);
      if (direction.dot(fan_forward) > cos_fan && incidence > 0 &&
          !world_.Occluded(emitter_in_world, hit.point_in_world)) {
        const uint64_t key = HashCombine(noise_seed, i);
        const double speckle =
            std::max(0.0, 1.0 + options_.speckle * HashGaussian(key));
        const double falloff = std::clamp(0.5 / range, 0.3, 2.0);
        const double laser = options_.laser_power * profile[i] * speckle *
                             falloff * (0.3 + 0.7 * incidence);
        AddLaserLight(albedo, laser, bgr);
      }
    }
    for (int c = 0; c < 3; ++c) out[c] += bgr[c];
  }
}

}  // namespace stripeslam
