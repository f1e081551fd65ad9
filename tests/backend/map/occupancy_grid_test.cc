#include "backend/map/occupancy_grid.h"

#include "backend/map/grid_geometry.h"
#include "tests/backend/map/room_scans.h"

#include <gtest/gtest.h>

#include <cmath>
#include <set>
#include <utility>

namespace stripeslam {
namespace {

MapScan OneRayScan(const Eigen::Vector2d& sensor,
                   const Eigen::Vector2d& end,
                   bool hit) {
  MapScan scan;
  scan.world_from_base = SE2d::Identity();
  scan.sensor_in_base = sensor;
  (hit ? scan.hits_in_base : scan.free_ends_in_base)
      .push_back(end.cast<float>());
  return scan;
}

// Cells a segment crosses, by dense sampling: an oracle independent of the
// traversal (the test segments avoid passing exactly through corners).
std::set<std::pair<int, int>> SampledCells(const GridGeometry& geometry,
                                           const Eigen::Vector2d& a,
                                           const Eigen::Vector2d& b) {
  std::set<std::pair<int, int>> cells;
  constexpr int kSamples = 200000;
  for (int k = 0; k <= kSamples; ++k) {
    const Eigen::Vector2i cell =
        geometry.CellIndexOf(a + (b - a) * (static_cast<double>(k) / kSamples));
    cells.insert({cell.x(), cell.y()});
  }
  return cells;
}

TEST(GridGeometry, CellArithmeticRoundTrips) {
  const GridGeometry geometry(0.05, Eigen::Vector2d(-1.0, 2.0), 40, 30);
  EXPECT_EQ(geometry.num_cells(), 1200u);
  const Eigen::Vector2i cell(7, 11);
  const Eigen::Vector2d center = geometry.CellCenterInWorld(cell);
  EXPECT_NEAR(center.x(), -1.0 + 7.5 * 0.05, 1e-12);
  EXPECT_NEAR(center.y(), 2.0 + 11.5 * 0.05, 1e-12);
  EXPECT_EQ(geometry.CellIndexOf(center), cell);
  EXPECT_EQ(geometry.CellOfFlatIndex(geometry.FlatIndex(cell)), cell);
  EXPECT_EQ(geometry.CellIndexOf(Eigen::Vector2d(-1.01, 2.0)),
            Eigen::Vector2i(-1, 0));
  EXPECT_FALSE(geometry.Contains(Eigen::Vector2i(-1, 0)));
  EXPECT_FALSE(geometry.Contains(Eigen::Vector2i(40, 0)));
  EXPECT_TRUE(geometry.Contains(Eigen::Vector2i(39, 29)));
}

TEST(OccupancyGrid, SingleRayMarksExactlyTheCrossedCells) {
  OccupancyGridOptions options;
  options.resolution_meters = 0.1;
  options.growth_margin_meters = 0.0;
  OccupancyGrid grid(options);
  const Eigen::Vector2d sensor(0.03, 0.07), hit(0.77, 0.31);
  grid.InsertScan(OneRayScan(sensor, hit, /*hit=*/true));

  const GridGeometry& geometry = grid.geometry();
  const std::set<std::pair<int, int>> crossed =
      SampledCells(geometry, sensor, hit);
  const Eigen::Vector2i hit_cell = geometry.CellIndexOf(hit);
  ASSERT_GT(crossed.size(), 8u);  // the ray is long enough to test
  const double miss = options.miss_probability;
  const double occupied = options.hit_probability;
  int known = 0;
  for (int y = 0; y < geometry.height_cells(); ++y) {
    for (int x = 0; x < geometry.width_cells(); ++x) {
      const Eigen::Vector2i cell(x, y);
      SCOPED_TRACE(testing::Message() << "cell " << x << "," << y);
      if (cell == hit_cell) {
        EXPECT_NEAR(grid.Probability(cell), occupied, 1e-6);
        // One hit alone is not an obstacle yet (below map_server's 0.65).
        EXPECT_EQ(grid.Classify(cell), CellState::kUnknown);
      } else if (crossed.count({x, y})) {
        EXPECT_NEAR(grid.Probability(cell), miss, 1e-6);
      } else {
        EXPECT_FALSE(grid.IsKnown(cell));
      }
      known += grid.IsKnown(cell);
    }
  }
  EXPECT_EQ(known, static_cast<int>(crossed.size()));
  EXPECT_EQ(grid.cells_visited(), crossed.size());
  // A second scan confirms it.
  grid.InsertScan(OneRayScan(sensor, hit, /*hit=*/true));
  EXPECT_EQ(grid.Classify(hit_cell), CellState::kOccupied);
}

TEST(OccupancyGrid, RaysInEveryDirectionMatchTheOracle) {
  OccupancyGridOptions options;
  options.resolution_meters = 0.05;
  for (int k = 0; k < 24; ++k) {
    OccupancyGrid grid(options);
    const double angle = 0.1 + k * 2 * kPi / 24;
    const Eigen::Vector2d sensor(0.012, -0.031);
    const Eigen::Vector2d end =
        sensor + 1.23 * Eigen::Vector2d(std::cos(angle), std::sin(angle));
    grid.InsertScan(OneRayScan(sensor, end, /*hit=*/false));
    const std::set<std::pair<int, int>> crossed =
        SampledCells(grid.geometry(), sensor, end);
    int known = 0;
    for (int y = 0; y < grid.geometry().height_cells(); ++y) {
      for (int x = 0; x < grid.geometry().width_cells(); ++x) {
        const bool expected = crossed.count({x, y}) > 0;
        EXPECT_EQ(grid.IsKnown(Eigen::Vector2i(x, y)), expected)
            << "angle " << angle << " cell " << x << "," << y;
        known += grid.IsKnown(Eigen::Vector2i(x, y));
      }
    }
    EXPECT_EQ(known, static_cast<int>(crossed.size()));
    // A free-only end: nothing occupied, the end cell free-updated.
    EXPECT_LT(grid.Probability(grid.geometry().CellIndexOf(end)), 0.5);
  }
}

TEST(OccupancyGrid, EachScanUpdatesACellOnceAndHitsWin) {
  OccupancyGridOptions options;
  options.resolution_meters = 0.1;
  OccupancyGrid grid(options);
  MapScan scan;
  scan.world_from_base = SE2d(0.0, 0.0, 0.0);
  // Two rays along the same row, the shorter one's hit on the longer path.
  scan.hits_in_base = {Eigen::Vector2f(0.55f, 0.05f),
                       Eigen::Vector2f(1.05f, 0.05f)};
  scan.sensor_in_base = Eigen::Vector2d(0.05, 0.05);
  grid.InsertScan(scan);
  const GridGeometry& geometry = grid.geometry();
  auto cell_at = [&](double x, double y) {
    return geometry.CellIndexOf(Eigen::Vector2d(x, y));
  };
  EXPECT_NEAR(grid.Probability(cell_at(0.25, 0.05)),
              options.miss_probability,
              1e-6);  // one miss, not two
  EXPECT_NEAR(grid.Probability(cell_at(0.55, 0.05)),
              options.hit_probability,
              1e-6);  // the hit survives the longer ray
  EXPECT_NEAR(
      grid.Probability(cell_at(1.05, 0.05)), options.hit_probability, 1e-6);
}

TEST(OccupancyGrid, ClampsAtTheConfiguredProbabilities) {
  OccupancyGridOptions options;
  options.resolution_meters = 0.1;
  OccupancyGrid grid(options);
  for (int k = 0; k < 40; ++k) {
    grid.InsertScan(OneRayScan({0.05, 0.05}, {1.05, 0.05}, true));
  }
  const Eigen::Vector2i wall = grid.geometry().CellIndexOf({1.05, 0.05});
  const Eigen::Vector2i free = grid.geometry().CellIndexOf({0.55, 0.05});
  EXPECT_NEAR(grid.Probability(wall), options.max_probability, 1e-5);
  EXPECT_NEAR(grid.Probability(free), options.min_probability, 1e-5);
  // The clamp lets a wall that disappears clear again: from 0.97, thirteen
  // misses of 0.4 take it below map_server's free threshold.
  for (int k = 0; k < 12; ++k) {
    grid.InsertScan(OneRayScan({0.05, 0.05}, {2.05, 0.05}, true));
  }
  EXPECT_NE(grid.Classify(wall), CellState::kFree);
  { grid.InsertScan(OneRayScan({0.05, 0.05}, {2.05, 0.05}, true)); }
  EXPECT_EQ(grid.Classify(wall), CellState::kFree);
}

TEST(OccupancyGrid, HitsBeyondMaxRangeAreFreeSpaceOnly) {
  OccupancyGridOptions options;
  options.resolution_meters = 0.1;
  options.max_range_meters = 1.0;
  OccupancyGrid grid(options);
  grid.InsertScan(OneRayScan({0.05, 0.05}, {3.05, 0.05}, true));
  const GridGeometry& geometry = grid.geometry();
  EXPECT_LT(grid.Probability(geometry.CellIndexOf({0.95, 0.05})), 0.5);
  EXPECT_FALSE(grid.IsKnown(geometry.CellIndexOf({1.25, 0.05})));
  EXPECT_FALSE(grid.IsKnown(geometry.CellIndexOf({3.05, 0.05})));
  Eigen::Vector2i min_cell, max_cell;
  ASSERT_TRUE(grid.KnownBounds(&min_cell, &max_cell));
  EXPECT_EQ(max_cell - min_cell, Eigen::Vector2i(10, 0));
}

TEST(OccupancyGrid, GrowsAndKeepsWhatItHad) {
  OccupancyGridOptions options;
  options.resolution_meters = 0.05;
  options.growth_margin_meters = 0.5;
  OccupancyGrid grid(options);
  grid.InsertScan(OneRayScan({0.0, 0.0}, {1.0, 0.5}, true));
  const GridGeometry before = grid.geometry();
  const Eigen::Vector2d first_hit(1.0, 0.5);
  const double p_before = grid.Probability(before.CellIndexOf(first_hit));
  ASSERT_GT(p_before, 0.5);

  // Far away in the negative direction: the origin must move.
  grid.InsertScan(OneRayScan({-20.0, -7.0}, {-25.0, -9.0}, true));
  const GridGeometry& after = grid.geometry();
  EXPECT_LT(after.origin_in_world().x(), -25.0);
  EXPECT_LT(after.origin_in_world().y(), -9.0);
  EXPECT_GT(after.width_cells(), before.width_cells());
  EXPECT_GT(after.height_cells(), before.height_cells());
  // Cells stay aligned: the old cell centre is still a cell centre.
  const Eigen::Vector2d old_center =
      before.CellCenterInWorld(before.CellIndexOf(first_hit));
  const Eigen::Vector2d new_center =
      after.CellCenterInWorld(after.CellIndexOf(first_hit));
  EXPECT_NEAR((old_center - new_center).norm(), 0.0, 1e-9);
  EXPECT_EQ(grid.Probability(after.CellIndexOf(first_hit)), p_before);
  EXPECT_GT(grid.Probability(after.CellIndexOf({-25.0, -9.0})), 0.5);
  // And the known area is both rays, nothing else.
  Eigen::Vector2i min_cell, max_cell;
  ASSERT_TRUE(grid.KnownBounds(&min_cell, &max_cell));
  EXPECT_EQ(min_cell, after.CellIndexOf({-25.0, -9.0}));
  EXPECT_EQ(max_cell, after.CellIndexOf({1.0, 0.5}));
}

TEST(OccupancyGrid, RefusesAnAbsurdMap) {
  OccupancyGridOptions options;
  options.resolution_meters = 0.01;
  OccupancyGrid grid(options);
  MapScan wild = OneRayScan({0, 0}, {0.1, 0}, true);
  wild.world_from_base = SE2d(1e7, -1e7, 0.0);
  EXPECT_NO_THROW(grid.InsertScan(OneRayScan({0, 0}, {0.1, 0}, true)));
  EXPECT_THROW(grid.InsertScan(wild), std::invalid_argument);
}

TEST(OccupancyGrid, SkipsNonFinitePoints) {
  OccupancyGrid grid;
  MapScan scan = OneRayScan({0, 0}, {1, 0}, true);
  scan.hits_in_base.push_back(Eigen::Vector2f(std::nanf(""), 0.0f));
  grid.InsertScan(scan);
  grid.InsertScan(scan);
  EXPECT_EQ(grid.skipped_points(), 2);
  EXPECT_EQ(grid.Classify(grid.geometry().CellIndexOf({1.0, 0.0})),
            CellState::kOccupied);
}

TEST(OccupancyGridOptions, RejectsBadValues) {
  OccupancyGridOptions options;
  options.hit_probability = 0.4;
  EXPECT_THROW(options.Check(), std::invalid_argument);
  options = OccupancyGridOptions();
  options.resolution_meters = 0.0;
  EXPECT_THROW(options.Check(), std::invalid_argument);
  options = OccupancyGridOptions();
  options.max_probability = 1.0;
  EXPECT_THROW(options.Check(), std::invalid_argument);
  EXPECT_NO_THROW(OccupancyGridOptions().Check());
}

// A 6 m x 4 m room seen by a 2D laser from a loop of poses: the map's
// occupied cells lie on the walls, and the lit walls show as occupied.
TEST(OccupancyGrid, SyntheticRoomMeetsPrecisionAndRecall) {
  const std::vector<Wall> walls = RectangularRoom(-1.0, -1.0, 5.0, 3.0);
  OccupancyGridOptions options;  // 5 cm default
  OccupancyGrid grid(options);
  std::vector<Eigen::Vector2d> lit;
  std::vector<MapScan> scans;
  for (int k = 0; k < 120; ++k) {
    const double phase = 2 * kPi * k / 120;
    const SE2d pose(2.0 + 1.8 * std::cos(phase),
                    1.0 + 1.0 * std::sin(phase),
                    NormalizeAngle(phase + kPi / 2));
    scans.push_back(SimulateLaserScan(walls,
                                      pose,
                                      180,
                                      kPi,
                                      8.0,
                                      0.01,
                                      /*seed=*/100 + k,
                                      &lit,
                                      Eigen::Vector2d(0.1, 0.0)));
  }
  grid.InsertScans(scans);
  const GridGeometry& geometry = grid.geometry();
  int occupied = 0, on_wall = 0;
  std::vector<Eigen::Vector2d> occupied_centers;
  for (int y = 0; y < geometry.height_cells(); ++y) {
    for (int x = 0; x < geometry.width_cells(); ++x) {
      const Eigen::Vector2i cell(x, y);
      if (grid.Classify(cell) != CellState::kOccupied) continue;
      ++occupied;
      const Eigen::Vector2d center = geometry.CellCenterInWorld(cell);
      occupied_centers.push_back(center);
      on_wall += DistanceToWalls(walls, center) <= 0.05;
    }
  }
  ASSERT_GT(occupied, 100);
  const double precision = static_cast<double>(on_wall) / occupied;
  int found = 0;
  for (const Eigen::Vector2d& point : lit) {
    // Check the cells around the point (all within 5 cm of it).
    const Eigen::Vector2i c = geometry.CellIndexOf(point);
    bool near = false;
    for (int dy = -2; dy <= 2 && !near; ++dy) {
      for (int dx = -2; dx <= 2 && !near; ++dx) {
        const Eigen::Vector2i cell = c + Eigen::Vector2i(dx, dy);
        near = grid.Classify(cell) == CellState::kOccupied &&
               (geometry.CellCenterInWorld(cell) - point).norm() <= 0.05;
      }
    }
    found += near;
  }
  const double recall = static_cast<double>(found) / lit.size();
  RecordProperty("precision", std::to_string(precision));
  RecordProperty("recall", std::to_string(recall));
  EXPECT_GE(precision, 0.95) << occupied << " occupied cells";
  EXPECT_GE(recall, 0.90) << lit.size() << " lit wall points";
  // The inside of the room is mostly known free.
  int inside = 0, inside_free = 0;
  for (double x = 0.0; x <= 4.0; x += 0.1) {
    for (double y = 0.0; y <= 2.0; y += 0.1) {
      ++inside;
      inside_free +=
          grid.Classify(geometry.CellIndexOf({x, y})) == CellState::kFree;
    }
  }
  EXPECT_GE(static_cast<double>(inside_free) / inside, 0.95);
  // Nothing outside the walls was observed.
  EXPECT_FALSE(grid.IsKnown(geometry.CellIndexOf({5.3, 1.0})));
  EXPECT_FALSE(grid.IsKnown(geometry.CellIndexOf({2.0, -1.3})));
}

}  // namespace
}  // namespace stripeslam
