#include "backend/map/map_reader.h"

#include "frontend/io/input_error.h"

#include <yaml-cpp/yaml.h>

#include <cctype>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>

namespace stripeslam {
namespace {

// More pixels than any map we would write (20 km x 20 km at 1 m, or a
// 2.5 km square at 5 cm, fits); a header asking for more is corrupt.
constexpr int64_t kMaxPixels = int64_t{1} << 28;

int LineOf(const YAML::Node& node) {
  const YAML::Mark mark = node.Mark();
  return mark.is_null() ? 0 : mark.line + 1;
}

// A required scalar key of the map's top-level mapping.
YAML::Node Required(const YAML::Node& root,
                    const char* key,
                    const std::string& path,
                    const char* what) {
  const YAML::Node node = root[key];
  if (!node) {
    throw InputError(path,
                     0,
                     std::string("missing `") + key + "` (" + what +
                         "); map_server needs it");
  }
  return node;
}

double FiniteNumber(const YAML::Node& node,
                    const std::string& key,
                    const std::string& path) {
  double value = 0;
  if (!node.IsScalar() || !YAML::convert<double>::decode(node, value) ||
      !std::isfinite(value)) {
    throw InputError(path,
                     LineOf(node),
                     "`" + key + "` must be a finite number, got '" +
                         (node.IsScalar() ? node.Scalar() : "a non-scalar") +
                         "'");
  }
  return value;
}

std::string ReadBytes(const std::string& path, const char* what) {
  std::error_code error;
  if (std::filesystem::is_directory(path, error)) {
    throw InputError(
        path, 0, std::string("is a folder; expected the ") + what + " file");
  }
  std::ifstream in(path, std::ios::binary);
  if (!in) {
    throw InputError(
        path,
        0,
        std::string("cannot read the ") + what + " (missing or not readable)");
  }
  std::ostringstream contents;
  contents << in.rdbuf();
  if (in.bad()) {
    throw InputError(path, 0, std::string("cannot read the ") + what);
  }
  return contents.str();
}

// Reads the PGM header's tokens: whitespace and '#' comments between them.
class PgmHeader {
 public:
  PgmHeader(const std::string& bytes, const std::string& path)
      : bytes_(bytes), path_(path) {}

  // A non-negative decimal integer no larger than `max`.
  int64_t Number(const char* what, int64_t max) {
    SkipSpaceAndComments();
    if (position_ >= bytes_.size() ||
        !std::isdigit(static_cast<unsigned char>(bytes_[position_]))) {
      throw InputError(path_,
                       0,
                       std::string("PGM header: expected the ") + what +
                           " (a number); is this a PGM image?");
    }
    int64_t value = 0;
    while (position_ < bytes_.size() &&
           std::isdigit(static_cast<unsigned char>(bytes_[position_]))) {
      value = value * 10 + (bytes_[position_++] - '0');
      if (value > max) {
        throw InputError(path_,
                         0,
                         std::string("PGM header: the ") + what +
                             " is larger than " + std::to_string(max));
      }
    }
    return value;
  }
  size_t position() const { return position_; }
  void Skip(size_t count) { position_ += count; }

 private:
  void SkipSpaceAndComments() {
    while (position_ < bytes_.size()) {
      const char c = bytes_[position_];
      if (c == '#') {
        while (position_ < bytes_.size() && bytes_[position_] != '\n' &&
               bytes_[position_] != '\r') {
          ++position_;
        }
      } else if (std::isspace(static_cast<unsigned char>(c))) {
        ++position_;
      } else {
        return;
      }
    }
  }

