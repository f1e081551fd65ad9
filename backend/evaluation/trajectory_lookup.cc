#include "backend/evaluation/trajectory_lookup.h"

#include <algorithm>
#include <cstdlib>

namespace stripeslam {

std::optional<SE2d> PoseAt(const std::vector<StampedPose>& trajectory,
                           int64_t timestamp_ns,
                           int64_t exact_tolerance_ns,
                           int64_t max_gap_ns) {
  if (trajectory.empty()) return std::nullopt;
  const auto after = std::lower_bound(
      trajectory.begin(),
      trajectory.end(),
      timestamp_ns,
      [](const StampedPose& p, int64_t t) { return p.timestamp_ns < t; });
  // Nearest neighbour first.
  const StampedPose* nearest = nullptr;
  if (after != trajectory.end()) nearest = &*after;
  if (after != trajectory.begin()) {
    const StampedPose* before = &*(after - 1);
    if (nearest == nullptr || timestamp_ns - before->timestamp_ns <
                                  nearest->timestamp_ns - timestamp_ns) {
      nearest = before;
    }
  }
  if (std::llabs(nearest->timestamp_ns - timestamp_ns) <= exact_tolerance_ns) {
    return nearest->world_from_base;
  }
  if (after == trajectory.begin() || after == trajectory.end()) {
    return std::nullopt;
  }
  const StampedPose& a = *(after - 1);
  const StampedPose& b = *after;
  if (b.timestamp_ns - a.timestamp_ns > max_gap_ns) return std::nullopt;
  const double f = static_cast<double>(timestamp_ns - a.timestamp_ns) /
                   static_cast<double>(b.timestamp_ns - a.timestamp_ns);
  const SE2d& pa = a.world_from_base;
  const SE2d& pb = b.world_from_base;
  return SE2d(
      pa.x + f * (pb.x - pa.x),
      pa.y + f * (pb.y - pa.y),
      NormalizeAngle(pa.theta + f * NormalizeAngle(pb.theta - pa.theta)));
}

}  // namespace stripeslam
