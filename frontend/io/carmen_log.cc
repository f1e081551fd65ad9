#include "frontend/io/carmen_log.h"

#include "frontend/io/input_error.h"

#include <algorithm>
#include <bzlib.h>
#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <limits>
#include <sstream>
#include <zlib.h>

namespace stripeslam {
namespace {

std::string ReadRawFile(const std::string& path) {
  std::ifstream file(path, std::ios::binary);
  if (!file) {
    throw InputError(path, 0, "cannot open the file: check the path");
  }
  std::ostringstream contents;
  contents << file.rdbuf();
  return contents.str();
}

std::string Gunzip(const std::string& path, const std::string& compressed) {
  z_stream stream;
  std::memset(&stream, 0, sizeof(stream));
  // 15 + 32: accept gzip or zlib headers, detect automatically.
  if (inflateInit2(&stream, 15 + 32) != Z_OK) {
    throw InputError(path, 0, "zlib failed to initialise");
  }
  std::string out;
  char buffer[1 << 16];
  stream.next_in =
      reinterpret_cast<Bytef*>(const_cast<char*>(compressed.data()));
  stream.avail_in = static_cast<uInt>(compressed.size());
  int status = Z_OK;
  while (true) {
    stream.next_out = reinterpret_cast<Bytef*>(buffer);
    stream.avail_out = sizeof(buffer);
    status = inflate(&stream, Z_NO_FLUSH);
    out.append(buffer, sizeof(buffer) - stream.avail_out);
    if (status == Z_STREAM_END) {
      // Concatenated gzip members: keep going.
      if (stream.avail_in == 0) break;
      inflateReset(&stream);
      continue;
    }
    if (status != Z_OK) break;
    if (stream.avail_in == 0 && stream.avail_out != 0) break;
  }
  inflateEnd(&stream);
  if (status != Z_STREAM_END) {
    throw InputError(
        path, 0, "corrupt or truncated gzip data: re-download the file");
  }
  return out;
}

std::string Bunzip2(const std::string& path, const std::string& compressed) {
  bz_stream stream;
  std::memset(&stream, 0, sizeof(stream));
  if (BZ2_bzDecompressInit(&stream, 0, 0) != BZ_OK) {
    throw InputError(path, 0, "libbz2 failed to initialise");
  }
  std::string out;
  char buffer[1 << 16];
  stream.next_in = const_cast<char*>(compressed.data());
  stream.avail_in = static_cast<unsigned>(compressed.size());
  int status = BZ_OK;
  while (true) {
    stream.next_out = buffer;
    stream.avail_out = sizeof(buffer);
    status = BZ2_bzDecompress(&stream);
    out.append(buffer, sizeof(buffer) - stream.avail_out);
    if (status == BZ_STREAM_END) {
      if (stream.avail_in == 0) break;
      // Concatenated bzip2 streams (pbzip2): restart on the rest.
      BZ2_bzDecompressEnd(&stream);
      char* next = stream.next_in;
      const unsigned left = stream.avail_in;
      std::memset(&stream, 0, sizeof(stream));
      if (BZ2_bzDecompressInit(&stream, 0, 0) != BZ_OK) break;
      stream.next_in = next;
      stream.avail_in = left;
      status = BZ_OK;
      continue;
    }
    if (status != BZ_OK) break;
    if (stream.avail_in == 0 && stream.avail_out != 0) break;
  }
  BZ2_bzDecompressEnd(&stream);
  if (status != BZ_STREAM_END) {
    throw InputError(
        path, 0, "corrupt or truncated bzip2 data: re-download the file");
  }
  return out;
}

// A whitespace tokenizer over one line, without allocation per token.
class Tokens {
 public:
  Tokens(const char* begin, const char* end) : pos_(begin), end_(end) {}

  bool Next(const char** token, size_t* length) {
    while (pos_ < end_ && (*pos_ == ' ' || *pos_ == '\t' || *pos_ == '\r')) {
      ++pos_;
    }
    if (pos_ >= end_) return false;
    const char* start = pos_;
    while (pos_ < end_ && *pos_ != ' ' && *pos_ != '\t' && *pos_ != '\r') {
      ++pos_;
    }
    *token = start;
    *length = static_cast<size_t>(pos_ - start);
    return true;
  }

 private:
  const char* pos_;
  const char* end_;
};

constexpr double kNoLoggerTime = std::numeric_limits<double>::quiet_NaN();

class LineParser {
 public:
  LineParser(const std::string& path,
             int line,
             const char* begin,
             const char* end,
             const std::string& kind)
      : path_(path), line_(line), tokens_(begin, end), kind_(kind) {}

  std::string NextToken(const char* what) {
    const char* token;
    size_t length;
    if (!tokens_.Next(&token, &length)) {
      Fail(std::string("missing ") + what);
    }
    return std::string(token, length);
  }

