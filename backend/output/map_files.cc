#include "backend/output/map_files.h"

#include "backend/output/text_format.h"

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <stdexcept>

namespace stripeslam {
namespace {

constexpr uint8_t kPgmOccupied = 0;
constexpr uint8_t kPgmFree = 254;
constexpr uint8_t kPgmUnknown = 205;

// Calls fn(image_row, image_column, grid_cell) for every pixel of `crop`,
// image row 0 at the top.
template <typename Fn>
void ForEachPixel(const MapCrop& crop, Fn&& fn) {
  const int width = crop.geometry.width_cells();
  const int height = crop.geometry.height_cells();
  for (int row = 0; row < height; ++row) {
    const int j = height - 1 - row;
    for (int i = 0; i < width; ++i) {
      fn(row, i, crop.first_cell_in_grid + Eigen::Vector2i(i, j));
    }
  }
}

}  // namespace

MapCrop CropToKnown(const OccupancyGrid& grid, int border_cells) {
  MapCrop crop;
  Eigen::Vector2i min_cell, max_cell;
  const GridGeometry& geometry = grid.geometry();
  if (!grid.KnownBounds(&min_cell, &max_cell)) {
    crop.geometry = GridGeometry(
        geometry.resolution_meters(), Eigen::Vector2d::Zero(), 1, 1);
    crop.first_cell_in_grid = geometry.CellIndexOf(Eigen::Vector2d::Zero());
    return crop;
  }
  const Eigen::Vector2i border(border_cells, border_cells);
  crop.first_cell_in_grid = min_cell - border;
  const Eigen::Vector2i size =
      max_cell - min_cell + 2 * border + Eigen::Vector2i::Ones();
  crop.geometry = GridGeometry(
      geometry.resolution_meters(),
      geometry.origin_in_world() +
          geometry.resolution_meters() * crop.first_cell_in_grid.cast<double>(),
      size.x(),
      size.y());
  return crop;
}

std::string FormatPgm(const OccupancyGrid& grid,
                      const MapCrop& crop,
                      const RosMapThresholds& thresholds) {
  char header[64];
  const int length = std::snprintf(header,
                                   sizeof(header),
                                   "P5\n%d %d\n255\n",
                                   crop.geometry.width_cells(),
                                   crop.geometry.height_cells());
  std::string out(header, length);
  const size_t start = out.size();
  out.resize(start + crop.geometry.num_cells(), static_cast<char>(kPgmUnknown));
  const int width = crop.geometry.width_cells();
  ForEachPixel(crop, [&](int row, int column, const Eigen::Vector2i& cell) {
    uint8_t value = kPgmUnknown;
    switch (grid.Classify(cell, thresholds.occupied, thresholds.free)) {
      case CellState::kOccupied:
        value = kPgmOccupied;
        break;
      case CellState::kFree:
        value = kPgmFree;
        break;
      case CellState::kUnknown:
        break;
    }
    out[start + static_cast<size_t>(row) * width + column] =
        static_cast<char>(value);
  });
  return out;
}

std::string FormatMapYaml(const MapCrop& crop,
                          const std::string& image_file_name,
                          const RosMapThresholds& thresholds) {
  const Eigen::Vector2d& origin = crop.geometry.origin_in_world();
  std::string out;
  out += "image: " + image_file_name + "\n";
  out +=
      "resolution: " + FormatDouble(crop.geometry.resolution_meters()) + "\n";
  out += "origin: [" + FormatDouble(origin.x()) + ", " +
         FormatDouble(origin.y()) + ", 0.0]\n";
  out += "negate: 0\n";
  out += "occupied_thresh: " + FormatDouble(thresholds.occupied) + "\n";
  out += "free_thresh: " + FormatDouble(thresholds.free) + "\n";
  out += "mode: trinary\n";
  return out;
}

double NiceScaleBarMeters(double max_meters) {
  if (!(max_meters > 0)) return 1.0;
  const double decade = std::pow(10.0, std::floor(std::log10(max_meters)));
  for (double step : {5.0, 2.0, 1.0}) {
    if (step * decade <= max_meters * (1 + 1e-12)) return step * decade;
  }
  return decade;
}

std::string RenderMapPng(const OccupancyGrid& grid,
                         const MapCrop& crop,
                         const std::vector<StampedPose>& smoothed,
                         const std::vector<StampedPose>& initial,
                         int min_size_pixels) {
  const int width = crop.geometry.width_cells();
  const int height = crop.geometry.height_cells();
  cv::Mat grey(height, width, CV_8UC1);
  ForEachPixel(crop, [&](int row, int column, const Eigen::Vector2i& cell) {
    // Known cells shade with the probability; unknown is flat mid grey.
    grey.at<uint8_t>(row, column) =
        grid.IsKnown(cell) ? static_cast<uint8_t>(std::lround(
                                 255.0 * (1.0 - grid.Probability(cell))))
                           : 205;
  });
  const int longer = std::max(width, height);
  const int scale =
      std::clamp((std::max(min_size_pixels, 1) + longer - 1) / longer, 1, 8);
  cv::Mat image;
  cv::cvtColor(grey, image, cv::COLOR_GRAY2BGR);
  if (scale > 1) {
    cv::resize(image, image, cv::Size(), scale, scale, cv::INTER_NEAREST);
  }
  // Lines are drawn with 4 bits of sub-pixel precision.
  constexpr int kShift = 4;
  const double pixels_per_meter = scale / crop.geometry.resolution_meters();
  const Eigen::Vector2d origin = crop.geometry.origin_in_world();
  auto to_pixel = [&](const SE2d& pose) {
    const double column = (pose.x - origin.x()) * pixels_per_meter;
    const double row = image.rows - (pose.y - origin.y()) * pixels_per_meter;
    return cv::Point(static_cast<int>(std::lround(column * (1 << kShift))),
                     static_cast<int>(std::lround(row * (1 << kShift))));
  };
  auto polyline = [&](const std::vector<StampedPose>& poses) {
    std::vector<cv::Point> points;
    points.reserve(poses.size());
    for (const StampedPose& pose : poses) {
      if (std::isfinite(pose.world_from_base.x) &&
          std::isfinite(pose.world_from_base.y)) {
        points.push_back(to_pixel(pose.world_from_base));
      }
    }
    return points;
  };
  const int line_width = std::max(1, scale / 2 + 1);
  const std::vector<cv::Point> initial_points = polyline(initial);
  if (initial_points.size() >= 2) {
    // Faint: drawn on a copy and blended in at 35 %.
    cv::Mat overlay = image.clone();
    cv::polylines(overlay,
                  initial_points,
                  false,
                  cv::Scalar(0, 140, 255),
                  line_width,
                  cv::LINE_AA,
                  kShift);
    cv::addWeighted(overlay, 0.35, image, 0.65, 0.0, image);
  }
  const std::vector<cv::Point> smoothed_points = polyline(smoothed);
  if (smoothed_points.size() >= 2) {
    cv::polylines(image,
                  smoothed_points,
                  false,
                  cv::Scalar(200, 60, 0),
                  line_width,
                  cv::LINE_AA,
                  kShift);
  }
  if (!smoothed_points.empty()) {
    cv::circle(image,
               smoothed_points.front(),
               (3 + line_width) << kShift,
               cv::Scalar(0, 160, 0),
               cv::FILLED,
               cv::LINE_AA,
               kShift);
    cv::circle(image,
               smoothed_points.back(),
               (3 + line_width) << kShift,
               cv::Scalar(0, 0, 210),
               cv::FILLED,
               cv::LINE_AA,
               kShift);
  }
  // Scale bar, bottom left, about a fifth of the image wide.
  const double bar_meters =
      NiceScaleBarMeters(0.2 * image.cols / pixels_per_meter);
  const int bar_pixels =
      std::max(1, static_cast<int>(std::lround(bar_meters * pixels_per_meter)));
  const std::string label = FormatDouble(bar_meters) + " m";
  const double font_scale = std::clamp(image.cols / 1200.0, 0.4, 1.2);
  int baseline = 0;
  const cv::Size text = cv::getTextSize(
      label, cv::FONT_HERSHEY_SIMPLEX, font_scale, 1, &baseline);
  const int margin = 8;
  const int bar_height = 5;
  const cv::Point box_min(
      margin, image.rows - margin - text.height - bar_height - 3 * margin);
  const cv::Point box_max(
      margin + std::max(bar_pixels, text.width) + 2 * margin,
      image.rows - margin);
  cv::rectangle(image, box_min, box_max, cv::Scalar(255, 255, 255), cv::FILLED);
  const cv::Point bar_min(box_min.x + margin, box_max.y - margin - bar_height);
  cv::rectangle(image,
                bar_min,
                bar_min + cv::Point(bar_pixels - 1, bar_height),
                cv::Scalar(0, 0, 0),
                cv::FILLED);
  cv::putText(image,
              label,
              cv::Point(bar_min.x, bar_min.y - margin / 2),
              cv::FONT_HERSHEY_SIMPLEX,
              font_scale,
              cv::Scalar(0, 0, 0),
              1,
              cv::LINE_AA);
  std::vector<uchar> png;
  if (!cv::imencode(".png", image, png)) {
    throw std::runtime_error("could not encode map.png");
  }
  return std::string(png.begin(), png.end());
}

}  // namespace stripeslam
