#include "backend/report/html_report.h"

#include "backend/map/occupancy_grid.h"
#include "backend/output/map_files.h"
#include "frontend/io/atomic_file.h"

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <limits>
#include <sstream>
#include <vector>

namespace stripeslam {
namespace {

const cv::Scalar kWhite(255, 255, 255);
const cv::Scalar kAxisGrey(90, 90, 90);
const cv::Scalar kGridGrey(225, 225, 225);
const cv::Scalar kInitialOrange(30, 140, 240);
const cv::Scalar kSmoothedBlue(180, 90, 20);

std::string FormatNumber(double value) {
  char text[32];
  std::snprintf(text, sizeof(text), "%.6g", value);
  return text;
}

std::string PngDataUri(const cv::Mat& image) {
  std::vector<unsigned char> png;
  if (image.empty() || !cv::imencode(".png", image, png)) return "";
  return "data:image/png;base64," +
         Base64Encode(std::string(png.begin(), png.end()));
}

std::string ImageTag(const cv::Mat& image, const std::string& alt) {
  const std::string uri = PngDataUri(image);
  if (uri.empty()) return "<p class=\"missing\">could not encode image</p>\n";
  return "<img src=\"" + uri + "\" alt=\"" + HtmlEscape(alt) + "\" width=\"" +
         std::to_string(image.cols) + "\" height=\"" +
         std::to_string(image.rows) + "\">\n";
}

// Maps world metres into a canvas with equal scale on both axes, y up.
struct PlotFrame {
  double min_x = 0, min_y = 0, scale = 1;
  int margin = 40, height = 0;
  cv::Point ToPixel(const Eigen::Vector2d& p) const {
    return cv::Point(
        static_cast<int>(std::lround(margin + (p.x() - min_x) * scale)),
        static_cast<int>(
            std::lround(height - margin - (p.y() - min_y) * scale)));
  }
};

void DrawPath(const std::vector<StampedPose>& poses,
              const PlotFrame& frame,
              const cv::Scalar& color,
              int thickness,
              cv::Mat* canvas) {
  std::vector<cv::Point> points;
  points.reserve(poses.size());
  for (const StampedPose& pose : poses) {
    const Eigen::Vector2d t = pose.world_from_base.translation();
    if (t.allFinite()) points.push_back(frame.ToPixel(t));
  }
  if (points.empty()) return;
  cv::polylines(*canvas, points, false, color, thickness, cv::LINE_AA);
  cv::circle(*canvas, points.front(), 5, color, cv::FILLED, cv::LINE_AA);
  cv::rectangle(*canvas,
                points.back() - cv::Point(4, 4),
                points.back() + cv::Point(4, 4),
                color,
                cv::FILLED);
}

// Initial (odometry) and smoothed trajectories on one metric plot, with a
// scale bar and a legend.
cv::Mat RenderTrajectoryPlot(const std::vector<StampedPose>& initial,
                             const std::vector<StampedPose>& smoothed) {
  const int width = 720, height = 540;
  cv::Mat canvas(height, width, CV_8UC3, kWhite);
  double min_x = std::numeric_limits<double>::infinity(), min_y = min_x;
  double max_x = -min_x, max_y = -min_x;
  for (const auto* poses : {&initial, &smoothed}) {
    for (const StampedPose& pose : *poses) {
      const Eigen::Vector2d t = pose.world_from_base.translation();
      if (!t.allFinite()) continue;
      min_x = std::min(min_x, t.x());
      max_x = std::max(max_x, t.x());
      min_y = std::min(min_y, t.y());
      max_y = std::max(max_y, t.y());
    }
  }
  if (!(max_x >= min_x)) {  // no finite pose at all
    cv::putText(canvas,
                "no poses",
                cv::Point(20, 40),
                cv::FONT_HERSHEY_SIMPLEX,
                0.8,
                kAxisGrey,
                2,
                cv::LINE_AA);
    return canvas;
  }
  PlotFrame frame;
  frame.height = height;
  const double span = std::max({max_x - min_x, max_y - min_y, 1e-3});
  frame.scale = std::min(
      (width - 2.0 * frame.margin) / std::max(max_x - min_x, 1e-3 * span),
      (height - 2.0 * frame.margin) / std::max(max_y - min_y, 1e-3 * span));
  frame.scale = std::min(frame.scale, 1e6);
  // Centre the drawing in the canvas.
  frame.min_x =
      min_x -
      ((width - 2.0 * frame.margin) / frame.scale - (max_x - min_x)) / 2;
  frame.min_y =
      min_y -
      ((height - 2.0 * frame.margin) / frame.scale - (max_y - min_y)) / 2;
  cv::rectangle(canvas,
                cv::Point(frame.margin, frame.margin),
                cv::Point(width - frame.margin, height - frame.margin),
                kGridGrey,
                1);
  DrawPath(initial, frame, kInitialOrange, 1, &canvas);
  DrawPath(smoothed, frame, kSmoothedBlue, 2, &canvas);

  // Scale bar: 1, 2 or 5 x 10^k m, at most a quarter of the width.
  const double bar_meters =
      NiceScaleBarMeters((width - 2.0 * frame.margin) / 4 / frame.scale);
  const int bar_pixels =
      static_cast<int>(std::lround(bar_meters * frame.scale));
  const cv::Point bar_start(frame.margin, height - frame.margin / 2);
  cv::line(
      canvas, bar_start, bar_start + cv::Point(bar_pixels, 0), kAxisGrey, 3);
  cv::putText(canvas,
              FormatNumber(bar_meters) + " m",
              bar_start + cv::Point(bar_pixels + 8, 5),
              cv::FONT_HERSHEY_SIMPLEX,
              0.5,
              kAxisGrey,
              1,
              cv::LINE_AA);
  cv::putText(canvas,
              "initial (odometry)",
              cv::Point(frame.margin, 25),
              cv::FONT_HERSHEY_SIMPLEX,
              0.55,
              kInitialOrange,
              1,
              cv::LINE_AA);
  cv::putText(canvas,
              "smoothed",
              cv::Point(frame.margin + 200, 25),
              cv::FONT_HERSHEY_SIMPLEX,
              0.55,
              kSmoothedBlue,
              2,
              cv::LINE_AA);
  return canvas;
}

// A histogram of normalized residuals over [-5, 5] (outside counted in the
// end bins) with the standard normal density for comparison.
cv::Mat RenderHistogram(const std::vector<double>& values) {
  const int width = 420, height = 240, margin = 30, bins = 40;
  const double limit = 5.0;
  cv::Mat canvas(height, width, CV_8UC3, kWhite);
  std::vector<int> counts(bins, 0);
  for (double value : values) {
    const double clamped = std::clamp(value, -limit, limit);
    const int bin = std::min(
        bins - 1, static_cast<int>((clamped + limit) / (2 * limit) * bins));
    ++counts[bin];
  }
  const int max_count =
      std::max(1, *std::max_element(counts.begin(), counts.end()));
  const double bin_width = (width - 2.0 * margin) / bins;
  const double plot_height = height - 2.0 * margin;
  const double n = static_cast<double>(values.size());
  // Expected count per bin under N(0, 1), scaled like the bars.
  const double density_peak = n * (2 * limit / bins) / std::sqrt(2 * M_PI);
  const double y_scale =
      plot_height / std::max<double>(max_count, density_peak);
  for (int i = 0; i < bins; ++i) {
    const int x0 = static_cast<int>(margin + i * bin_width);
    const int x1 = static_cast<int>(margin + (i + 1) * bin_width) - 1;
    const int y0 = static_cast<int>(height - margin - counts[i] * y_scale);
    cv::rectangle(canvas,
                  cv::Point(x0, y0),
                  cv::Point(x1, height - margin),
                  kSmoothedBlue,
                  cv::FILLED);
  }
  std::vector<cv::Point> curve;
  for (int px = 0; px <= width - 2 * margin; px += 2) {
    const double r = -limit + 2 * limit * px / (width - 2.0 * margin);
    const double expected = density_peak * std::exp(-0.5 * r * r);
    curve.emplace_back(margin + px,
                       static_cast<int>(height - margin - expected * y_scale));
  }
  cv::polylines(canvas, curve, false, kInitialOrange, 2, cv::LINE_AA);
  cv::line(canvas,
           cv::Point(margin, height - margin),
           cv::Point(width - margin, height - margin),
           kAxisGrey,
           1);
  for (int tick = -5; tick <= 5; tick += 5) {
    const int x = static_cast<int>(margin + (tick + limit) / (2 * limit) *
                                                (width - 2.0 * margin));
    cv::putText(canvas,
                std::to_string(tick),
                cv::Point(x - 6, height - 10),
                cv::FONT_HERSHEY_SIMPLEX,
                0.45,
                kAxisGrey,
                1,
                cv::LINE_AA);
  }
  return canvas;
}

void AppendRow(std::ostringstream& html,
               const std::vector<std::string>& cells,
               const char* tag = "td") {
  html << "<tr>";
  for (const std::string& cell : cells) {
    html << "<" << tag << ">" << cell << "</" << tag << ">";
  }
  html << "</tr>\n";
}

std::string JsonScalarText(const nlohmann::json& value) {
  if (value.is_string()) return HtmlEscape(value.get<std::string>());
  if (value.is_number_float()) return FormatNumber(value.get<double>());
  return HtmlEscape(value.dump());
}

// Every scalar of the report as dotted-key rows; long arrays summarized.
void FlattenReport(const nlohmann::json& value,
                   const std::string& prefix,
                   std::ostringstream& html) {
  if (value.is_object()) {
    for (auto it = value.begin(); it != value.end(); ++it) {
      if (prefix.empty() && (it.key() == "residuals" || it.key() == "seconds" ||
                             it.key() == "timings")) {
        continue;  // drawn in their own sections
      }
      FlattenReport(it.value(),
                    prefix.empty() ? it.key() : prefix + "." + it.key(),
                    html);
    }
  } else if (value.is_array() && value.size() > 8) {
    AppendRow(
        html,
        {HtmlEscape(prefix), "[" + std::to_string(value.size()) + " values]"});
  } else if (value.is_array()) {
    std::string text;
    for (const auto& item : value) {
      text += (text.empty() ? "" : ", ") + (item.is_primitive()
                                                ? JsonScalarText(item)
                                                : HtmlEscape(item.dump()));
    }
    AppendRow(html, {HtmlEscape(prefix), "[" + text + "]"});
  } else {
    AppendRow(html, {HtmlEscape(prefix), JsonScalarText(value)});
  }
}

std::string YamlValueText(const YAML::Node& node) {
  if (!node) return "";
  if (node.IsScalar()) return HtmlEscape(node.Scalar());
  if (node.IsSequence()) {
    std::string text;
    for (const auto& item : node) {
      text += (text.empty() ? "" : ", ") + YamlValueText(item);
    }
    return "[" + text + "]";
  }
  std::ostringstream out;
  out << node;
  return HtmlEscape(out.str());
}

// The standard deviation that belongs to `key` of a calibration section.
YAML::Node StdFor(const YAML::Node& section,
                  const std::string& key,
                  int index_in_section) {
  if (key == "xyz") return section["std_xyz"];
  if (key == "rpy") return section["std_rpy"];
  const YAML::Node std_node = section["std"];
  if (!std_node) return {};
  if (key == "plane") return std_node;  // tilt a, tilt b [rad], d [m]
  if (std_node.IsSequence() && index_in_section >= 0 &&
      index_in_section < static_cast<int>(std_node.size())) {
    return std_node[index_in_section];
  }
  return {};
}

// The calibration sections as a table: value, prior, standard deviation.
void AppendCalibration(const std::string& yaml_text, std::ostringstream& html) {
  YAML::Node root;
  try {
    root = YAML::Load(yaml_text);
  } catch (const YAML::Exception& e) {
    html << "<p class=\"missing\">calibration.yaml does not parse ("
         << HtmlEscape(e.what()) << "); its text:</p>\n";
  }
  if (root && root.IsMap()) {
    html << "<table>\n";
    AppendRow(html, {"parameter", "after", "before (prior)", "std"}, "th");
    for (const auto& section : root) {
      const std::string name = section.first.Scalar();
      if (!section.second.IsMap()) {
        if (name != "format") {
          AppendRow(html,
                    {HtmlEscape(name), YamlValueText(section.second), "", ""});
        }
        continue;
      }
      const YAML::Node prior = section.second["prior"];
      int index = 0;
      for (const auto& item : section.second) {
        const std::string key = item.first.Scalar();
        if (key == "prior" || key == "frame" || key.rfind("std", 0) == 0) {
          continue;
        }
        const YAML::Node std_node = StdFor(section.second, key, index++);
        AppendRow(html,
                  {HtmlEscape(name + "." + key),
                   YamlValueText(item.second),
                   prior && prior.IsMap() ? YamlValueText(prior[key]) : "",
                   YamlValueText(std_node)});
      }
    }
    html << "</table>\n";
  }
  html << "<details><summary>calibration.yaml</summary><pre>"
       << HtmlEscape(yaml_text) << "</pre></details>\n";
}

cv::Mat MapImage(const SmoothingResult& result,
                 const HtmlReportInputs& extra,
                 std::string* why_not) {
  if (extra.map_image && !extra.map_image->empty()) return *extra.map_image;
  if (result.scans.empty()) {
    *why_not = "no scans in the result";
    return {};
  }
  try {
    const OccupancyGrid grid = BuildOccupancyGrid(result, extra.map_options);
    const MapCrop crop = CropToKnown(grid, /*border_cells=*/5);
    const std::string png = RenderMapPng(grid,
                                         crop,
                                         result.trajectory,
                                         result.initial_trajectory,
                                         /*min_size_pixels=*/600);
    return cv::imdecode(std::vector<unsigned char>(png.begin(), png.end()),
                        cv::IMREAD_COLOR);
  } catch (const std::exception& e) {
    *why_not = std::string("the map could not be built: ") + e.what();
    return {};
  }
}

const nlohmann::json* FindTimings(const nlohmann::json& report) {
  for (const char* key : {"seconds", "timings"}) {
    if (report.is_object() && report.contains(key) && report[key].is_object()) {
      return &report[key];
    }
  }
  return nullptr;
}

}  // namespace

std::string Base64Encode(const std::string& bytes) {
  static const char kAlphabet[] =
      "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  std::string out;
  out.reserve((bytes.size() + 2) / 3 * 4);
  size_t i = 0;
  for (; i + 2 < bytes.size(); i += 3) {
    const uint32_t word = (uint32_t(uint8_t(bytes[i])) << 16) |
                          (uint32_t(uint8_t(bytes[i + 1])) << 8) |
                          uint32_t(uint8_t(bytes[i + 2]));
    out += kAlphabet[(word >> 18) & 63];
    out += kAlphabet[(word >> 12) & 63];
    out += kAlphabet[(word >> 6) & 63];
    out += kAlphabet[word & 63];
  }
  const size_t rest = bytes.size() - i;
  if (rest > 0) {
    uint32_t word = uint32_t(uint8_t(bytes[i])) << 16;
    if (rest == 2) word |= uint32_t(uint8_t(bytes[i + 1])) << 8;
    out += kAlphabet[(word >> 18) & 63];
    out += kAlphabet[(word >> 12) & 63];
    out += rest == 2 ? kAlphabet[(word >> 6) & 63] : '=';
    out += '=';
  }
  return out;
}

std::string HtmlEscape(const std::string& text) {
  std::string out;
  out.reserve(text.size());
  for (char c : text) {
    switch (c) {
      case '&':
        out += "&amp;";
        break;
      case '<':
        out += "&lt;";
        break;
      case '>':
        out += "&gt;";
        break;
      case '"':
        out += "&quot;";
        break;
      case '\'':
        out += "&#39;";
        break;
      default:
        out += c;
    }
  }
  return out;
}

std::string RenderHtmlReport(const SmoothingResult& result,
                             const HtmlReportInputs& extra) {
  std::ostringstream html;
  html
      << "<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta "
         "charset=\"utf-8\">\n"
      << "<title>" << HtmlEscape(extra.title) << "</title>\n"
      << "<style>\n"
         "body{font-family:sans-serif;margin:2em;color:#222;max-width:1100px}\n"
         "h1{font-size:1.5em}h2{font-size:1.2em;border-bottom:1px solid #ccc}\n"
         "table{border-collapse:collapse;margin:0.5em 0}\n"
         "td,th{border:1px solid #ddd;padding:2px 8px;text-align:left;"
         "font-size:0.9em}\n"
         "th{background:#f3f3f3}.missing{color:#a33}\n"
         ".bar{background:#1f5ab4;height:0.8em;display:inline-block}\n"
         ".hist{display:inline-block;margin:0 1em 1em 0}\n"
         "img{border:1px solid #ccc;max-width:100%;height:auto}\n"
         "pre{background:#f7f7f7;padding:0.5em;overflow:auto}\n"
         "</style>\n</head>\n<body>\n";
  html << "<h1>" << HtmlEscape(extra.title) << "</h1>\n<p>input: <code>"
       << HtmlEscape(result.input) << "</code></p>\n";

  // Counts straight from the result, then everything report.json says.
  int loop_edges = 0;
  for (const PoseGraphEdge& edge : result.graph.edges) {
    loop_edges += edge.loop_closure;
  }
  html << "<h2>Counts</h2>\n<table>\n";
  AppendRow(html,
            {"trajectory poses", std::to_string(result.trajectory.size())});
  AppendRow(
      html,
      {"initial poses", std::to_string(result.initial_trajectory.size())});
  AppendRow(html, {"scans", std::to_string(result.scans.size())});
  AppendRow(html,
            {"graph vertices", std::to_string(result.graph.vertices.size())});
  AppendRow(html, {"graph edges", std::to_string(result.graph.edges.size())});
  AppendRow(html, {"of which loop closures", std::to_string(loop_edges)});
  html << "</table>\n";

  html << "<h2>Map</h2>\n";
  std::string why_no_map;
  const cv::Mat map = MapImage(result, extra, &why_no_map);
  if (map.empty()) {
    html << "<p class=\"missing\">no map: " << HtmlEscape(why_no_map)
         << "</p>\n";
  } else {
    html << ImageTag(map, "occupancy map");
  }

  html << "<h2>Trajectory before and after smoothing</h2>\n"
       << ImageTag(RenderTrajectoryPlot(result.initial_trajectory,
                                        result.trajectory),
                   "trajectory before and after smoothing");

  html << "<h2>Normalized residuals by factor type</h2>\n";
  const nlohmann::json& report = result.report;
  bool any_histogram = false;
  if (report.is_object() && report.contains("residuals") &&
      report["residuals"].is_object()) {
    for (auto it = report["residuals"].begin(); it != report["residuals"].end();
         ++it) {
      if (!it.value().is_array()) continue;
      std::vector<double> values;
      for (const auto& item : it.value()) {
        if (item.is_number()) values.push_back(item.get<double>());
      }
      double sum_squares = 0;
      for (double value : values) sum_squares += value * value;
      html << "<div class=\"hist\"><b>" << HtmlEscape(it.key()) << "</b> ("
           << values.size() << " residuals, RMS "
           << FormatNumber(
                  values.empty() ? 0.0 : std::sqrt(sum_squares / values.size()))
           << "; curve: N(0,1))<br>\n"
           << ImageTag(RenderHistogram(values), "residuals " + it.key())
           << "</div>\n";
      any_histogram = true;
    }
  }
  if (!any_histogram) html << "<p class=\"missing\">not recorded</p>\n";

  html << "<h2>Calibration</h2>\n";
  if (result.calibration_yaml) {
    AppendCalibration(*result.calibration_yaml, html);
  } else {
    html << "<p>none (the input has no camera)</p>\n";
  }

  html << "<h2>Time per stage</h2>\n";
  if (const nlohmann::json* timings = FindTimings(report)) {
    double longest = 0;
    for (const auto& item : *timings) {
      if (item.is_number()) longest = std::max(longest, item.get<double>());
    }
    html << "<table>\n";
    AppendRow(html, {"stage", "seconds", ""}, "th");
    for (auto it = timings->begin(); it != timings->end(); ++it) {
      if (!it.value().is_number()) continue;
      const double seconds = it.value().get<double>();
      const int percent =
          longest > 0 ? static_cast<int>(std::lround(100 * seconds / longest))
                      : 0;
      AppendRow(html,
                {HtmlEscape(it.key()),
                 FormatNumber(seconds),
                 "<span class=\"bar\" style=\"width:" +
                     std::to_string(2 * percent) + "px\"></span>"});
    }
    html << "</table>\n";
  } else {
    html << "<p class=\"missing\">not recorded</p>\n";
  }

  html << "<h2>report.json</h2>\n<table>\n";
  FlattenReport(report, "", html);
  html << "</table>\n</body>\n</html>\n";
  return html.str();
}

std::string WriteHtmlReport(const SmoothingResult& result,
                            const std::string& out_dir,
                            const HtmlReportInputs& extra) {
  MakeDirectories(out_dir);
  const std::string path =
      (std::filesystem::path(out_dir) / "report.html").string();
  WriteFileAtomically(path, RenderHtmlReport(result, extra));
  return path;
}

}  // namespace stripeslam
