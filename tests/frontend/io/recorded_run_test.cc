#include "frontend/io/recorded_run.h"

#include "frontend/io/input_error.h"
#include "tests/support/sample_run.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>

namespace stripeslam {
namespace {

namespace fs = std::filesystem;

std::string ReadText(const std::string& path) {
  std::ifstream in(path);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

void WriteText(const std::string& path, const std::string& text) {
  std::ofstream(path) << text;
}

// Replaces the first occurrence of `from` in a file.
void Edit(const std::string& path,
          const std::string& from,
          const std::string& to) {
  std::string text = ReadText(path);
  const size_t at = text.find(from);
  ASSERT_NE(at, std::string::npos) << from << " not in " << path;
  text.replace(at, from.size(), to);
  WriteText(path, text);
}

// Expects ReadRecordedRun to fail naming `file` (a suffix of the path),
// `line` (0: any), and a message containing `needle`.
void ExpectReadError(const std::string& run,
                     const std::string& file,
                     int line,
                     const std::string& needle) {
  try {
    ReadRecordedRun(run);
    FAIL() << "expected an InputError about " << file;
  } catch (const InputError& e) {
    const std::string what = e.what();
    EXPECT_NE(e.file().find(file), std::string::npos) << what;
    if (line > 0) {
      EXPECT_EQ(e.line(), line) << what;
    }
    EXPECT_NE(what.find(needle), std::string::npos) << what;
  }
}

class RecordedRunTest : public ::testing::Test {
 protected:
  void SetUp() override {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    run_ = testing::WriteSampleRun(testing::TemporaryFolder(info->name()));
  }
  std::string run_;
};

TEST_F(RecordedRunTest, RoundTripsEveryFile) {
  const RecordedRun expected = testing::MakeSampleRun();
  const RecordedRun run = ReadRecordedRun(run_, /*read_groundtruth=*/true);
  EXPECT_EQ(run.config.name, "sample");
  EXPECT_EQ(run.config.chain.num_joints(), 3);
  EXPECT_EQ(run.frames.size(), expected.frames.size());
  EXPECT_EQ(run.frames[2].filename, "frame2.png");
  EXPECT_NEAR(run.camera.camera.fx, 198.807, 1e-9);
  EXPECT_NEAR(run.camera.camera.k1, -0.147005, 1e-9);
  EXPECT_NEAR(run.laser.plane.d, 0.035, 1e-9);
  ASSERT_TRUE(run.ground.has_value());
  ASSERT_TRUE(run.commands.has_value());
  ASSERT_TRUE(run.groundtruth.has_value());
  EXPECT_FALSE(run.odometry.has_value());
  EXPECT_EQ(run.walls.size(), 2u);
  EXPECT_NEAR((run.joints.values - expected.joints.values).norm(), 0, 1e-9);
  // Interpolation halfway between two joint samples.
  const int64_t t =
      (run.joints.timestamps_ns[3] + run.joints.timestamps_ns[4]) / 2;
  EXPECT_NEAR(run.JointsAt(t)[1], 0.035, 1e-9);
  EXPECT_NEAR(run.GroundAt(t).height, 0.18, 1e-12);
  // Processing never reads ground truth unless asked.
  EXPECT_FALSE(ReadRecordedRun(run_).groundtruth.has_value());
}

TEST_F(RecordedRunTest, JointColumnsInAnyOrder) {
  const std::string csv = run_ + "/joints0/data.csv";
  std::string text = ReadText(csv);
  // Swap the first two joint columns in header and rows alike.
  std::stringstream in(text), out;
  std::string line;
  while (std::getline(in, line)) {
    std::vector<std::string> f;
    std::stringstream ls(line);
    std::string field;
    while (std::getline(ls, field, ',')) f.push_back(field);
    if (line[0] == '#') f[0] = f[0].substr(1);
    std::swap(f[1], f[2]);
    out << (line[0] == '#' ? "#" : "") << f[0] << "," << f[1] << "," << f[2]
        << "," << f[3] << "\n";
  }
  WriteText(csv, out.str());
  const RecordedRun run = ReadRecordedRun(run_);
  EXPECT_EQ(run.joints.columns[1], "head_pan");
  EXPECT_NEAR(run.joints.values(2, 1), 0.02, 1e-12);
  EXPECT_NEAR(run.joints.values(2, 0), -0.5, 1e-12);
}

TEST_F(RecordedRunTest, MissingRequiredFile) {
  fs::remove(run_ + "/laser0/sensor.yaml");
  ExpectReadError(run_, "laser0/sensor.yaml", 0, "missing");
}

TEST_F(RecordedRunTest, MissingCommandsAndOdometry) {
  fs::remove_all(run_ + "/cmd0");
  ExpectReadError(run_, "cmd0/data.csv", 0, "neither exists");
}

TEST_F(RecordedRunTest, WrongHeader) {
  Edit(run_ + "/cmd0/data.csv", "v [m/s]", "v [mm/s]");
  ExpectReadError(run_, "cmd0/data.csv", 1, "wrong header");
}

TEST_F(RecordedRunTest, NonNumericField) {
  Edit(run_ + "/ground0/data.csv", "0.18", "abc");
  ExpectReadError(run_, "ground0/data.csv", 2, "finite number");
}

TEST_F(RecordedRunTest, NanField) {
  Edit(run_ + "/joints0/data.csv", "-0.5", "nan");
  ExpectReadError(run_, "joints0/data.csv", 2, "finite number");
}

TEST_F(RecordedRunTest, InfField) {
  Edit(run_ + "/cmd0/data.csv", "0.1", "inf");
  ExpectReadError(run_, "cmd0/data.csv", 2, "finite number");
}

TEST_F(RecordedRunTest, TimestampsNotIncreasing) {
  // Put frame 3's timestamp on frame 4's row.
  const std::string csv = run_ + "/cam0/data.csv";
  Edit(csv, "1266666668,frame4", "1200000000,frame4");
  ExpectReadError(run_, "cam0/data.csv", 6, "strictly increase");
}

TEST_F(RecordedRunTest, JointColumnNotInChain) {
  // A misspelt joint: the joint is missing and the stray column is named.
  Edit(run_ + "/joints0/data.csv", "head_nod", "tail_wag");
  ExpectReadError(
      run_, "joints0/data.csv", 1, "no column for joint 'head_nod'");
  ExpectReadError(run_, "joints0/data.csv", 1, "'tail_wag'");
}

// Appends `column` to a CSV's header and `value` to each of its rows.
void AppendColumn(const std::string& path,
                  const std::string& column,
                  const std::string& value) {
  std::stringstream in(ReadText(path)), out;
  std::string line;
  while (std::getline(in, line)) {
    out << line << "," << (line[0] == '#' ? column : value) << "\n";
  }
  WriteText(path, out.str());
}

TEST_F(RecordedRunTest, ExtraColumnsAreOptionalExtensions) {
  // The contract allows optional columns: a joint the chain does not use and
  // a column after a series' own are read past, not rejected.
  AppendColumn(run_ + "/joints0/data.csv", "tail_wag", "0.7");
  AppendColumn(run_ + "/cmd0/data.csv", "battery [V]", "7.4");
  AppendColumn(run_ + "/ground0/data.csv", "z_accel [m/s^2]", "9.81");
  const RecordedRun expected = testing::MakeSampleRun();
  const RecordedRun run = ReadRecordedRun(run_);
  ASSERT_EQ(run.joints.values.cols(), 3);
  EXPECT_NEAR((run.joints.values - expected.joints.values).norm(), 0, 1e-9);
  ASSERT_TRUE(run.commands.has_value());
  ASSERT_EQ(run.commands->values.cols(), expected.commands->values.cols());
  EXPECT_NEAR(
      (run.commands->values - expected.commands->values).norm(), 0, 1e-9);
  ASSERT_TRUE(run.ground.has_value());
  EXPECT_NEAR((run.ground->values - expected.ground->values).norm(), 0, 1e-9);
}

// Values in the wrong unit are named with the file, the line and the
// likely mistake, instead of being smoothed into nonsense.
TEST_F(RecordedRunTest, ValuesInTheWrongUnit) {
  struct WrongUnit {
    const char* file;
    const char* from;
    const char* to;
    int line;
    const char* needle;
  };
  const WrongUnit cases[] = {
      {"joints0/data.csv", "-0.5,0,0", "-28.6,0,0", 2, "degrees instead of"},
      {"ground0/data.csv", "0.18", "180", 2, "millimetres instead of"},
      {"ground0/data.csv", "0.18,0,0", "0.18,5.7,0", 2, "degrees instead of"},
      {"run.yaml", "height: 0.18", "height: 180", 5, "millimetres instead of"},
      {"cmd0/data.csv", "0.1,0", "100,0", 2, "mm/s instead of m/s"},
      {"run.yaml", "[0.067, 0, 0.11]", "[67, 0, 110]", 10, "'head_tilt'"},
      {"laser0/sensor.yaml", "0.035]", "35]", 3, "the plane's d"},
  };
  int index = 0;
  for (const WrongUnit& c : cases) {
    SCOPED_TRACE(std::string(c.file) + ": " + c.to);
    const std::string run = testing::WriteSampleRun(
        testing::TemporaryFolder("wrong-unit-" + std::to_string(index++)));
    Edit(run + "/" + c.file, c.from, c.to);
    ExpectReadError(run, c.file, c.line, c.needle);
  }
}

// Rewrites the timestamp column of a CSV as timestamp / divisor.
void DivideTimestamps(const std::string& path, int64_t divisor) {
  std::stringstream in(ReadText(path)), out;
  std::string line;
  while (std::getline(in, line)) {
    const size_t comma = line.find(',');
    if (line[0] == '#' || comma == std::string::npos) {
      out << line << "\n";
      continue;
    }
    out << std::stoll(line.substr(0, comma)) / divisor << line.substr(comma)
        << "\n";
  }
  WriteText(path, out.str());
}

TEST_F(RecordedRunTest, TimestampsInMicroseconds) {
  // One file on another clock: it no longer covers the frames.
  DivideTimestamps(run_ + "/joints0/data.csv", 1000);
  ExpectReadError(run_, "joints0/data.csv", 0, "one clock, in nanoseconds");
  // Every file in microseconds: the frames' spacing contradicts rate_hz.
  for (const char* file : {"joints0", "ground0", "cmd0", "cam0"}) {
    if (std::string(file) != "joints0") {
      DivideTimestamps(run_ + "/" + file + "/data.csv", 1000);
    }
  }
  ExpectReadError(run_, "cam0/data.csv", 0, "rate_hz 15");
}

TEST_F(RecordedRunTest, OdometryInMillimetres) {
  const RecordedRun sample = ReadRecordedRun(run_);
  fs::remove_all(run_ + "/cmd0");
  fs::create_directories(run_ + "/odom0");
  std::ofstream odom(run_ + "/odom0/data.csv");
  odom << "#timestamp [ns],x [m],y [m],theta [rad]\n";
  for (size_t i = 0; i < sample.joints.size(); ++i) {
    // 0.1 m/s written in millimetres.
    odom << sample.joints.timestamps_ns[i] << "," << 100.0 * 0.0333 * i
         << ",0,0\n";
  }
  odom.close();
  ExpectReadError(run_, "odom0/data.csv", 0, "millimetres instead of metres");
}

TEST_F(RecordedRunTest, ChainWithoutCamera) {
  Edit(run_ + "/run.yaml", "fixed: cam0", "fixed: head_link");
  ExpectReadError(run_, "run.yaml", 0, "cam0");
}

TEST_F(RecordedRunTest, TruncatedCsvRow) {
  std::string text = ReadText(run_ + "/joints0/data.csv");
  text = text.substr(0, text.size() - 6);  // cut inside the last row
  WriteText(run_ + "/joints0/data.csv", text);
  ExpectReadError(run_, "joints0/data.csv", 0, "fields");
}

TEST_F(RecordedRunTest, UnitLengthPlaneNormal) {
  Edit(run_ + "/laser0/sensor.yaml", "plane: [0", "plane: [0.5");
  ExpectReadError(run_, "laser0/sensor.yaml", 0, "unit length");
}

TEST_F(RecordedRunTest, MissingOrUndecodableImageIsABadFrame) {
  fs::remove(run_ + "/cam0/data/frame1.png");
  WriteText(run_ + "/cam0/data/frame2.png", "not a png");
  const RecordedRun run = ReadRecordedRun(run_);  // not an error
  std::string why;
  EXPECT_TRUE(LoadFrameImage(run, 0, &why).has_value());
  EXPECT_FALSE(LoadFrameImage(run, 1, &why).has_value());
  EXPECT_NE(why.find("missing"), std::string::npos);
  EXPECT_FALSE(LoadFrameImage(run, 2, &why).has_value());
  EXPECT_NE(why.find("does not decode"), std::string::npos);
  const auto image = LoadFrameImage(run, 3, &why);
  ASSERT_TRUE(image.has_value());
  EXPECT_EQ(image->channels(), 3);
}

TEST_F(RecordedRunTest, NotAFolder) {
  EXPECT_THROW(ReadRecordedRun(run_ + "/nope"), InputError);
}

}  // namespace
}  // namespace stripeslam
