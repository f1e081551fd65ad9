#include "backend/evaluation/relation_metric.h"

#include "backend/evaluation/trajectory_lookup.h"
#include "frontend/io/carmen_log.h"
#include "frontend/io/input_error.h"

#include <algorithm>
#include <cmath>
#include <sstream>

namespace stripeslam {
namespace {

// Seconds text -> nanoseconds, exactly for plain decimals.
bool SecondsToNs(const std::string& text, int64_t* ns) {
  const size_t dot = text.find('.');
  const bool plain =
      !text.empty() &&
      text.find_first_not_of("0123456789.") == std::string::npos &&
      std::count(text.begin(), text.end(), '.') <= 1;
  if (plain) {
    std::string whole = text.substr(0, dot);
    std::string fraction = dot == std::string::npos ? "" : text.substr(dot + 1);
    if (whole.size() > 10) return false;
    const bool round_up = fraction.size() > 9 && fraction[9] >= '5';
    fraction.resize(9, '0');
    *ns = (whole.empty() ? 0 : std::stoll(whole)) * 1000000000LL +
          std::stoll(fraction) + (round_up ? 1 : 0);
    return true;
  }
  char* end = nullptr;
  const double seconds = std::strtod(text.c_str(), &end);
  if (end != text.c_str() + text.size() || !std::isfinite(seconds))
    return false;
  *ns = std::llround(seconds * 1e9);
  return true;
}

void MeanStd(const std::vector<double>& values, double* mean, double* std) {
  *mean = *std = 0;
  if (values.empty()) return;
  for (double v : values) *mean += v;
  *mean /= static_cast<double>(values.size());
  for (double v : values) *std += (v - *mean) * (v - *mean);
  *std = std::sqrt(*std / static_cast<double>(values.size()));
}

}  // namespace

std::vector<Relation> ReadRelationFile(const std::string& path) {
  std::istringstream text(ReadMaybeCompressedFile(path));
  std::vector<Relation> relations;
  std::string line;
  int number = 0;
  while (std::getline(text, line)) {
    ++number;
    std::istringstream fields(line);
    std::vector<std::string> tokens;
    std::string token;
    while (fields >> token) tokens.push_back(token);
    if (tokens.empty() || tokens[0][0] == '#') continue;
    if (!tokens.empty() &&
        std::isalpha(static_cast<unsigned char>(tokens[0][0]))) {
      tokens.erase(tokens.begin());
    }
    if (tokens.size() != 8) {
      throw InputError(
          path, number, "expected 't1 t2 x y z roll pitch yaw' (8 numbers)");
    }
    Relation relation;
    relation.line = number;
    double v[6];
    for (int i = 0; i < 6; ++i) {
      char* end = nullptr;
      v[i] = std::strtod(tokens[2 + i].c_str(), &end);
      if (end != tokens[2 + i].c_str() + tokens[2 + i].size() ||
          !std::isfinite(v[i])) {
        throw InputError(path, number, "bad number '" + tokens[2 + i] + "'");
      }
    }
    if (!SecondsToNs(tokens[0], &relation.t1_ns) ||
        !SecondsToNs(tokens[1], &relation.t2_ns)) {
      throw InputError(path, number, "bad timestamp");
    }
    relation.displacement = SE2d(v[0], v[1], NormalizeAngle(v[5]));
    relations.push_back(relation);
  }
  return relations;
}

nlohmann::json RelationMetric::ToJson() const {
  return {{"count", count},
          {"missing", missing},
          {"translation_mean_meters", translation_mean_meters},
          {"translation_std_meters", translation_std_meters},
          {"translation_max_meters", translation_max_meters},
          {"rotation_mean_degrees", rotation_mean_degrees},
          {"rotation_std_degrees", rotation_std_degrees},
          {"translation_squared_mean", translation_squared_mean},
          {"rotation_squared_mean", rotation_squared_mean}};
}

RelationMetric EvaluateRelations(const std::vector<StampedPose>& trajectory,
                                 const std::vector<Relation>& relations) {
  RelationMetric metric;
  std::vector<double> translation, rotation;
  for (const Relation& relation : relations) {
    const auto a = PoseAt(trajectory, relation.t1_ns);
    const auto b = PoseAt(trajectory, relation.t2_ns);
    if (!a || !b) {
      ++metric.missing;
      continue;
    }
    const SE2d estimated = a->between(*b);
    const SE2d error = relation.displacement.between(estimated);
    translation.push_back(std::hypot(error.x, error.y));
    rotation.push_back(std::abs(RadiansToDegrees(error.theta)));
  }
  metric.count = static_cast<int>(translation.size());
  MeanStd(translation,
          &metric.translation_mean_meters,
          &metric.translation_std_meters);
  MeanStd(
      rotation, &metric.rotation_mean_degrees, &metric.rotation_std_degrees);
  for (size_t i = 0; i < translation.size(); ++i) {
    metric.translation_squared_mean += translation[i] * translation[i];
    metric.rotation_squared_mean += rotation[i] * rotation[i];
    metric.translation_max_meters =
        std::max(metric.translation_max_meters, translation[i]);
  }
  if (metric.count > 0) {
    metric.translation_squared_mean /= metric.count;
    metric.rotation_squared_mean /= metric.count;
  }
  return metric;
}

ClockedRelationMetric EvaluateRelationsOnEitherClock(
    const std::vector<StampedPose>& trajectory,
    const std::vector<Relation>& relations,
    std::optional<double> logger_offset_seconds) {
  ClockedRelationMetric result;
  result.metric = EvaluateRelations(trajectory, relations);
  if (!logger_offset_seconds || result.metric.missing == 0) return result;
  const int64_t offset_ns = std::llround(*logger_offset_seconds * 1e9);
  std::vector<Relation> shifted = relations;
  for (Relation& relation : shifted) {
    relation.t1_ns += offset_ns;
    relation.t2_ns += offset_ns;
  }
  const RelationMetric on_logger = EvaluateRelations(trajectory, shifted);
  if (on_logger.count > result.metric.count) {
    result.metric = on_logger;
    result.clock = "logger";
  }
  return result;
}

}  // namespace stripeslam
