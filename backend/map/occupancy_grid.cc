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

// Sub-cell resolution of the ray traversal.
constexpr int64_t kSubcells = 1024;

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

// The cell of a point as CastFreeRay rounds it, so the hit cell and the
// ray's last cell always agree.
Eigen::Vector2i FixedPointCell(const Eigen::Vector2d& point_in_cells) {
  return Eigen::Vector2i(
      static_cast<int>(std::llround(point_in_cells.x() * kSubcells) /
                       kSubcells),
      static_cast<int>(std::llround(point_in_cells.y() * kSubcells) /
                       kSubcells));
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
    const Eigen::Vector2i cell = FixedPointCell(ray.end_in_cells);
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

// Amanatides & Woo's exact traversal, in integers: every cell the segment
// touches, in order. Coordinates are fixed point (kSubcells per cell); the
// next x border comes first when dist_x / |dx| < dist_y / |dy|, compared
// cross-multiplied. The step counts per axis are fixed up front from the end
// cells, so the walk never leaves the box of the two end cells (both in
// the grid).
void OccupancyGrid::CastFreeRay(const Eigen::Vector2d& start_in_cells,
                                const Eigen::Vector2d& end_in_cells,
                                bool include_end) {
  const int64_t sx = std::llround(start_in_cells.x() * kSubcells);
  const int64_t sy = std::llround(start_in_cells.y() * kSubcells);
  const int64_t ex = std::llround(end_in_cells.x() * kSubcells);
  const int64_t ey = std::llround(end_in_cells.y() * kSubcells);
  const int64_t x0 = sx / kSubcells, y0 = sy / kSubcells;  // non-negative
  const int64_t x1 = ex / kSubcells, y1 = ey / kSubcells;
  const int64_t abs_dx = std::abs(ex - sx), abs_dy = std::abs(ey - sy);
  const ptrdiff_t width = geometry_.width_cells();
  const ptrdiff_t step_x = x1 >= x0 ? 1 : -1;
  const ptrdiff_t step_y = y1 >= y0 ? width : -width;
  int64_t remaining_x = std::abs(x1 - x0);
  int64_t remaining_y = std::abs(y1 - y0);
  // Distance to the next border times the other axis' extent.
  int64_t next_x =
      (ex >= sx ? (x0 + 1) * kSubcells - sx : sx - x0 * kSubcells) * abs_dy;
  int64_t next_y =
      (ey >= sy ? (y0 + 1) * kSubcells - sy : sy - y0 * kSubcells) * abs_dx;
  const int64_t delta_x = kSubcells * abs_dy;
  const int64_t delta_y = kSubcells * abs_dx;
  ptrdiff_t index = static_cast<ptrdiff_t>(y0) * width + x0;
  const int64_t steps = remaining_x + remaining_y;
  const uint16_t stamp = current_stamp_;
  uint16_t* stamps = scan_stamps_.data();
  float* log_odds = log_odds_.data();
  const float miss = miss_log_odds_;
  const float floor_log_odds = min_log_odds_;
  auto update = [&](ptrdiff_t i) {
    // Branch-free: near the sensor, fresh and seen cells alternate.
    const float value = log_odds[i];
    const float missed = std::max(value + miss, floor_log_odds);
    log_odds[i] = stamps[i] != stamp ? missed : value;
    stamps[i] = stamp;
  };
  for (int64_t k = 0; k < steps; ++k) {
    update(index);
    const bool along_x =
        remaining_y == 0 || (remaining_x > 0 && next_x < next_y);
    index += along_x ? step_x : step_y;
    next_x += along_x ? delta_x : 0;
    next_y += along_x ? 0 : delta_y;
    remaining_x -= along_x;
    remaining_y -= !along_x;
  }
  if (include_end) update(index);
  cells_visited_ += static_cast<uint64_t>(steps) + (include_end ? 1 : 0);
}

}  // namespace stripeslam
