#include "frontend/range/range_model.h"

#include "frontend/io/input_error.h"
#include "frontend/io/recorded_run.h"
#include "frontend/range/disparity_range_model.h"
#include "frontend/range/horizon.h"
#include "frontend/range/triangulation_range_model.h"
#include "tests/support/sample_run.h"

#include <gtest/gtest.h>

#include <cmath>
#include <fstream>

namespace stripeslam {
namespace {

const std::vector<double> kJoints{-0.35, 0.2, 0.05};
const BodyAttitude<double> kGround{0.18, 0.02, -0.01};

Rigid3d BaseFromCam(const RecordedRun& run) {
  return BaseFromBody(kGround) * run.config.chain.BodyFromCamera(kJoints);
}

TEST(Horizon, RowsAreImagesOfHorizontalDirections) {
  const RecordedRun run = testing::MakeSampleRun(2);
  const PinholeCamera& camera = run.camera.camera;
  const Rigid3d base_from_cam = BaseFromCam(run);
  const Horizon horizon = ComputeHorizon(camera, base_from_cam);
  ASSERT_TRUE(horizon.valid);
  int checked = 0;
  for (int column = 0; column < camera.width; ++column) {
    const double row = horizon.row_per_column[column];
    if (std::isnan(row)) continue;
    const auto ray = camera.PixelRay(Eigen::Vector2d(column, row));
    ASSERT_TRUE(ray);
    const Eigen::Vector3d in_base = base_from_cam.rotation * *ray;
    EXPECT_NEAR(in_base.z(), 0.0, 1e-7) << "column " << column;
    ++checked;
  }
  EXPECT_EQ(checked, camera.width);
  EXPECT_GE(horizon.polyline.size(), 2u);
  // A floor point ahead is below the horizon; a point high on a wall above.
  const Eigen::Vector3d floor_point(0.5, 0.05, 0.0), high_point(0.5, 0, 1.0);
  const Rigid3d cam_from_base = base_from_cam.inverse();
  EXPECT_GT(horizon.DistanceBelow(
                camera, camera.Project<double>(cam_from_base * floor_point)),
            0);
  EXPECT_LT(horizon.DistanceBelow(
                camera, camera.Project<double>(cam_from_base * high_point)),
            0);
}

TEST(Horizon, LevelCameraHasHorizonThroughPrincipalPoint) {
  PinholeCamera camera;
  camera.width = 64;
  camera.height = 48;
  camera.fx = camera.fy = 50;
  camera.cx = 31.5;
  camera.cy = 23.5;
  // cam0 z forward = base x, cam0 x right = base -y, cam0 y down = base -z.
  Eigen::Matrix3d rotation;
  rotation << 0, 0, 1, -1, 0, 0, 0, -1, 0;
  const Horizon horizon =
      ComputeHorizon(camera, Rigid3d(rotation, Eigen::Vector3d(0, 0, 0.2)));
  ASSERT_TRUE(horizon.valid);
  for (double row : horizon.row_per_column) EXPECT_NEAR(row, 23.5, 1e-9);
}

TEST(TriangulationRangeModel, RecoversWallPointsWithGrowingCovariance) {
  const RecordedRun run = testing::MakeSampleRun(2);
  const auto model = MakeRangeModel("triangulation", run, nullptr);
  const auto* triangulation =
      dynamic_cast<const TriangulationRangeModel*>(model.get());
  ASSERT_NE(triangulation, nullptr);
  const PinholeCamera& camera = model->camera();
  double previous_trace = 0;
  int checked = 0;
  for (double v = camera.height - 5; v > 0; v -= 8) {
    RangeMeasurement m;
    if (!model->Measure(kJoints, kGround, Eigen::Vector2d(104, v), &m)) {
      continue;
    }
    // Project the point back: the same pixel.
    Eigen::Vector3d point;
    ASSERT_TRUE(
        triangulation->PointOfRay(kJoints, kGround, m.ray_in_cam, &point));
    EXPECT_NEAR((point.head<2>() - m.xy_in_base).norm(), 0, 1e-12);
    const Eigen::Vector3d in_cam = BaseFromCam(run).inverse() * point;
    EXPECT_NEAR(
        (camera.Project<double>(in_cam) - Eigen::Vector2d(104, v)).norm(),
        0,
        1e-6);
    // Farther (rows nearer the horizon) means a larger covariance.
    const double trace = m.covariance.trace();
    if (checked > 0 && m.xy_in_base.norm() > 0.3) {
      EXPECT_GT(trace, previous_trace * 0.999);
    }
    previous_trace = trace;
    EXPECT_GT(m.covariance.determinant(), 0);
    ++checked;
  }
  EXPECT_GT(checked, 3);
}

// The height's variance is the pixel noise carried to z: what a floor
// hit's residual weighs, so it must grow with range as the xy one does.
TEST(TriangulationRangeModel, HeightVarianceIsThePixelNoiseInHeight) {
  const RecordedRun run = testing::MakeSampleRun(2);
  const RangeModelOptions options;
  const auto model = MakeRangeModel("triangulation", run, nullptr, options);
  const auto* triangulation =
      dynamic_cast<const TriangulationRangeModel*>(model.get());
  ASSERT_NE(triangulation, nullptr);
  const PinholeCamera& camera = model->camera();
  const auto height_at = [&](const Eigen::Vector2d& pixel) {
    Eigen::Vector3d point(0, 0, std::nan(""));
    const auto ray = camera.PixelRay(pixel);
    if (ray) triangulation->PointOfRay(kJoints, kGround, *ray, &point);
    return point.z();
  };
  double previous = 0;
  int checked = 0;
  for (double v = camera.height - 5; v > 0; v -= 8) {
    const Eigen::Vector2d pixel(104, v);
    RangeMeasurement m;
    if (!model->Measure(kJoints, kGround, pixel, &m)) continue;
    const double step = 0.01;
    const double dz_du = (height_at(pixel + Eigen::Vector2d(step, 0)) -
                          height_at(pixel - Eigen::Vector2d(step, 0))) /
                         (2 * step);
    const double dz_dv = (height_at(pixel + Eigen::Vector2d(0, step)) -
                          height_at(pixel - Eigen::Vector2d(0, step))) /
                         (2 * step);
    const double expected = std::pow(options.sigma_u_px * dz_du, 2) +
                            std::pow(options.sigma_v_px * dz_dv, 2);
    EXPECT_NEAR(m.height_variance, expected, 1e-3 * expected + 1e-15) << v;
    EXPECT_GT(m.height_variance, 0);
    if (checked > 0 && m.xy_in_base.norm() > 0.3) {
      EXPECT_GT(m.height_variance, previous * 0.999);
    }
    previous = m.height_variance;
    ++checked;
  }
  EXPECT_GT(checked, 3);
}

TEST(TriangulationRangeModel, FloorHitsAreClassified) {
  RecordedRun run = testing::MakeSampleRun(2);
  const Rigid3d base_from_cam = BaseFromCam(run);
  const Rigid3d cam_from_base = base_from_cam.inverse();
  // A laser plane through the floor line x = 0.4 (vertical in base, so it
  // meets both the floor and a would-be wall there), given in cam0.
  const Eigen::Vector3d normal_in_base(1, 0, 0);
  const Eigen::Vector3d normal_in_cam = cam_from_base.rotation * normal_in_base;
  const Eigen::Vector3d point_in_cam =
      cam_from_base * Eigen::Vector3d(0.4, 0, 0);
  run.laser.plane.normal = normal_in_cam;
  run.laser.plane.d = -normal_in_cam.dot(point_in_cam);
  const auto model = MakeRangeModel("triangulation", run, nullptr);
  const Eigen::Vector2d floor_pixel = run.camera.camera.Project<double>(
      cam_from_base * Eigen::Vector3d(0.4, 0.02, 0));
  const Eigen::Vector2d wall_pixel = run.camera.camera.Project<double>(
      cam_from_base * Eigen::Vector3d(0.4, 0.02, 0.1));
  RangeMeasurement floor, wall;
  ASSERT_TRUE(model->Measure(kJoints, kGround, floor_pixel, &floor));
  ASSERT_TRUE(model->Measure(kJoints, kGround, wall_pixel, &wall));
  EXPECT_TRUE(floor.floor_hit);
  EXPECT_NEAR(floor.z_in_base, 0, 1e-9);
  EXPECT_FALSE(wall.floor_hit);
  EXPECT_NEAR(wall.z_in_base, 0.1, 1e-9);
}

TEST(DisparityRangeCurve, ThesisCurveFitsTheTableAndInverts) {
  const DisparityRangeCurve curve = ThesisDisparityCurve();
  EXPECT_LT(curve.sigma_px, 1.0);  // whole-pixel data: ~0.5 px scatter
  EXPECT_GT(curve.Slope(0.4), 0);  // the thesis's disparity grows with range
  for (double range = 0.26; range < 0.6; range += 0.05) {
    double back = 0;
    ASSERT_TRUE(curve.RangeOf(curve.DisparityAt(range), &back));
    EXPECT_NEAR(back, range, 1e-9);
  }
  double outside = 0;
  EXPECT_FALSE(curve.RangeOf(curve.DisparityAt(0.9), &outside));
}

TEST(DisparityRangeCurve, FitRecoversAnExactCurve) {
  std::vector<Eigen::Vector2d> samples;
  for (double r = 0.2; r <= 0.9; r += 0.05) {
    samples.emplace_back(r, -4.0 + 9.0 / (r + 0.07));
  }
  const DisparityRangeCurve curve = FitDisparityRangeCurve(samples);
  EXPECT_NEAR(curve.a_px, -4.0, 1e-3);
  EXPECT_NEAR(curve.b_px_m, 9.0, 1e-3);
  EXPECT_NEAR(curve.c_m, 0.07, 1e-4);
}

TEST(DisparityRangeModel, ReadsTableYamlAndRejectsBadFiles) {
  const std::string folder = testing::TemporaryFolder("disparity-yaml");
  const std::string good = folder + "/table.yaml";
  std::ofstream(good) << "format: stripe-disparity/1\nmodel:\n"
                         "  type: inverse_range\n  a_px: -3.5\n"
                         "  b_px_m: 8.25\n  c_m: 0.05\n"
                         "valid_range_m: [0.2, 1.0]\ndisparity_std_px: 0.4\n";
  const DisparityRangeCurve curve = DisparityRangeModel::CurveFromYaml(good);
  EXPECT_DOUBLE_EQ(curve.a_px, -3.5);
  EXPECT_DOUBLE_EQ(curve.b_px_m, 8.25);
  EXPECT_DOUBLE_EQ(curve.c_m, 0.05);
  EXPECT_DOUBLE_EQ(curve.max_range_m, 1.0);
  EXPECT_DOUBLE_EQ(curve.sigma_px, 0.4);
  const std::string bad = folder + "/bad.yaml";
  std::ofstream(bad) << "model:\n  a_px: 1\n  b_px_m: x\n  c_m: 0\n";
  EXPECT_THROW(DisparityRangeModel::CurveFromYaml(bad), InputError);
  EXPECT_THROW(DisparityRangeModel::CurveFromYaml(folder + "/none.yaml"),
               InputError);
}

TEST(DisparityRangeModel, MeasuresTheRangeItsCurvePredicts) {
  // A curve made for this robot: the true triangulated wall distances at
  // the centre column, so the two models must agree there.
  const RecordedRun run = testing::MakeSampleRun(2);
  const auto triangulation = MakeRangeModel("triangulation", run, nullptr);
  const PinholeCamera& camera = run.camera.camera;
  const Horizon horizon = ComputeHorizon(camera, BaseFromCam(run));
  std::vector<Eigen::Vector2d> samples;
  for (double v = camera.height - 2; v > 0; v -= 2) {
    RangeMeasurement m;
    if (!triangulation->Measure(
            kJoints, kGround, Eigen::Vector2d(104, v), &m)) {
      continue;
    }
    samples.emplace_back(m.xy_in_base.norm(),
                         horizon.DistanceBelow(camera, {104, v}));
  }
  ASSERT_GT(samples.size(), 5u);
  const DisparityRangeCurve curve = FitDisparityRangeCurve(samples);
  const DisparityRangeModel model(camera, run.config.chain, curve);
  const Eigen::Vector2d& sample = samples[samples.size() / 2];
  double v = 0;  // the row of the middle sample
  for (double row = camera.height - 2; row > 0; row -= 2) {
    if (std::abs(horizon.DistanceBelow(camera, {104, row}) - sample.y()) <
        1e-9) {
      v = row;
    }
  }
  RangeMeasurement m;
  ASSERT_TRUE(model.Measure(kJoints, kGround, Eigen::Vector2d(104, v), &m));
  EXPECT_NEAR(m.xy_in_base.norm(), sample.x(), 0.01);
  EXPECT_GT(m.covariance.determinant(), 0);
}

TEST(MakeRangeModel, RejectsUnknownNames) {
  const RecordedRun run = testing::MakeSampleRun(2);
  EXPECT_THROW(MakeRangeModel("lidar", run, nullptr), std::invalid_argument);
  EXPECT_EQ(MakeRangeModel("disparity", run, nullptr)->Name(), "disparity");
}

}  // namespace
}  // namespace stripeslam
