#include "backend/map/map_reader.h"

#include "frontend/io/input_error.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <string>
#include <unistd.h>

namespace stripeslam {
namespace {

namespace fs = std::filesystem;

class MapReaderTest : public ::testing::Test {
 protected:
  void SetUp() override {
    folder_ =
        fs::temp_directory_path() /
        ("stripeslam_map_reader_" +
         std::string(
             ::testing::UnitTest::GetInstance()->current_test_info()->name()) +
         "_" + std::to_string(::getpid()));
    fs::remove_all(folder_);
    fs::create_directories(folder_);
  }
  void TearDown() override { fs::remove_all(folder_); }
  std::string Write(const std::string& name, const std::string& contents) {
    const fs::path path = folder_ / name;
    fs::create_directories(path.parent_path());
    std::ofstream(path, std::ios::binary) << contents;
    return path.string();
  }
  // A complete map.yaml naming `image`; `extra` ends it (line 7).
  static std::string Yaml(const std::string& image,
                          const std::string& negate = "0",
                          const std::string& extra = "mode: trinary\n") {
    return "image: " + image +
           "\nresolution: 0.5\norigin: [1.0, -2.0, 0.0]\nnegate: " + negate +
           "\noccupied_thresh: 0.65\nfree_thresh: 0.196\n" + extra;
  }
  // 3 x 2: top row 0 (black), 254, 205; bottom row 255, 100, 230.
  static std::string Pgm() {
    return std::string("P5\n# a comment\n3 2\n255\n") + '\x00' + '\xfe' +
           '\xcd' + '\xff' + '\x64' + '\xe6';
  }
  fs::path folder_;
};

TEST_F(MapReaderTest, AppliesMapServerRulesAndFlipsRows) {
  Write("maps/map.pgm", Pgm());
  const RosMap map = ReadRosMap(Write("maps/map.yaml", Yaml("map.pgm")));
  EXPECT_EQ(map.image_path, (folder_ / "maps" / "map.pgm").string());
  EXPECT_EQ(map.width, 3);
  EXPECT_EQ(map.height, 2);
  EXPECT_EQ(map.resolution_meters, 0.5);
  EXPECT_EQ(map.origin, Eigen::Vector3d(1.0, -2.0, 0.0));
  // Row 1 from the bottom is the image's top row.
  EXPECT_EQ(map.ValueAt(0, 1), 100);  // p = 1
  EXPECT_EQ(map.ValueAt(1, 1), 0);    // p = 0.004
  EXPECT_EQ(map.ValueAt(2, 1), -1);   // p = 0.196: not below free_thresh
  EXPECT_EQ(map.ValueAt(0, 0), 0);    // p = 0
  EXPECT_EQ(map.ValueAt(1, 0), -1);   // p = 0.61: between the thresholds
  EXPECT_EQ(map.ValueAt(2, 0), 0);    // p = 0.098
  EXPECT_EQ(map.StateAt(0, 1), CellState::kOccupied);
  EXPECT_EQ(map.StateAt(1, 1), CellState::kFree);
  EXPECT_EQ(map.StateAt(1, 0), CellState::kUnknown);
  const Eigen::Vector2d center = map.CellCenterInWorld(2, 1);
  EXPECT_DOUBLE_EQ(center.x(), 1.0 + 2.5 * 0.5);
  EXPECT_DOUBLE_EQ(center.y(), -2.0 + 1.5 * 0.5);
}

TEST_F(MapReaderTest, NegateScaleRawAndAbsolutePaths) {
  const std::string image = Write("elsewhere/m.pgm", Pgm());
  RosMap negated = ReadRosMap(Write("a.yaml", Yaml(image, "1")));
  EXPECT_EQ(negated.image_path, image);
  EXPECT_EQ(negated.ValueAt(0, 1), 0);    // black is free when negated
  EXPECT_EQ(negated.ValueAt(0, 0), 100);  // white is occupied
  EXPECT_EQ(negated.ValueAt(1, 0), -1);   // p = 0.39

  const RosMap scale =
      ReadRosMap(Write("b.yaml", Yaml(image, "0", "mode: scale\n")));
  EXPECT_EQ(scale.mode, RosMapMode::kScale);
  // p = 155/255: 1 + 98 (p - 0.196) / (0.65 - 0.196), truncated.
  const double p = 155.0 / 255.0;
  EXPECT_EQ(scale.ValueAt(1, 0),
            static_cast<int>(1 + 98 * (p - 0.196) / (0.65 - 0.196)));
  EXPECT_EQ(scale.ValueAt(0, 1), 100);
  EXPECT_EQ(scale.StateAt(1, 0), CellState::kUnknown);

  const RosMap raw =
      ReadRosMap(Write("c.yaml", Yaml(image, "0", "mode: raw\n")));
  EXPECT_EQ(raw.ValueAt(1, 0), 100);
  EXPECT_EQ(raw.ValueAt(0, 0), 255);
  // No mode: trinary.
  EXPECT_EQ(ReadRosMap(Write("d.yaml", Yaml(image, "0", ""))).mode,
            RosMapMode::kTrinary);
}

TEST_F(MapReaderTest, PlainAndSixteenBitPgm) {
  const PgmImage plain = ParsePgm("P2 2 1 15\n0 # dark\n 15\n", "p.pgm");
  ASSERT_EQ(plain.pixels.size(), 2u);
  EXPECT_EQ(plain.pixels[0], 0);
  EXPECT_EQ(plain.pixels[1], 255);
  const PgmImage wide =
      ParsePgm(std::string("P5 2 1 65535\n\x80\x00\xff\xff", 17), "w.pgm");
  ASSERT_EQ(wide.pixels.size(), 2u);
  EXPECT_EQ(wide.pixels[0], 128);
  EXPECT_EQ(wide.pixels[1], 255);
}

// Each bad file: an InputError naming the file (and the YAML line).
TEST_F(MapReaderTest, BadInputIsAnInputErrorNamingTheFile) {
  Write("map.pgm", Pgm());
  const std::string base = Yaml("map.pgm");
  struct Case {
    std::string yaml;
    std::string expected;  // in the message
  };
  auto without = [&](const std::string& key) {
    std::string text = base;
    const size_t at = text.find(key + ":");
    return text.erase(at, text.find('\n', at) + 1 - at);
  };
  auto replaced = [&](const std::string& from, const std::string& to) {
    std::string text = base;
    return text.replace(text.find(from), from.size(), to);
  };
  const Case cases[] = {
      {without("image"), "missing `image`"},
      {without("resolution"), "missing `resolution`"},
      {without("origin"), "missing `origin`"},
      {without("negate"), "missing `negate`"},
      {without("occupied_thresh"), "missing `occupied_thresh`"},
      {without("free_thresh"), "missing `free_thresh`"},
      {replaced("0.5", "-1"), ":2: `resolution` must be > 0"},
      {replaced("0.5", ".nan"), ":2: `resolution` must be a finite number"},
      {replaced("0.5", "fine"), ":2: `resolution` must be a finite number"},
      {replaced("[1.0, -2.0, 0.0]", "[1.0, -2.0]"), ":3: `origin` must be"},
      {replaced("negate: 0", "negate: 2"), ":4: `negate` must be 0 or 1"},
      {replaced("0.196", "0.7"), ":6: `free_thresh` must be in"},
      {replaced("0.65", "1.5"), ":5: `occupied_thresh` must be in [0, 1]"},
      {replaced("mode: trinary", "mode: fancy"), ":7: `mode` must be"},
      {"image: [1, 2\n", "not valid YAML"},
      {"- a\n- list\n", "expected a map_server YAML mapping"},
      {"", "expected a map_server YAML mapping"},
  };
  int index = 0;
  for (const Case& c : cases) {
    const std::string path =
        Write("bad" + std::to_string(index++) + ".yaml", c.yaml);
    try {
      ReadRosMap(path);
      ADD_FAILURE() << "read:\n" << c.yaml;
    } catch (const InputError& error) {
      const std::string message = error.what();
      EXPECT_EQ(message.rfind(path, 0), 0u) << message;
      EXPECT_NE(message.find(c.expected), std::string::npos)
          << "expected '" << c.expected << "' in: " << message;
    }
  }
  // The image: missing, a folder, not a PGM, truncated, absurd sizes.
  const std::string pgm = Pgm();
  const std::pair<std::string, std::string> images[] = {
      {"", "not a PGM image"},
      {"\x89PNG\r\n", "not a PGM image"},
      {"P5\n3 2\n255\n\x01", "truncated"},
      {"P5\n3\n", "expected the height"},
      {"P5\n100000 100000\n255\n", "more than this reader accepts"},
      {"P5\n999999999999 1\n255\n", "larger than"},
      {"P5\n0 2\n255\n", "must be > 0"},
      {"P5\n1 1\n70000\n\x01", "larger than"},
      {"P5\n1 1\n255", "no whitespace"},
      {"P2\n2 1\n10\n3 11\n", "above the maximum"},
      {"P2\n2 1\n10\n3 x\n", "expected the next pixel value"},
  };
  index = 0;
  for (const auto& [bytes, expected] : images) {
    const std::string image = "img" + std::to_string(index++) + ".pgm";
    const std::string image_path = Write(image, bytes);
    const std::string yaml = Write(image + ".yaml", Yaml(image));
    try {
      ReadRosMap(yaml);
      ADD_FAILURE() << "read image " << index;
    } catch (const InputError& error) {
      const std::string message = error.what();
      EXPECT_EQ(message.rfind(image_path, 0), 0u) << message;
      EXPECT_NE(message.find(expected), std::string::npos)
          << "expected '" << expected << "' in: " << message;
    }
  }
  EXPECT_THROW(ReadRosMap(Write("absent.yaml", Yaml("absent.pgm"))),
               InputError);
  fs::create_directories(folder_ / "folder.pgm");
  EXPECT_THROW(ReadRosMap(Write("folder.yaml", Yaml("folder.pgm"))),
               InputError);
  EXPECT_THROW(ReadRosMap((folder_ / "no.yaml").string()), InputError);
}

}  // namespace
}  // namespace stripeslam
