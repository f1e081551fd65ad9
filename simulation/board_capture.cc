#include "simulation/board_capture.h"

#include "frontend/io/atomic_file.h"
#include "frontend/io/calibration_file.h"
#include "frontend/io/input_error.h"
#include "frontend/util/progress.h"
#include "simulation/random.h"
#include "simulation/renderer.h"
#include "simulation/robot_model.h"
#include "simulation/simulate_run.h"
#include "simulation/true_calibration.h"

#include <opencv2/imgcodecs.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <sstream>
#include <unistd.h>

namespace stripeslam {
namespace {

namespace fs = std::filesystem;

std::string Number(double value) {
  char buffer[40];
  std::snprintf(buffer, sizeof(buffer), "%.12g", value);
  return buffer;
}

// The true intrinsics: the nominal ones moved by about a per cent.
PinholeCamera PerturbIntrinsics(const PinholeCamera& nominal, Rng* rng) {
  PinholeCamera c = nominal;
  const double scale = static_cast<double>(nominal.width) / 208.0;
  c.fx *= 1 + rng->Gaussian(0.01);
  c.fy *= 1 + rng->Gaussian(0.01);
  c.cx += rng->Gaussian(1.5 * scale);
  c.cy += rng->Gaussian(1.5 * scale);
  c.k1 += rng->Gaussian(0.01);
  c.k2 += rng->Gaussian(0.02);
  c.p1 += rng->Gaussian(0.0005);
  c.p2 += rng->Gaussian(0.0005);
  return c;
}

// Geometry of the board in its own frame: inner corners at (i s, j s, 0);
// squares from -s to cols s (x) and -s to rows s (y); a white margin of
// one square beyond (what corner detectors expect). Printed black is not
// perfectly black, so the stripe stays (dimly) visible on it.
struct Board {
  int cols = 9, rows = 6;
  double square = 0.025;

