#include "tests/calibration/synthetic_board.h"

#include <algorithm>
#include <cmath>
#include <random>

namespace stripeslam::testing {

SyntheticBoardRenderer::SyntheticBoardRenderer(const PinholeCamera& camera,
                                               const BoardTarget& board)
    : camera_(camera), board_(board) {
  const int w = camera.width * kSupersample, h = camera.height * kSupersample;
  rays_.resize(static_cast<size_t>(w) * h, Eigen::Vector3d::Zero());
  for (int y = 0; y < h; ++y) {
    for (int x = 0; x < w; ++x) {
      const Eigen::Vector2d pixel((x + 0.5) / kSupersample - 0.5,
                                  (y + 0.5) / kSupersample - 0.5);
      if (auto ray = camera.PixelRay(pixel)) rays_[y * w + x] = *ray;
    }
  }
}

cv::Mat SyntheticBoardRenderer::Render(
    const Rigid3d& cam_from_board,
    const std::optional<LaserPlaned>& plane_in_cam,
    const cv::Vec3d& laser_bgr,
    double noise_dn,
    uint32_t seed) const {
  const Eigen::Vector3d normal = cam_from_board.rotation.col(2);
  const Eigen::Vector3d origin = cam_from_board.translation;
  const Rigid3d board_from_cam = cam_from_board.inverse();
  const double s = board_.square_m;
  const double laser_sigma_m = 0.0012;  // a line laser about 3 mm wide
  std::mt19937 rng(seed);
  std::normal_distribution<double> noise(0.0, noise_dn);
  cv::Mat image(camera_.height, camera_.width, CV_8UC3);
  const int w = camera_.width * kSupersample;
  for (int v = 0; v < camera_.height; ++v) {
    for (int u = 0; u < camera_.width; ++u) {
      cv::Vec3d sum(0, 0, 0);
      for (int sy = 0; sy < kSupersample; ++sy) {
        for (int sx = 0; sx < kSupersample; ++sx) {
          const Eigen::Vector3d& ray =
              rays_[(v * kSupersample + sy) * w + u * kSupersample + sx];
          double gray = 70;  // background
          double stripe = 0;
          const double along = normal.dot(ray);
          if (ray.squaredNorm() > 0 && std::abs(along) > 1e-9) {
            const double depth = normal.dot(origin) / along;
            if (depth > 0) {
              const Eigen::Vector3d point_in_cam = depth * ray;
              const Eigen::Vector3d p = board_from_cam * point_in_cam;
              const int i = static_cast<int>(std::floor(p.x() / s)) + 1;
              const int j = static_cast<int>(std::floor(p.y() / s)) + 1;
              const bool on_squares =
                  i >= 0 && i <= board_.cols && j >= 0 && j <= board_.rows;
              const bool on_margin =
                  p.x() > -2 * s && p.x() < (board_.cols + 1) * s &&
                  p.y() > -2 * s && p.y() < (board_.rows + 1) * s;
              if (on_squares) {
                gray = (i + j) % 2 == 0 ? 25 : 170;
              } else if (on_margin) {
                gray = 170;
              }
              if (plane_in_cam && on_margin) {
                const double e = plane_in_cam->Distance(point_in_cam);
                stripe =
                    std::exp(-0.5 * e * e / (laser_sigma_m * laser_sigma_m));
              }
            }
          }
          for (int c = 0; c < 3; ++c) {
            // The laser adds light, in proportion to the albedo.
            sum[c] += gray + stripe * laser_bgr[c] * gray / 170.0;
          }
        }
      }
      cv::Vec3b& out = image.at<cv::Vec3b>(v, u);
      for (int c = 0; c < 3; ++c) {
        const double value =
            sum[c] / (kSupersample * kSupersample) + noise(rng);
        out[c] =
            static_cast<uint8_t>(std::clamp(std::round(value), 0.0, 255.0));
      }
    }
  }
  return image;
}

std::vector<Rigid3d> SyntheticBoardRenderer::Poses(int count,
                                                   uint32_t seed) const {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  const double s = board_.square_m;
  const Eigen::Vector3d centre_in_board(
      (board_.cols - 1) * s / 2, (board_.rows - 1) * s / 2, 0);
  const double size = (board_.cols + 3) * s;  // with the margin
  std::vector<Rigid3d> poses;
  int attempts = 0;
  while (static_cast<int>(poses.size()) < count && attempts++ < 10000) {
    const double tilt = 0.6;  // up to ~35 degrees
    const Eigen::Matrix3d r =
        RotationFromRpy(unit(rng) * tilt, unit(rng) * tilt, unit(rng) * 0.3);
    const double z =
        size * camera_.fx / camera_.width * (1.3 + 0.4 * unit(rng));
    const Eigen::Vector3d centre(unit(rng) * 0.3 * z, unit(rng) * 0.25 * z, z);
    const Rigid3d pose(r, centre - r * centre_in_board);
    // Keep the board and its margin inside the image.
    bool inside = true;
    for (double x : {-1.5 * s, (board_.cols + 0.5) * s}) {
      for (double y : {-1.5 * s, (board_.rows + 0.5) * s}) {
        const Eigen::Vector3d p = pose * Eigen::Vector3d(x, y, 0);
        const Eigen::Vector2d uv = camera_.Project(p);
        if (p.z() <= 0 || uv.x() < 4 || uv.y() < 4 ||
            uv.x() > camera_.width - 5 || uv.y() > camera_.height - 5) {
          inside = false;
        }
      }
    }
    if (inside) poses.push_back(pose);
  }
  return poses;
}

}  // namespace stripeslam::testing