  const std::string& bytes_;
  const std::string& path_;
  size_t position_ = 0;
};

}  // namespace

CellState RosMap::StateAt(int column, int row_from_bottom) const {
  if (mode == RosMapMode::kRaw) return CellState::kUnknown;
  const int16_t value = ValueAt(column, row_from_bottom);
  if (value == 100) return CellState::kOccupied;
  if (value == 0) return CellState::kFree;
  return CellState::kUnknown;
}

Eigen::Vector2d RosMap::CellCenterInWorld(int column,
                                          int row_from_bottom) const {
  const Eigen::Vector2d in_map((column + 0.5) * resolution_meters,
                               (row_from_bottom + 0.5) * resolution_meters);
  const double c = std::cos(origin.z()), s = std::sin(origin.z());
  return Eigen::Vector2d(origin.x() + c * in_map.x() - s * in_map.y(),
                         origin.y() + s * in_map.x() + c * in_map.y());
}

RosMap ParseRosMapYaml(const std::string& yaml_text,
                       const std::string& yaml_path) {
  YAML::Node root;
  try {
    root = YAML::Load(yaml_text);
  } catch (const YAML::Exception& error) {
    throw InputError(yaml_path,
                     error.mark.is_null() ? 0 : error.mark.line + 1,
                     "not valid YAML: " + error.msg);
  }
  if (!root.IsMap()) {
    throw InputError(yaml_path,
                     LineOf(root),
                     "expected a map_server YAML mapping (image, resolution, "
                     "origin, negate, occupied_thresh, free_thresh)");
  }
  RosMap map;
  map.yaml_path = yaml_path;
  try {
    const YAML::Node image =
        Required(root, "image", yaml_path, "the image file");
    if (!image.IsScalar() || image.Scalar().empty()) {
      throw InputError(
          yaml_path, LineOf(image), "`image` must name the image file");
    }
    std::filesystem::path image_path = image.Scalar();
    if (image_path.is_relative()) {
      image_path = std::filesystem::path(yaml_path).parent_path() / image_path;
    }
    map.image_path = image_path.string();

    const YAML::Node resolution =
        Required(root, "resolution", yaml_path, "metres per pixel");
    map.resolution_meters = FiniteNumber(resolution, "resolution", yaml_path);
    if (!(map.resolution_meters > 0)) {
      throw InputError(yaml_path,
                       LineOf(resolution),
                       "`resolution` must be > 0 (metres per pixel)");
    }

    const YAML::Node origin =
        Required(root, "origin", yaml_path, "[x, y, yaw] of the lower left");
    if (!origin.IsSequence() || origin.size() != 3) {
      throw InputError(yaml_path,
                       LineOf(origin),
                       "`origin` must be [x, y, yaw] (metres, radians)");
    }
    for (int k = 0; k < 3; ++k) {
      map.origin(k) = FiniteNumber(origin[k], "origin", yaml_path);
    }

    // map_server reads negate as an integer; true/false are accepted too.
    const YAML::Node negate = Required(root, "negate", yaml_path, "0 or 1");
    const std::string negate_text = negate.IsScalar() ? negate.Scalar() : "";
    if (negate_text == "0" || negate_text == "false") {
      map.negate = false;
    } else if (negate_text == "1" || negate_text == "true") {
      map.negate = true;
    } else {
      throw InputError(yaml_path,
                       LineOf(negate),
                       "`negate` must be 0 or 1, got '" + negate_text + "'");
    }

    const YAML::Node occupied = Required(
        root, "occupied_thresh", yaml_path, "occupancy above which a cell is");
    const YAML::Node free = Required(
        root, "free_thresh", yaml_path, "occupancy below which a cell is free");
    map.occupied_thresh = FiniteNumber(occupied, "occupied_thresh", yaml_path);
    map.free_thresh = FiniteNumber(free, "free_thresh", yaml_path);
    if (!(map.occupied_thresh >= 0 && map.occupied_thresh <= 1)) {
      throw InputError(
          yaml_path, LineOf(occupied), "`occupied_thresh` must be in [0, 1]");
    }
    if (!(map.free_thresh >= 0 && map.free_thresh < map.occupied_thresh)) {
      throw InputError(yaml_path,
                       LineOf(free),
                       "`free_thresh` must be in [0, occupied_thresh)");
    }

    if (const YAML::Node mode = root["mode"]) {
      const std::string text = mode.IsScalar() ? mode.Scalar() : "";
      if (text == "trinary") {
        map.mode = RosMapMode::kTrinary;
      } else if (text == "scale") {
        map.mode = RosMapMode::kScale;
      } else if (text == "raw") {
        map.mode = RosMapMode::kRaw;
      } else {
        throw InputError(
            yaml_path,
            LineOf(mode),
            "`mode` must be trinary, scale or raw, got '" + text + "'");
      }
    }
  } catch (const YAML::Exception& error) {
    // Belt and braces: a conversion this code did not foresee.
    throw InputError(yaml_path,
                     error.mark.is_null() ? 0 : error.mark.line + 1,
                     "unexpected YAML: " + error.msg);
  }
  return map;
}

PgmImage ParsePgm(const std::string& bytes, const std::string& path) {
  if (bytes.size() < 2 || bytes[0] != 'P' ||
      (bytes[1] != '5' && bytes[1] != '2')) {
    throw InputError(path,
                     0,
                     "not a PGM image (expected 'P5' or 'P2' at the start); "
                     "convert the map image to PGM");
  }
  const bool binary = bytes[1] == '5';
  PgmHeader header(bytes, path);
  header.Skip(2);
  PgmImage image;
  image.width = static_cast<int>(header.Number("width", kMaxPixels));
  image.height = static_cast<int>(header.Number("height", kMaxPixels));
  const int64_t max_value = header.Number("maximum value", 65535);
  if (image.width == 0 || image.height == 0 || max_value == 0) {
    throw InputError(
        path, 0, "PGM header: width, height and maximum value must be > 0");
  }
  const int64_t count = int64_t{image.width} * image.height;
  if (count > kMaxPixels) {
    throw InputError(path,
                     0,
                     "PGM header: " + std::to_string(image.width) + " x " +
                         std::to_string(image.height) +
                         " pixels is more than this reader accepts");
  }
  const int bytes_per_sample = max_value > 255 ? 2 : 1;
  auto scaled = [&](int64_t value) -> uint8_t {
    if (value > max_value) {
      throw InputError(path,
                       0,
                       "a pixel value " + std::to_string(value) +
                           " is above the maximum " +
                           std::to_string(max_value));
    }
    return static_cast<uint8_t>((value * 255 + max_value / 2) / max_value);
  };
  if (binary) {
    // Exactly one whitespace character ends the header.
    const size_t start = header.position() + 1;
    if (header.position() >= bytes.size() ||
        !std::isspace(static_cast<unsigned char>(bytes[header.position()]))) {
      throw InputError(path, 0, "PGM header: no whitespace before the pixels");
    }
    const size_t needed = static_cast<size_t>(count) * bytes_per_sample;
    if (bytes.size() - start < needed) {
      throw InputError(path,
                       0,
                       "truncated: " + std::to_string(bytes.size() - start) +
                           " bytes of pixels, the header needs " +
                           std::to_string(needed));
    }
    image.pixels.resize(static_cast<size_t>(count));
    for (size_t k = 0; k < image.pixels.size(); ++k) {
      const unsigned char* p = reinterpret_cast<const unsigned char*>(
          bytes.data() + start + k * bytes_per_sample);
      image.pixels[k] =
          scaled(bytes_per_sample == 2 ? (p[0] << 8) | p[1] : p[0]);
    }
  } else {
    // Plain PGM: each sample takes at least two characters.
    if (static_cast<int64_t>(bytes.size() - header.position()) < count) {
      throw InputError(
          path, 0, "truncated: fewer samples than the header says");
    }
    image.pixels.resize(static_cast<size_t>(count));
    for (uint8_t& pixel : image.pixels) {
      pixel = scaled(header.Number("next pixel value", 65535));
    }
  }
  return image;
}

void ApplyMapServerRules(const PgmImage& image, RosMap* map) {
  map->width = image.width;
  map->height = image.height;
  map->values.assign(image.pixels.size(), -1);
  for (int row = 0; row < image.height; ++row) {
    const int row_from_bottom = image.height - 1 - row;
    for (int column = 0; column < image.width; ++column) {
      int color = image.pixels[static_cast<size_t>(row) * image.width + column];
      if (map->negate) color = 255 - color;
      int16_t value = -1;
      const double occupancy = (255 - color) / 255.0;
      if (map->mode == RosMapMode::kRaw) {
        value = static_cast<int16_t>(color);
      } else if (occupancy > map->occupied_thresh) {
        value = 100;
      } else if (occupancy < map->free_thresh) {
        value = 0;
      } else if (map->mode == RosMapMode::kScale) {
        const double ratio = (occupancy - map->free_thresh) /
                             (map->occupied_thresh - map->free_thresh);
        value = static_cast<int16_t>(1 + 98 * ratio);
      }
      map->values[static_cast<size_t>(row_from_bottom) * image.width + column] =
          value;
    }
  }
}

RosMap ReadRosMap(const std::string& yaml_path) {
  RosMap map = ParseRosMapYaml(ReadBytes(yaml_path, "map YAML"), yaml_path);
  const PgmImage image =
      ParsePgm(ReadBytes(map.image_path, "map image"), map.image_path);
  ApplyMapServerRules(image, &map);
  return map;
}

}  // namespace stripeslam
