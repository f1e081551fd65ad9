#include "frontend/io/carmen_log.h"

#include "frontend/io/input_error.h"

#include <gtest/gtest.h>

#include <bzlib.h>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>
#include <unistd.h>
#include <zlib.h>

namespace stripeslam {
namespace {

const char kSmallLog[] =
    "# CARMEN log\n"
    "PARAM robot_frontlaser_offset 0.0 nohost 0\n"
    "ODOM 0.0 0.0 0.1 0.2 0.01 0.0 976052857.337284 nohost 0.0\n"
    "FLASER 4 1.0 2.0 81.9 3.5 0.5 0.0 0.0 0.4 0.0 0.0 976052857.3375305 "
    "nohost 0.1\n"
    "NEFF 1 2 3\n"
    "\n"
    "ROBOTLASER1 0 -1.570796 3.141593 0.017453 81.900000 0.010000 0 3 1.0 "
    "2.0 3.0 0 0.22 0.0 0.0 0.0 0.0 0.0 0.0 0.0 0.0 0.0 0.0 "
    "1232658478.161285 host 0.5\n"
    "FLASER 181";

std::filesystem::path TempPath(const std::string& name) {
  return std::filesystem::temp_directory_path() /
         ("stripeslam_carmen_" + std::to_string(::getpid()) + "_" + name);
}

void WriteFile(const std::filesystem::path& path, const std::string& bytes) {
  std::ofstream file(path, std::ios::binary);
  file << bytes;
}

std::string GzipCompress(const std::string& text) {
  z_stream stream{};
  deflateInit2(&stream, 6, Z_DEFLATED, 15 + 16, 8, Z_DEFAULT_STRATEGY);
  std::string out(deflateBound(&stream, text.size()) + 64, '\0');
  stream.next_in = reinterpret_cast<Bytef*>(const_cast<char*>(text.data()));
  stream.avail_in = static_cast<uInt>(text.size());
  stream.next_out = reinterpret_cast<Bytef*>(&out[0]);
  stream.avail_out = static_cast<uInt>(out.size());
  deflate(&stream, Z_FINISH);
  out.resize(stream.total_out);
  deflateEnd(&stream);
  return out;
}

std::string Bzip2Compress(const std::string& text) {
  std::string out(text.size() * 2 + 600, '\0');
  unsigned int length = static_cast<unsigned int>(out.size());
  BZ2_bzBuffToBuffCompress(&out[0],
                           &length,
                           const_cast<char*>(text.data()),
                           static_cast<unsigned int>(text.size()),
                           9,
                           0,
                           0);
  out.resize(length);
  return out;
}

// Everything but the truncated last line.
std::string ValidLog() {
  std::string text = kSmallLog;
  return text.substr(0, text.rfind("FLASER 181"));
}

void ExpectSmallLog(const CarmenLog& log) {
  ASSERT_EQ(log.scans.size(), 2u);
  ASSERT_EQ(log.odometry.size(), 1u);
  EXPECT_EQ(log.skipped_lines, 2);  // PARAM, NEFF
  const CarmenLaserScan& flaser = log.scans[0];
  EXPECT_EQ(flaser.kind, "FLASER");
  EXPECT_EQ(flaser.line, 4);
  ASSERT_EQ(flaser.ranges_meters.size(), 4u);
  EXPECT_FLOAT_EQ(flaser.ranges_meters[3], 3.5f);
  // Rounded to the nearest nanosecond from the decimal text.
  EXPECT_EQ(flaser.timestamp_ns, 976052857337530500LL);
  EXPECT_NEAR(flaser.start_angle_radians, -kPi / 2, 1e-12);
  EXPECT_NEAR(flaser.angular_resolution_radians, kPi / 4, 1e-12);  // even n
  EXPECT_NEAR(flaser.laser_pose.x, 0.5, 1e-12);
  EXPECT_NEAR(flaser.robot_from_laser.x, 0.1, 1e-9);
  EXPECT_NEAR(flaser.robot_from_laser.y, 0.0, 1e-9);
  EXPECT_EQ(log.odometry[0].timestamp_ns, 976052857337284000LL);
  EXPECT_NEAR(log.odometry[0].translational_velocity, 0.2, 1e-12);

  const CarmenLaserScan& robot = log.scans[1];
  EXPECT_EQ(robot.kind, "ROBOTLASER1");
  ASSERT_EQ(robot.ranges_meters.size(), 3u);
  EXPECT_NEAR(robot.start_angle_radians, -1.570796, 1e-9);
  EXPECT_NEAR(robot.angular_resolution_radians, 0.017453, 1e-9);
  EXPECT_NEAR(robot.robot_from_laser.x, 0.22, 1e-9);
  EXPECT_EQ(robot.timestamp_ns, 1232658478161285000LL);
  EXPECT_NEAR(flaser.logger_seconds, 0.1, 1e-12);
  EXPECT_NEAR(robot.logger_seconds, 0.5, 1e-12);
}

TEST(CarmenLog, LoggerTimestampIsOptional) {
  const auto path = TempPath("no_logger.log");
  WriteFile(path,
            "FLASER 2 1.0 2.0 0.0 0.0 0.0 0.0 0.0 0.0 976052857.5\n"
            "FLASER 2 1.0 2.0 0.0 0.0 0.0 0.0 0.0 0.0 976052857.6 host x\n");
  const CarmenLog log = ReadCarmenLog(path.string());
  ASSERT_EQ(log.scans.size(), 2u);
  EXPECT_TRUE(std::isnan(log.scans[0].logger_seconds));
  EXPECT_TRUE(std::isnan(log.scans[1].logger_seconds));
  std::filesystem::remove(path);
}

TEST(CarmenLog, ReadsPlainGzipAndBzip2Alike) {
  const std::string text = ValidLog();
  const auto plain = TempPath("plain.log");
  const auto gz = TempPath("log.gz");
  const auto bz2 = TempPath("log.bz2");
  WriteFile(plain, text);
  WriteFile(gz, GzipCompress(text));
  WriteFile(bz2, Bzip2Compress(text));
  EXPECT_EQ(ReadMaybeCompressedFile(gz.string()), text);
  EXPECT_EQ(ReadMaybeCompressedFile(bz2.string()), text);
  for (const auto& path : {plain, gz, bz2}) {
    SCOPED_TRACE(path.string());
    ExpectSmallLog(ReadCarmenLog(path.string()));
    std::filesystem::remove(path);
  }
}

TEST(CarmenLog, OddBeamCountIncludesBothEnds) {
  std::string line = "FLASER 181";
  for (int i = 0; i < 181; ++i) line += " 1.0";
  line += " 0 0 0 0 0 0 12.5 host 0\n";
  const auto path = TempPath("odd.log");
  WriteFile(path, line);
  const CarmenLog log = ReadCarmenLog(path.string());
  ASSERT_EQ(log.scans.size(), 1u);
  EXPECT_NEAR(log.scans[0].angular_resolution_radians, kPi / 180, 1e-12);
  EXPECT_EQ(log.scans[0].timestamp_ns, 12500000000LL);
  std::filesystem::remove(path);
}

TEST(CarmenLog, MalformedLineReportsItsNumber) {
  const auto path = TempPath("bad.log");
  WriteFile(path, kSmallLog);
  try {
    ReadCarmenLog(path.string());
    FAIL() << "expected InputError";
  } catch (const InputError& error) {
    EXPECT_EQ(error.line(), 8);
    EXPECT_NE(std::string(error.what()).find("FLASER"), std::string::npos);
  }
  WriteFile(path, "ODOM 0 0 nan 0 0 0 1.0 host 0\n");
  EXPECT_THROW(ReadCarmenLog(path.string()), InputError);
  std::filesystem::remove(path);
}

TEST(CarmenLog, CorruptCompressedFileThrows) {
  const auto path = TempPath("corrupt.gz");
  std::string bytes = GzipCompress(ValidLog());
  bytes.resize(bytes.size() / 2);
  WriteFile(path, bytes);
  EXPECT_THROW(ReadMaybeCompressedFile(path.string()), InputError);
  EXPECT_THROW(ReadMaybeCompressedFile("/nonexistent/file.log"), InputError);
  std::filesystem::remove(path);
}

}  // namespace
}  // namespace stripeslam
