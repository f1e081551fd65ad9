#include "tests/support/sample_run.h"

#include <opencv2/imgcodecs.hpp>

#include <filesystem>
#include <unistd.h>

namespace stripeslam::testing {

RecordedRun MakeSampleRun(int num_frames) {
  RecordedRun run;
  run.config.name = "sample";
  run.config.robot = "ers7";
  run.config.body = {0.18, 0.0, 0.0};
  std::vector<ChainLink> links(4);
  links[0] = {"head_tilt", true, {0.067, 0, 0.110}, {0, 0, 0}, {0, 1, 0}};
  links[1] = {"head_pan", true, {0, 0, 0}, {0, 0, 0}, {0, 0, 1}};
  links[2] = {"head_nod", true, {0, 0, 0.080}, {0, 0, 0}, {0, 1, 0}};
  links[3] = {
      "cam0", false, {0.081, 0, -0.015}, {-kPi / 2, 0, -kPi / 2}, {0, 0, 1}};
  run.config.chain = KinematicChain(links);
  run.camera.rate_hz = 15;
  PinholeCamera& c = run.camera.camera;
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
  run.laser.plane.normal = Eigen::Vector3d(0.0, -0.9976, 0.0698).normalized();
  run.laser.plane.d = 0.035;
  const int64_t frame_period = 66666667;
  for (int i = 0; i < num_frames; ++i) {
    run.frames.push_back(
        {1000000000 + i * frame_period, "frame" + std::to_string(i) + ".png"});
  }
  const int samples = 2 * num_frames + 2;
  const auto series = [&](std::vector<std::string> columns) {
    TimeSeries s;
    s.columns = std::move(columns);
    s.values = Eigen::MatrixXd::Zero(samples, s.num_columns());
    for (int i = 0; i < samples; ++i) {
      s.timestamps_ns.push_back(1000000000 - frame_period +
                                i * frame_period / 2);
    }
    return s;
  };
  run.joints = series({"head_tilt", "head_pan", "head_nod"});
  run.joints.values.col(0).setConstant(-0.5);
  for (int i = 0; i < samples; ++i) run.joints.values(i, 1) = 0.01 * i;
  run.ground = series({"body_height", "body_pitch", "body_roll"});
  run.ground->values.col(0).setConstant(0.18);
  run.commands = series({"v", "omega"});
  run.commands->values.col(0).setConstant(0.1);
  run.groundtruth = series({"x", "y", "theta"});
  for (int i = 0; i < samples; ++i) run.groundtruth->values(i, 0) = 0.0064 * i;
  run.walls.emplace_back(0, 0.3, 5, 0.3);
  run.walls.emplace_back(0, -0.3, 5, -0.3);
  return run;
}

std::string WriteSampleRun(const std::string& folder, int num_frames) {
  const RecordedRun run = MakeSampleRun(num_frames);
  WriteRecordedRun(run, folder);
  const cv::Mat image(16, 16, CV_8UC3, cv::Scalar(20, 30, 200));
  for (const auto& frame : run.frames) {
    cv::imwrite(folder + "/cam0/data/" + frame.filename, image);
  }
  return folder;
}

std::string TemporaryFolder(const std::string& name) {
  // One folder per process: ctest runs the tests of one binary in
  // parallel processes, and a shared name let one test wipe another's files.
  const auto path =
      std::filesystem::temp_directory_path() /
      ("stripeslam-test-" + std::to_string(::getpid()) + "-" + name);
  std::filesystem::remove_all(path);
  std::filesystem::create_directories(path);
  return path.string();
}

}  // namespace stripeslam::testing
