#pragma once

#include "backend/output/smoothing_result.h"

#include <nlohmann/json.hpp>

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

namespace stripeslam {

// One relation of Kuemmerle et al. (2009): the displacement of the pose at
// t2 in the frame of the pose at t1.
struct Relation {
  int64_t t1_ns = 0, t2_ns = 0;
  SE2d displacement;
  int line = 0;
};

// Reads `t1 t2 x y z roll pitch yaw` lines (seconds, metres, radians; z,
// roll, pitch ignored). '#' lines and blank lines skipped; an optional
// leading message tag (e.g. "FLASER") is accepted. Throws InputError.
std::vector<Relation> ReadRelationFile(const std::string& path);

struct RelationMetric {
  int count = 0;    // relations evaluated
  int missing = 0;  // relations whose poses were not found in the trajectory
  double translation_mean_meters = 0, translation_std_meters = 0;
  double rotation_mean_degrees = 0, rotation_std_degrees = 0;
  // Kuemmerle's squared forms: mean of |t|^2 [m^2] and of angle^2 [deg^2].
  double translation_squared_mean = 0, rotation_squared_mean = 0;
  double translation_max_meters = 0;

  nlohmann::json ToJson() const;
};

// error_ij = relation_ij (-) estimated relation_ij, estimated from the
// trajectory poses found at t1 and t2 (PoseAt); translational error is the
// norm of the error's translation, rotational error its absolute angle.
RelationMetric EvaluateRelations(const std::vector<StampedPose>& trajectory,
                                 const std::vector<Relation>& relations);

// Relation files count time "as in the log", and a CARMEN log line has two
// clocks: the ipc timestamp (the trajectory's) and the logger timestamp
// (seconds since logging started). With `logger_offset_seconds` (ipc minus
// logger, report.json `clock`) the relations are also read on the logger
// clock, and the clock that finds more of them wins (ties: ipc).
struct ClockedRelationMetric {
  RelationMetric metric;
  std::string clock = "ipc";  // or "logger"
};
ClockedRelationMetric EvaluateRelationsOnEitherClock(
    const std::vector<StampedPose>& trajectory,
    const std::vector<Relation>& relations,
    std::optional<double> logger_offset_seconds);

}  // namespace stripeslam
