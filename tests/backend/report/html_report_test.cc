#include "backend/report/html_report.h"

#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <regex>
#include <sstream>

namespace stripeslam {
namespace {

// A square room seen from a robot driving a circle, with a drifting
// odometry, residuals of two factor kinds, timings and a calibration.
SmoothingResult MakeResult() {
  SmoothingResult result;
  result.input = "synthetic <room>";
  for (int i = 0; i < 60; ++i) {
    const double a = 2 * M_PI * i / 60;
    StampedPose pose;
    pose.timestamp_ns = int64_t{100000000} * i;
    pose.world_from_base = SE2d(std::cos(a), std::sin(a), a + M_PI / 2);
    result.trajectory.push_back(pose);
    StampedPose drifted = pose;
    drifted.world_from_base = SE2d(1.05 * std::cos(a),
                                   1.05 * std::sin(a) + 0.004 * i,
                                   a + M_PI / 2 + 0.002 * i);
    result.initial_trajectory.push_back(drifted);
    MapScan scan;
    scan.timestamp_ns = pose.timestamp_ns;
    scan.world_from_base = pose.world_from_base;
    for (int k = 0; k < 90; ++k) {
      // Points on the walls x, y = +-3 m, expressed in base.
      const double b = 2 * M_PI * k / 90;
      const Eigen::Vector2d dir(std::cos(b), std::sin(b));
      const double t = 3.0 / std::max(std::abs(dir.x()), std::abs(dir.y()));
      const Eigen::Vector2d in_world = t * dir;
      scan.hits_in_base.push_back(
          (pose.world_from_base.inverse() * in_world).cast<float>());
    }
    result.scans.push_back(scan);
  }
  nlohmann::json residuals = nlohmann::json::array();
  for (int i = 0; i < 500; ++i) residuals.push_back(std::sin(i * 1.7) * 2.0);
  result.report["residuals"]["odometry"] = residuals;
  result.report["residuals"]["point_to_line"] = {0.1, -0.3, 0.7, 4.0, -9.0};
  result.report["seconds"] = {{"frontend", 1.25}, {"solve", 3.5}};
  result.report["counts"] = {{"frames", 60}, {"bad_frames", 2}};
  result.calibration_yaml =
      "format: stripe-calibration/1\n"
      "laser_plane:\n  frame: cam0\n  plane: [0, -0.7071, 0.7071, -0.05]\n"
      "  std: [0.01, 0.02, 0.001]\n"
      "  prior:\n    plane: [0, -0.70, 0.714, -0.048]\n"
      "ground_bias:\n  body_height: 0.001\n  body_pitch: 0.02\n  body_roll: 0\n"
      "  std: [0.002, 0.003, 0.004]\n"
      "constrained_by_data: [laser_plane]\n";
  return result;
}

int CountOf(const std::string& text, const std::string& what) {
  int count = 0;
  for (size_t at = text.find(what); at != std::string::npos;
       at = text.find(what, at + 1)) {
    ++count;
  }
  return count;
}

TEST(Base64Test, MatchesRfc4648Vectors) {
  EXPECT_EQ(Base64Encode(""), "");
  EXPECT_EQ(Base64Encode("f"), "Zg==");
  EXPECT_EQ(Base64Encode("fo"), "Zm8=");
  EXPECT_EQ(Base64Encode("foo"), "Zm9v");
  EXPECT_EQ(Base64Encode("foobar"), "Zm9vYmFy");
  EXPECT_EQ(Base64Encode(std::string("\xff\x00\x80", 3)), "/wCA");
}

TEST(HtmlReportTest, IsSelfContainedWithEverySection) {
  const std::string html = RenderHtmlReport(MakeResult());
  // Map, trajectory, two histograms; every one an embedded PNG.
  EXPECT_EQ(CountOf(html, "<img "), 4);
  EXPECT_EQ(CountOf(html, "src=\"data:image/png;base64,"), 4);
  EXPECT_EQ(CountOf(html, "<script"), 0);
  EXPECT_EQ(CountOf(html, "http://") + CountOf(html, "https://"), 0);
  EXPECT_EQ(CountOf(html, "<link"), 0);
  EXPECT_NE(html.find("synthetic &lt;room&gt;"), std::string::npos);
  EXPECT_NE(html.find("point_to_line"), std::string::npos);
  EXPECT_NE(html.find("solve"), std::string::npos);
  EXPECT_NE(html.find("laser_plane.plane"), std::string::npos);
  EXPECT_NE(html.find("0.01, 0.02, 0.001"), std::string::npos);  // its std
  EXPECT_NE(html.find("counts.bad_frames"), std::string::npos);
  EXPECT_EQ(CountOf(html, "not recorded"), 0);
}

TEST(HtmlReportTest, SaysWhatIsMissing) {
  SmoothingResult empty;
  const std::string html = RenderHtmlReport(empty);
  EXPECT_EQ(CountOf(html, "not recorded"), 2);  // residuals, timings
  EXPECT_NE(html.find("no map"), std::string::npos);
  EXPECT_EQ(CountOf(html, "<img "), 1);  // the (empty) trajectory plot
}

TEST(HtmlReportTest, UsesAGivenMapImage) {
  HtmlReportInputs extra;
  extra.map_image = cv::Mat(30, 40, CV_8UC3, cv::Scalar(10, 200, 30));
  const std::string html = RenderHtmlReport(SmoothingResult(), extra);
  EXPECT_NE(html.find("width=\"40\" height=\"30\""), std::string::npos);
}

// Opens the page in headless Chromium; a script added to a copy of the
// page records whether every image decoded.
TEST(HtmlReportTest, EveryImageDecodesInABrowser) {
  const char* chromium = "/usr/bin/chromium";
  if (!std::filesystem::exists(chromium)) {
    GTEST_SKIP() << chromium << " not installed (scripts/install-deps adds it)";
  }
  const std::filesystem::path folder =
      std::filesystem::temp_directory_path() / "stripeslam_html_report_test";
  std::filesystem::remove_all(folder);
  std::filesystem::create_directories(folder / "profile");
  const std::string page_path = WriteHtmlReport(MakeResult(), folder.string());
  std::string html;
  {
    std::ifstream in(page_path);
    std::stringstream buffer;
    buffer << in.rdbuf();
    html = buffer.str();
  }
  const std::string probe =
      "<script>window.addEventListener('load',()=>{const i=[...document."
      "images];const ok=i.filter(x=>x.complete&&x.naturalWidth>0).length;"
      "document.body.dataset.images=i.length+'-'+(ok===i.length?'ok':'bad');"
      "});</script>\n";
  html.insert(html.rfind("</body>"), probe);
  const std::filesystem::path probed = folder / "probed.html";
  std::ofstream(probed) << html;

  const std::string command =
      std::string(chromium) +
      " --headless --no-sandbox --disable-gpu --disable-quic --no-first-run"
      " --disable-background-networking --disable-component-update"
      " --disable-sync --virtual-time-budget=5000 --user-data-dir=" +
      (folder / "profile").string() + " --dump-dom file://" + probed.string() +
      " 2>/dev/null";
  FILE* pipe = popen(command.c_str(), "r");
  ASSERT_NE(pipe, nullptr);
  std::string dom;
  std::array<char, 4096> chunk;
  size_t n = 0;
  while ((n = fread(chunk.data(), 1, chunk.size(), pipe)) > 0) {
    dom.append(chunk.data(), n);
  }
  const int status = pclose(pipe);
  ASSERT_EQ(status, 0) << "chromium failed: " << command;
  EXPECT_NE(dom.find("data-images=\"4-ok\""), std::string::npos)
      << "images did not all decode; body: "
      << dom.substr(0, std::min<size_t>(dom.size(), 300));
  std::filesystem::remove_all(folder);
}

}  // namespace
}  // namespace stripeslam