  double Double(const char* what) {
    const char* token;
    size_t length;
    if (!tokens_.Next(&token, &length)) {
      Fail(std::string("missing ") + what);
    }
    char buffer[64];
    if (length >= sizeof(buffer)) Fail(std::string("bad number for ") + what);
    std::memcpy(buffer, token, length);
    buffer[length] = '\0';
    char* parse_end = nullptr;
    const double value = std::strtod(buffer, &parse_end);
    if (parse_end != buffer + length || !std::isfinite(value)) {
      Fail(std::string("bad number '") + buffer + "' for " + what);
    }
    return value;
  }

  int Count(const char* what, int max_count) {
    const double value = Double(what);
    if (value < 0 || value > max_count || value != std::floor(value)) {
      Fail(std::string("bad count for ") + what);
    }
    return static_cast<int>(value);
  }

  // The ipc timestamp [s] as integer nanoseconds, from the decimal text
  // exactly (a double would lose sub-microsecond digits at 1e9 s).
  int64_t TimestampNs(const char* what) {
    const std::string text = NextToken(what);
    int64_t nanoseconds = 0;
    if (!ParseSecondsAsNanoseconds(text, &nanoseconds)) {
      Fail("bad timestamp '" + text + "' for " + what);
    }
    return nanoseconds;
  }

  // The optional `host logger_timestamp` pair after the ipc timestamp:
  // NaN when absent or not a number (older logs end at the ipc time).
  double TrailingLoggerSeconds() {
    const char* token;
    size_t length;
    if (!tokens_.Next(&token, &length)) return kNoLoggerTime;  // host
    if (!tokens_.Next(&token, &length)) return kNoLoggerTime;
    const std::string text(token, length);
    char* parse_end = nullptr;
    const double value = std::strtod(text.c_str(), &parse_end);
    return parse_end == text.c_str() + text.size() && std::isfinite(value)
               ? value
               : kNoLoggerTime;
  }

  [[noreturn]] void Fail(const std::string& what) {
    throw InputError(path_,
                     line_,
                     kind_ + ": " + what +
                         " (expected the CARMEN message layout: see "
                         "docs/laser_slam.md)");
  }

 private:
  static bool ParseSecondsAsNanoseconds(const std::string& text,
                                        int64_t* nanoseconds) {
    const bool simple =
        !text.empty() &&
        text.find_first_not_of("0123456789.-") == std::string::npos &&
        std::count(text.begin(), text.end(), '.') <= 1;
    if (simple) {
      const bool negative = text[0] == '-';
      const std::string body = negative ? text.substr(1) : text;
      const size_t dot = body.find('.');
      const std::string whole = body.substr(0, dot);
      std::string fraction =
          dot == std::string::npos ? "" : body.substr(dot + 1);
      if (whole.empty() && fraction.empty()) return false;
      if (whole.find('-') != std::string::npos ||
          fraction.find('-') != std::string::npos || whole.size() > 10) {
        return false;
      }
      int64_t value = whole.empty() ? 0 : std::stoll(whole) * 1000000000LL;
      // Round to the nearest nanosecond on the tenth fractional digit.
      const bool round_up = fraction.size() > 9 && fraction[9] >= '5';
      fraction.resize(9, '0');
      value += std::stoll(fraction) + (round_up ? 1 : 0);
      *nanoseconds = negative ? -value : value;
      return true;
    }
    char* end = nullptr;
    const double seconds = std::strtod(text.c_str(), &end);
    if (end != text.c_str() + text.size() || !std::isfinite(seconds)) {
      return false;
    }
    *nanoseconds = static_cast<int64_t>(std::llround(seconds * 1e9));
    return true;
  }

