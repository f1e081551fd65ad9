#include "backend/map/occupancy_grid.h"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <limits>
#include <sstream>
#include <stdexcept>
#include <string>

namespace stripeslam {
namespace {

bool IsFinite(const Eigen::Vector2d& p) {
  return std::isfinite(p.x()) && std::isfinite(p.y());
}

void CheckProbability(const char* name, double value) {
  if (!(value > 0.0 && value < 1.0)) {
    throw std::invalid_argument(std::string("occupancy grid: ") + name +
                                " must be in (0, 1), got " +
                                std::to_string(value));
  }
}

// Where a ray of `scan` ends in world, cut to `max_range_meters`; `hit`
// turns false when the cut removed the obstacle.
Eigen::Vector2d RayEnd(const Eigen::Vector2d& sensor_in_world,
                       const Eigen::Vector2d& end_in_world,
                       double max_range_meters,
                       bool* hit) {
  const Eigen::Vector2d ray = end_in_world - sensor_in_world;
  const double range = ray.norm();
  if (range <= max_range_meters) return end_in_world;
  *hit = false;
  return sensor_in_world + ray * (max_range_meters / range);
}

}  // namespace

double ProbabilityToLogOdds(double probability) {
  return std::log(probability / (1.0 - probability));
}

double LogOddsToProbability(double log_odds) {
  return 1.0 - 1.0 / (1.0 + std::exp(log_odds));
}

void OccupancyGridOptions::Check() const {
  if (!(resolution_meters >= 0.001 && resolution_meters <= 10.0)) {
    throw std::invalid_argument(
        "occupancy grid: resolution must be in [0.001, 10] m, got " +
        std::to_string(resolution_meters));
  }
  CheckProbability("hit_probability", hit_probability);
  CheckProbability("miss_probability", miss_probability);
  CheckProbability("min_probability", min_probability);
  CheckProbability("max_probability", max_probability);
  if (!(hit_probability > 0.5 && miss_probability < 0.5)) {
    throw std::invalid_argument(
        "occupancy grid: need hit_probability > 0.5 > miss_probability");
  }
  if (!(min_probability < 0.5 && max_probability > 0.5)) {
    throw std::invalid_argument(
        "occupancy grid: need min_probability < 0.5 < max_probability");
  }
  if (!(max_range_meters > 0.0)) {
    throw std::invalid_argument("occupancy grid: max_range must be > 0");
  }
  if (!(growth_margin_meters >= 0.0) || max_cells <= 0) {
    throw std::invalid_argument(
        "occupancy grid: growth_margin >= 0 and max_cells > 0 required");
  }
}

OccupancyGrid::OccupancyGrid(const OccupancyGridOptions& options)
    : options_(options) {
  options_.Check();
  geometry_ =
      GridGeometry(options_.resolution_meters, Eigen::Vector2d::Zero(), 0, 0);
  hit_log_odds_ =
      static_cast<float>(ProbabilityToLogOdds(options_.hit_probability));
  miss_log_odds_ =
      static_cast<float>(ProbabilityToLogOdds(options_.miss_probability));
  min_log_odds_ =
      static_cast<float>(ProbabilityToLogOdds(options_.min_probability));
  max_log_odds_ =
      static_cast<float>(ProbabilityToLogOdds(options_.max_probability));
}

double OccupancyGrid::Probability(const Eigen::Vector2i& cell) const {
  if (!IsKnown(cell)) return 0.5;
  return LogOddsToProbability(log_odds_[geometry_.FlatIndex(cell)]);
}

CellState OccupancyGrid::Classify(const Eigen::Vector2i& cell,
                                  double occupied_threshold,
                                  double free_threshold) const {
  if (!IsKnown(cell)) return CellState::kUnknown;
  const double p = Probability(cell);
  if (p > occupied_threshold) return CellState::kOccupied;
  if (p < free_threshold) return CellState::kFree;
  return CellState::kUnknown;
}

bool OccupancyGrid::KnownBounds(Eigen::Vector2i* min_cell,
                                Eigen::Vector2i* max_cell) const {
  const int width = geometry_.width_cells();
  const int height = geometry_.height_cells();
  int min_x = width, min_y = height, max_x = -1, max_y = -1;
  for (int y = 0; y < height; ++y) {
    const uint16_t* row = scan_stamps_.data() + static_cast<size_t>(y) * width;
    int first = 0;
    while (first < width && row[first] == 0) ++first;
    if (first == width) continue;
    int last = width - 1;
    while (row[last] == 0) --last;
    min_x = std::min(min_x, first);
    max_x = std::max(max_x, last);
    min_y = std::min(min_y, y);
    max_y = y;
  }
  if (max_x < 0) return false;
  *min_cell = Eigen::Vector2i(min_x, min_y);
  *max_cell = Eigen::Vector2i(max_x, max_y);
  return true;
}

void OccupancyGrid::EnsureContains(const Eigen::Vector2d& min_in_world,
                                   const Eigen::Vector2d& max_in_world) {
  if (!IsFinite(min_in_world) || !IsFinite(max_in_world)) {
    throw std::invalid_argument("occupancy grid: non-finite bounds");
  }
  const double resolution = geometry_.resolution_meters();
  // Work in cells of the current grid (or of a fresh one aligned to
  // multiples of the resolution), in double to catch overflow before int.
  Eigen::Vector2d origin = geometry_.origin_in_world();
  if (geometry_.num_cells() == 0) {
    origin = Eigen::Vector2d(std::floor(min_in_world.x() / resolution),
                             std::floor(min_in_world.y() / resolution)) *
             resolution;
  }
  const Eigen::Vector2d lo =
      ((min_in_world - origin) / resolution).array().floor().matrix();
  const Eigen::Vector2d hi =
      ((max_in_world - origin) / resolution).array().floor().matrix();
  const double width = geometry_.width_cells();
  const double height = geometry_.height_cells();
  if (geometry_.num_cells() > 0 && lo.x() >= 0 && lo.y() >= 0 &&
      hi.x() < width && hi.y() < height) {
    return;
  }
  // Keep at least two cells of slack so rounding at the edge stays inside.
  const double margin =
      std::max(2.0, std::ceil(options_.growth_margin_meters / resolution));
  double new_min_x = lo.x() - margin, new_min_y = lo.y() - margin;
  double new_max_x = hi.x() + margin, new_max_y = hi.y() + margin;
  if (geometry_.num_cells() > 0) {
    new_min_x = std::min(new_min_x, 0.0);
    new_min_y = std::min(new_min_y, 0.0);
    new_max_x = std::max(new_max_x, width - 1);
    new_max_y = std::max(new_max_y, height - 1);
  }
  const double new_width = new_max_x - new_min_x + 1;
  const double new_height = new_max_y - new_min_y + 1;
  if (new_width * new_height > static_cast<double>(options_.max_cells) ||
      new_width > std::numeric_limits<int>::max() / 2 ||
      new_height > std::numeric_limits<int>::max() / 2) {
    std::ostringstream message;
    message << "occupancy grid: the map would need " << new_width << " x "
            << new_height << " cells at " << resolution
            << " m (more than max_cells = " << options_.max_cells
            << "); check the poses, or use a coarser --resolution";
    throw std::invalid_argument(message.str());
  }
  const int shift_x = static_cast<int>(-new_min_x);  // old cell 0 -> new
  const int shift_y = static_cast<int>(-new_min_y);
  const GridGeometry grown(
      resolution,
      origin + resolution * Eigen::Vector2d(new_min_x, new_min_y),
      static_cast<int>(new_width),
      static_cast<int>(new_height));
  std::vector<float> log_odds(grown.num_cells(), 0.0f);
  std::vector<uint16_t> stamps(grown.num_cells(), 0);
  for (int y = 0; y < geometry_.height_cells(); ++y) {
    const size_t from = static_cast<size_t>(y) * geometry_.width_cells();
    const size_t to = grown.FlatIndex(Eigen::Vector2i(shift_x, y + shift_y));
    std::copy_n(log_odds_.begin() + from,
                geometry_.width_cells(),
                log_odds.begin() + to);
    std::copy_n(scan_stamps_.begin() + from,
                geometry_.width_cells(),
                stamps.begin() + to);
  }
  geometry_ = grown;
  log_odds_.swap(log_odds);
  scan_stamps_.swap(stamps);
}

void OccupancyGrid::StartNewScan() {
  if (current_stamp_ == std::numeric_limits<uint16_t>::max()) {
    // Wrap: every observed cell keeps a non-zero stamp older than any new.
    for (uint16_t& stamp : scan_stamps_) {
      if (stamp != 0) stamp = 1;
    }
    current_stamp_ = 1;
  }
  ++current_stamp_;
}

void OccupancyGrid::PrepareRays(const MapScan& scan) {
  rays_.clear();
  sensor_in_world_ = scan.world_from_base * scan.sensor_in_base;
  if (!IsFinite(sensor_in_world_)) {
    skipped_points_ += static_cast<int64_t>(scan.hits_in_base.size() +
                                            scan.free_ends_in_base.size());
    return;
  }
  Eigen::Vector2d min_in_world = sensor_in_world_;
  Eigen::Vector2d max_in_world = sensor_in_world_;
  auto add = [&](const Eigen::Vector2f& end_in_base, bool hit) {
    const Eigen::Vector2d end_in_world =
        scan.world_from_base * end_in_base.cast<double>();
    if (!IsFinite(end_in_world)) {
      ++skipped_points_;
      return;
    }
    Ray ray;
    ray.hit = hit;
    ray.end_in_cells = RayEnd(
        sensor_in_world_, end_in_world, options_.max_range_meters, &ray.hit);
    min_in_world = min_in_world.cwiseMin(ray.end_in_cells);
    max_in_world = max_in_world.cwiseMax(ray.end_in_cells);
    rays_.push_back(ray);
  };
  for (const Eigen::Vector2f& hit : scan.hits_in_base) add(hit, true);
  for (const Eigen::Vector2f& end : scan.free_ends_in_base) add(end, false);
  EnsureContains(min_in_world, max_in_world);
  for (Ray& ray : rays_) {
    ray.end_in_cells = geometry_.ToCellCoordinates(ray.end_in_cells);
  }
}

void OccupancyGrid::InsertScans(const std::vector<MapScan>& scans) {
  bool any = false;
  Eigen::Vector2d min_in_world, max_in_world;
  for (const MapScan& scan : scans) {
    const Eigen::Vector2d sensor = scan.world_from_base * scan.sensor_in_base;
    if (!IsFinite(sensor)) continue;
    auto add = [&](const Eigen::Vector2d& p) {
      if (!IsFinite(p)) return;
      if (!any) {
        min_in_world = max_in_world = p;
        any = true;
      }
      min_in_world = min_in_world.cwiseMin(p);
      max_in_world = max_in_world.cwiseMax(p);
    };
    add(sensor);
    bool ignored;
    for (const Eigen::Vector2f& hit : scan.hits_in_base) {
      add(RayEnd(sensor,
                 scan.world_from_base * hit.cast<double>(),
                 options_.max_range_meters,
                 &ignored));
    }
    for (const Eigen::Vector2f& end : scan.free_ends_in_base) {
      add(RayEnd(sensor,
                 scan.world_from_base * end.cast<double>(),
                 options_.max_range_meters,
                 &ignored));
    }
  }
  if (any) EnsureContains(min_in_world, max_in_world);
  for (const MapScan& scan : scans) InsertScan(scan);
}

void OccupancyGrid::InsertScan(const MapScan& scan) {
  PrepareRays(scan);
  if (rays_.empty()) return;
  StartNewScan();
  const uint16_t stamp = current_stamp_;
  // Hits first, so that the misses of the same scan leave them alone.
  for (const Ray& ray : rays_) {
    if (!ray.hit) continue;
    const Eigen::Vector2i cell(
        static_cast<int>(std::floor(ray.end_in_cells.x())),
        static_cast<int>(std::floor(ray.end_in_cells.y())));
    const size_t index = geometry_.FlatIndex(cell);
    ++cells_visited_;
    if (scan_stamps_[index] == stamp) continue;
    scan_stamps_[index] = stamp;
    log_odds_[index] =
        std::min(log_odds_[index] + hit_log_odds_, max_log_odds_);
  }
  const Eigen::Vector2d sensor_in_cells =
      geometry_.ToCellCoordinates(sensor_in_world_);
  for (const Ray& ray : rays_) {
    CastFreeRay(sensor_in_cells, ray.end_in_cells, /*include_end=*/!ray.hit);
  }
}

// Amanatides & Woo's exact traversal: every cell the segment touches, in
// order. The step counts per axis are fixed up front from the end cells, so
// rounding can never walk outside the box of the two end cells (both are in
// the grid).
void OccupancyGrid::CastFreeRay(const Eigen::Vector2d& start_in_cells,
                                const Eigen::Vector2d& end_in_cells,
                                bool include_end) {
  const int x0 = static_cast<int>(std::floor(start_in_cells.x()));
  const int y0 = static_cast<int>(std::floor(start_in_cells.y()));
  const int x1 = static_cast<int>(std::floor(end_in_cells.x()));
  const int y1 = static_cast<int>(std::floor(end_in_cells.y()));
  const double dx = end_in_cells.x() - start_in_cells.x();
  const double dy = end_in_cells.y() - start_in_cells.y();
  const ptrdiff_t width = geometry_.width_cells();
  const ptrdiff_t step_x = x1 >= x0 ? 1 : -1;
  const ptrdiff_t step_y = y1 >= y0 ? width : -width;
  int remaining_x = std::abs(x1 - x0);
  int remaining_y = std::abs(y1 - y0);
  constexpr double kInfinity = std::numeric_limits<double>::infinity();
  // Ray parameter t in [0, 1] at the next x and y cell borders.
  const double delta_x = dx != 0.0 ? 1.0 / std::abs(dx) : kInfinity;
  const double delta_y = dy != 0.0 ? 1.0 / std::abs(dy) : kInfinity;
  double next_x = dx != 0.0 ? (dx > 0 ? x0 + 1 - start_in_cells.x()
                                      : start_in_cells.x() - x0) *
                                  delta_x
                            : kInfinity;
  double next_y = dy != 0.0 ? (dy > 0 ? y0 + 1 - start_in_cells.y()
                                      : start_in_cells.y() - y0) *
                                  delta_y
                            : kInfinity;
  ptrdiff_t index = y0 * width + x0;
  const int steps = remaining_x + remaining_y;
  const uint16_t stamp = current_stamp_;
  uint16_t* stamps = scan_stamps_.data();
  float* log_odds = log_odds_.data();
  const float miss = miss_log_odds_;
  const float floor_log_odds = min_log_odds_;
  for (int k = 0; k < steps; ++k) {
    if (stamps[index] != stamp) {
      stamps[index] = stamp;
      log_odds[index] = std::max(log_odds[index] + miss, floor_log_odds);
    }
    const bool along_x =
        remaining_y == 0 || (remaining_x > 0 && next_x < next_y);
    index += along_x ? step_x : step_y;
    next_x += along_x ? delta_x : 0.0;
    next_y += along_x ? 0.0 : delta_y;
    remaining_x -= along_x;
    remaining_y -= !along_x;
  }
  cells_visited_ += static_cast<uint64_t>(steps) + (include_end ? 1 : 0);
  if (include_end && stamps[index] != stamp) {
    stamps[index] = stamp;
    log_odds[index] = std::max(log_odds[index] + miss, floor_log_odds);
  }
}

}  // namespace stripeslam