  Eigen::Vector2d Center() const {
    return Eigen::Vector2d(0.5 * (cols - 1) * square,
                           0.5 * (rows - 1) * square);
  }
  // Albedo at a board point, or negative outside the board.
  double Albedo(double x, double y) const {
    const double margin = square;
    if (x < -square - margin || x > cols * square + margin ||
        y < -square - margin || y > rows * square + margin) {
      return -1;
    }
    if (x < -square || x > cols * square || y < -square || y > rows * square) {
      return 0.85;  // margin
    }
    const int i = static_cast<int>(std::floor(x / square + 1));
    const int j = static_cast<int>(std::floor(y / square + 1));
    return ((i + j) % 2 == 0) ? 0.08 : 0.85;
  }
  // The outer corners of the white margin (for visibility checks).
  std::vector<Eigen::Vector3d> Outline() const {
    const double lo = -2.0 * square;
    const double hx = (cols + 1) * square;
    const double hy = (rows + 1) * square;
    return {{lo, lo, 0}, {hx, lo, 0}, {hx, hy, 0}, {lo, hy, 0}};
  }
};

// Draws a camera_from_board with the whole board in view; for laser-board
// the laser sheet crosses the board between its second and second-to-last
// rows of squares.
Rigid3d DrawBoardPose(const Board& board,
                      const PinholeCamera& camera,
                      const LaserPlaned* plane,
                      Rng* rng) {
  for (int attempt = 0; attempt < 10000; ++attempt) {
    const double distance = rng->Uniform(0.26, 0.45);
    const Eigen::Matrix3d rotation = RotationFromRpy(rng->Uniform(-0.45, 0.45),
                                                     rng->Uniform(-0.45, 0.45),
                                                     rng->Uniform(-0.35, 0.35));
    // Board centre: somewhere in the central part of the view.
    Eigen::Vector3d center(rng->Uniform(-0.25, 0.25) * distance,
                           rng->Uniform(-0.2, 0.2) * distance,
                           distance);
    if (plane) {
      // Slide the centre along the camera's y so it lies near the sheet.
      const double y_on_plane = -(plane->d + plane->normal.x() * center.x() +
                                  plane->normal.z() * center.z()) /
                                plane->normal.y();
      center.y() =
          y_on_plane + rng->Uniform(-0.25, 0.25) * board.rows * board.square;
    }
    const Eigen::Vector2d c2 = board.Center();
    const Eigen::Vector3d translation =
        center - rotation * Eigen::Vector3d(c2.x(), c2.y(), 0);
    const Rigid3d camera_from_board(rotation, translation);
    // The board must face the camera and be fully inside the image.
    if (rotation.col(2).dot(center) <= 0.2 * center.norm()) continue;
    bool inside = true;
    for (const Eigen::Vector3d& corner : board.Outline()) {
      const Eigen::Vector3d p = camera_from_board * corner;
      if (p.z() < 0.1) {
        inside = false;
        break;
      }
      const Eigen::Vector2d uv = camera.Project(p);
      if (uv.x() < 3 || uv.y() < 3 || uv.x() > camera.width - 4 ||
          uv.y() > camera.height - 4) {
        inside = false;
        break;
      }
    }
    if (!inside) continue;
    if (plane) {
      // The sheet must cross the inner corner area.
      int above = 0, below = 0;
      for (int j = 0; j < board.rows; j += board.rows - 1) {
        for (int i = 0; i < board.cols; i += board.cols - 1) {
          const Eigen::Vector3d p =
              camera_from_board *
              Eigen::Vector3d(i * board.square, j * board.square, 0);
          (plane->Distance(p) > 0 ? above : below)++;
        }
      }
      if (above == 0 || below == 0) continue;
    }
    return camera_from_board;
  }
  throw std::runtime_error("could not place the board in view");
}

// Bilinear interpolation of the pixel ray table at a sub-pixel position.
Eigen::Vector3d InterpolateRay(const std::vector<Eigen::Vector3d>& rays,
                               int width,
                               int height,
                               double u,
                               double v) {
  u = std::clamp(u, 0.0, width - 1.0);
  v = std::clamp(v, 0.0, height - 1.0);
  const int u0 = std::min(static_cast<int>(u), width - 2);
  const int v0 = std::min(static_cast<int>(v), height - 2);
  const double fu = u - u0, fv = v - v0;
  const auto at = [&](int uu, int vv) {
    return rays[static_cast<size_t>(vv) * width + uu];
  };
  return ((1 - fu) * (1 - fv) * at(u0, v0) + fu * (1 - fv) * at(u0 + 1, v0) +
          (1 - fu) * fv * at(u0, v0 + 1) + fu * fv * at(u0 + 1, v0 + 1))
      .normalized();
}

cv::Mat RenderBoard(const Board& board,
                    const PinholeCamera& camera,
                    const std::vector<Eigen::Vector3d>& rays,
                    const Rigid3d& camera_from_board,
                    const LaserPlaned* plane,
                    double light,
                    double noise_std,
                    uint64_t noise_seed) {
  const int w = camera.width, h = camera.height;
  const size_t n = rays.size();
  const Rigid3d board_from_camera = camera_from_board.inverse();
  const Eigen::Vector3d normal = camera_from_board.rotation.col(2);
  const double offset = normal.dot(camera_from_board.translation);
  // A textured wall 1.2 m behind, facing the camera.
  const double wall_z = 1.2;
  const auto cast =
      [&](const Eigen::Vector3d& ray, double* albedo, Eigen::Vector3d* point) {
        const double denominator = normal.dot(ray);
        if (std::abs(denominator) > 1e-9) {
          const double t = offset / denominator;
          if (t > 0) {
            const Eigen::Vector3d p = t * ray;
            const Eigen::Vector3d q = board_from_camera * p;
            const double a = board.Albedo(q.x(), q.y());
            if (a >= 0) {
              *albedo = a;
              *point = p;
              return 0;
            }
          }
        }
        const double t = wall_z / ray.z();
        *point = t * ray;
        const double pattern =
            std::sin(point->x() * 37.0) * std::sin(point->y() * 29.0);
        *albedo = 0.35 + 0.08 * pattern;
        return 1;
      };
  std::vector<float> bgr(n * 3, 0.0f);
  std::vector<double> plane_distance(n, 0.0);
  std::vector<int> surface(n, 0);
  std::vector<double> albedo(n, 0.0);
  constexpr int kSuper = 4;  // 4 x 4 samples per pixel: anti-aliased edges
  for (int v = 0; v < h; ++v) {
    for (int u = 0; u < w; ++u) {
      const size_t i = static_cast<size_t>(v) * w + u;
      double sum = 0;
      for (int sv = 0; sv < kSuper; ++sv) {
        for (int su = 0; su < kSuper; ++su) {
          const Eigen::Vector3d ray =
              InterpolateRay(rays,
                             w,
                             h,
                             u + (su + 0.5) / kSuper - 0.5,
                             v + (sv + 0.5) / kSuper - 0.5);
          double a = 0;
          Eigen::Vector3d p;
          cast(ray, &a, &p);
          sum += a;
        }
      }
      albedo[i] = sum / (kSuper * kSuper);
      double a = 0;
      Eigen::Vector3d p;
      surface[i] = cast(rays[i], &a, &p);
      if (plane) plane_distance[i] = plane->Distance(p);
      for (int c = 0; c < 3; ++c) {
        bgr[3 * i + c] = static_cast<float>(light * albedo[i]);
      }
    }
  }
  if (plane) {
    std::vector<float> profile;
    StripeProfile(plane_distance, surface, w, h, 1.0, &profile);
    for (size_t i = 0; i < n; ++i) {
      if (profile[i] < 1e-3f) continue;
      const double speckle = std::max(
          0.0, 1.0 + 0.2 * (2 * HashToUnit(HashCombine(noise_seed, i)) - 1));
      AddLaserLight(Eigen::Vector3d::Constant(albedo[i]),
                    300.0 * profile[i] * speckle,
                    &bgr[3 * i]);
    }
  }
  return QuantizeImage(bgr, w, h, noise_std, HashCombine(noise_seed, 77));
}

std::string CameraSensorYaml(const PinholeCamera& c, double rate_hz) {
  std::ostringstream out;
  out << "sensor_type: camera\n"
      << "rate_hz: " << Number(rate_hz) << "\n"
      << "resolution: [" << c.width << ", " << c.height << "]\n"
      << "camera_model: pinhole\n"
      << "intrinsics: [" << Number(c.fx) << ", " << Number(c.fy) << ", "
      << Number(c.cx) << ", " << Number(c.cy) << "]\n"
      << "distortion_model: radtan\n"
      << "distortion_coefficients: [" << Number(c.k1) << ", " << Number(c.k2)
      << ", " << Number(c.p1) << ", " << Number(c.p2) << "]\n";
  return out.str();
}

}  // namespace

void SimulateBoardCapture(const BoardCaptureOptions& options,
                          const std::string& out_dir,
                          BoardCaptureTruth* truth_out) {
  if (options.inner_cols < 2 || options.inner_rows < 2) {
    throw InputError(
        "--board", 0, "a chessboard needs at least 2x2 inner corners");
  }
  const bool laser = options.kind == BoardCaptureOptions::Kind::kLaserBoard;
  PinholeCamera nominal = Ers7Camera();
  if (options.width != nominal.width || options.height != nominal.height) {
    nominal = nominal.Scaled(options.width, options.height);
  }
  BoardCaptureTruth truth;
  Rng rng(HashCombine(options.seed, laser ? 0xB0A2D2 : 0xB0A2D1));
  truth.camera = PerturbIntrinsics(nominal, &rng);
  {
    const TrueCalibration perturbed = PerturbCalibration(
        truth.camera, NominalLaserPlane(), CalibrationPerturbation(), &rng);
    truth.laser_plane = perturbed.laser_plane;
  }
  Board board;
  board.cols = options.inner_cols;
  board.rows = options.inner_rows;
  board.square = options.square_meters;
  const std::vector<Eigen::Vector3d> rays = MakeRayTable(truth.camera);

  const std::string dir = StripTrailingSlashes(out_dir);
  const std::string staging = dir + ".partial." + std::to_string(::getpid());
  fs::remove_all(staging);
  MakeDirectories(staging + "/cam0/data");
  MakeDirectories(staging + "/groundtruth");
  const std::string extension = options.jpeg_quality > 0 ? ".jpg" : ".png";
  std::vector<int> params =
      options.jpeg_quality > 0
          ? std::vector<int>{cv::IMWRITE_JPEG_QUALITY, options.jpeg_quality}
          : std::vector<int>{cv::IMWRITE_PNG_COMPRESSION, 6};
  std::string frames = "#timestamp [ns],filename\n";
  std::string poses =
      "#timestamp [ns],x [m],y [m],z [m],roll [rad],pitch [rad],yaw [rad]\n";
  Progress progress(laser ? "laser-board capture" : "camera-board capture",
                    static_cast<size_t>(options.views),
                    options.quiet);
  const LaserPlaned* plane = laser ? &truth.laser_plane : nullptr;
  for (int k = 0; k < options.views; ++k) {
    const int64_t t = 1000000000 + int64_t{k} * 500000000;
    const Rigid3d camera_from_board =
        DrawBoardPose(board, truth.camera, plane, &rng);
    const double light = rng.Uniform(150, 220);
    const cv::Mat image = RenderBoard(board,
                                      truth.camera,
                                      rays,
                                      camera_from_board,
                                      plane,
                                      light,
                                      options.sensor_noise,
                                      HashCombine(options.seed, 5000 + k));
    const std::string filename = std::to_string(t) + extension;
    if (!cv::imwrite(staging + "/cam0/data/" + filename, image, params)) {
      throw std::runtime_error("cannot write " + filename);
    }
    frames += std::to_string(t) + "," + filename + "\n";
    const Eigen::Vector3d rpy = RpyFromRotation(camera_from_board.rotation);
    const Eigen::Vector3d& p = camera_from_board.translation;
    poses += std::to_string(t) + "," + Number(p.x()) + "," + Number(p.y()) +
             "," + Number(p.z()) + "," + Number(rpy.x()) + "," +
             Number(rpy.y()) + "," + Number(rpy.z()) + "\n";
    truth.timestamps_ns.push_back(t);
    truth.camera_from_board.push_back(camera_from_board);
    progress.Update(static_cast<size_t>(k + 1));
  }
  progress.Finish();
  WriteFileAtomically(staging + "/cam0/data.csv", frames);
  WriteFileAtomically(staging + "/cam0/sensor.yaml",
                      CameraSensorYaml(nominal, 2.0));
  WriteFileAtomically(staging + "/groundtruth/board_poses.csv", poses);
  std::ostringstream board_yaml;
  board_yaml << "board_type: chessboard\n"
             << "inner_corners: [" << board.cols << ", " << board.rows
             << "]   # cols, rows\n"
             << "square_size: " << Number(board.square) << "   # metres\n"
             << "# groundtruth/board_poses.csv: camera_from_board per image;\n"
             << "# board frame: corner (i, j) at (i s, j s, 0), z into the "
                "board.\n";
  WriteFileAtomically(staging + "/board.yaml", board_yaml.str());
  if (laser) {
    MakeDirectories(staging + "/laser0");
    const LaserPlaned n = NominalLaserPlane();
    WriteFileAtomically(staging + "/laser0/sensor.yaml",
                        "sensor_type: line_laser\nframe: cam0\nplane: [" +
                            Number(n.normal.x()) + ", " + Number(n.normal.y()) +
                            ", " + Number(n.normal.z()) + ", " + Number(n.d) +
                            "]\ncolor: red\n");
  }
  ReplaceFolder(staging, dir, "board.yaml");
  CalibrationFile file;
  file.values.camera = truth.camera;
  if (laser) file.values.laser_plane = truth.laser_plane;
  WriteFileAtomically(TruthFilePath(dir), FormatCalibrationFile(file));
  if (truth_out) *truth_out = std::move(truth);
}

}  // namespace stripeslam