  const std::string& path_;
  int line_;
  Tokens tokens_;
  std::string kind_;
};

constexpr int kMaxBeams = 100000;

std::vector<float> ReadRanges(LineParser* parser, int count) {
  std::vector<float> ranges(static_cast<size_t>(count));
  for (int i = 0; i < count; ++i) {
    ranges[static_cast<size_t>(i)] =
        static_cast<float>(parser->Double("range reading"));
  }
  return ranges;
}

SE2d ReadPose(LineParser* parser, const char* what) {
  const double x = parser->Double(what);
  const double y = parser->Double(what);
  const double theta = parser->Double(what);
  return SE2d(x, y, NormalizeAngle(theta));
}

// FLASER / RLASER: n r1..rn x y th odom_x odom_y odom_th ipc_ts host
// logger_ts. The old format carries no angles: a SICK LMS with 180° field of
// view starting at -90°. With an odd count (181, 361) the beams include both
// ends, so the step is 180°/(n-1); with an even count (180) the log holds
// 1° steps from -90° (the last beam at +89°), so the step is 180°/n.
CarmenLaserScan ParseOldLaser(LineParser* parser,
                              const std::string& kind,
                              int line) {
  CarmenLaserScan scan;
  scan.kind = kind;
  scan.line = line;
  const int count = parser->Count("num_readings", kMaxBeams);
  scan.ranges_meters = ReadRanges(parser, count);
  scan.laser_pose = ReadPose(parser, "laser pose");
  scan.odometry_pose = ReadPose(parser, "odometry pose");
  scan.timestamp_ns = parser->TimestampNs("ipc_timestamp");
  scan.logger_seconds = parser->TrailingLoggerSeconds();
  scan.start_angle_radians = -kPi / 2;
  scan.angular_resolution_radians = count % 2 == 1 && count > 1
                                        ? kPi / (count - 1)
                                        : kPi / std::max(count, 1);
  if (kind == "RLASER") {
    // The rear laser looks backwards.
    scan.start_angle_radians += kPi;
  }
  scan.robot_from_laser = scan.odometry_pose.inverse() * scan.laser_pose;
  return scan;
}

// ROBOTLASER1 laser_type start_angle fov ang_res max_range accuracy
// remission_mode n r1..rn nrem rem1..remn laser_x laser_y laser_th robot_x
// robot_y robot_th tv rv fwd_safety side_safety turn_axis ipc_ts host
// logger_ts.
CarmenLaserScan ParseRobotLaser(LineParser* parser, int line) {
  CarmenLaserScan scan;
  scan.kind = "ROBOTLASER1";
  scan.line = line;
  parser->Double("laser_type");
  scan.start_angle_radians = parser->Double("start_angle");
  parser->Double("fov");
  scan.angular_resolution_radians = parser->Double("angular_resolution");
  scan.max_range_meters = parser->Double("max_range");
  parser->Double("accuracy");
  parser->Double("remission_mode");
  const int count = parser->Count("num_readings", kMaxBeams);
  scan.ranges_meters = ReadRanges(parser, count);
  const int remissions = parser->Count("num_remissions", kMaxBeams);
  for (int i = 0; i < remissions; ++i) parser->Double("remission");
  scan.laser_pose = ReadPose(parser, "laser pose");
  scan.odometry_pose = ReadPose(parser, "robot pose");
  for (const char* field :
       {"tv", "rv", "forward_safety_dist", "side_safety_dist", "turn_axis"}) {
    parser->Double(field);
  }
  scan.timestamp_ns = parser->TimestampNs("ipc_timestamp");
  scan.logger_seconds = parser->TrailingLoggerSeconds();
  if (!(scan.angular_resolution_radians > 0) || !(scan.max_range_meters > 0)) {
    parser->Fail("angular_resolution and max_range must be positive");
  }
  scan.robot_from_laser = scan.odometry_pose.inverse() * scan.laser_pose;
  return scan;
}

CarmenOdometry ParseOdometry(LineParser* parser, int line) {
  CarmenOdometry odometry;
  odometry.line = line;
  odometry.pose = ReadPose(parser, "pose");
  odometry.translational_velocity = parser->Double("tv");
  odometry.rotational_velocity = parser->Double("rv");
  parser->Double("accel");
  odometry.timestamp_ns = parser->TimestampNs("ipc_timestamp");
  return odometry;
}

}  // namespace

std::string ReadMaybeCompressedFile(const std::string& path) {
  std::string contents = ReadRawFile(path);
  const auto byte = [&contents](size_t i) {
    return static_cast<unsigned char>(contents[i]);
  };
  if (contents.size() >= 2 && byte(0) == 0x1f && byte(1) == 0x8b) {
    return Gunzip(path, contents);
  }
  if (contents.size() >= 3 && contents.compare(0, 3, "BZh") == 0) {
    return Bunzip2(path, contents);
  }
  return contents;
}

CarmenLog ReadCarmenLog(const std::string& path) {
  const std::string text = ReadMaybeCompressedFile(path);
  CarmenLog log;
  log.path = path;
  const char* pos = text.data();
  const char* const end = text.data() + text.size();
  int line = 0;
  while (pos < end) {
    const char* line_end =
        static_cast<const char*>(std::memchr(pos, '\n', end - pos));
    if (line_end == nullptr) line_end = end;
    ++line;
    Tokens tokens(pos, line_end);
    const char* token;
    size_t length;
    if (tokens.Next(&token, &length) && token[0] != '#') {
      const std::string kind(token, length);
      LineParser parser(path, line, token + length, line_end, kind);
      if (kind == "FLASER" || kind == "RLASER") {
        log.scans.push_back(ParseOldLaser(&parser, kind, line));
      } else if (kind == "ROBOTLASER1") {
        log.scans.push_back(ParseRobotLaser(&parser, line));
      } else if (kind == "ODOM") {
        log.odometry.push_back(ParseOdometry(&parser, line));
      } else {
        ++log.skipped_lines;
      }
    }
    pos = line_end + 1;
  }
  log.total_lines = line;
  return log;
}

}  // namespace stripeslam
