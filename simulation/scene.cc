#include "simulation/scene.h"

#include "frontend/io/input_error.h"
#include "simulation/random.h"

#include <yaml-cpp/yaml.h>

#include <cmath>
#include <filesystem>
#include <map>

namespace stripeslam {
namespace {

constexpr double kWallHeight = 0.3;

Material Gray(double albedo, double contrast, double scale) {
  Material m;
  m.albedo_bgr = Eigen::Vector3d::Constant(albedo);
  m.texture_contrast = contrast;
  m.texture_scale_meters = scale;
  return m;
}

// A light and a dark wall material, and a floor, tinted by the seed.
struct Palette {
  int light = 0, dark = 0;
};
Palette AddPalette(uint64_t seed, double light_albedo, World* world) {
  Rng rng(HashCombine(seed, 0x5CE7E));
  const auto tint = [&rng](double level) {
    return Eigen::Vector3d(level * rng.Uniform(0.85, 1.1),
                           level * rng.Uniform(0.9, 1.05),
                           level * rng.Uniform(0.9, 1.05));
  };
  Material light = Gray(light_albedo, 0.3, 0.06);
  light.albedo_bgr = tint(light_albedo);
  Material dark = Gray(0.18, 0.4, 0.04);
  dark.albedo_bgr = tint(0.18);
  Palette palette;
  palette.light = world->AddMaterial(light);
  palette.dark = world->AddMaterial(dark);
  Material floor = Gray(0.3, 0.35, 0.08);
  floor.albedo_bgr = Eigen::Vector3d(0.22, 0.28, 0.34) * rng.Uniform(0.9, 1.1);
  world->floor_material() = floor;
  return palette;
}

Scene Hallway(uint64_t seed) {
  Scene scene;
  scene.name = "hallway";
  const Palette p = AddPalette(seed, 0.75, &scene.world);
  World& w = scene.world;
  w.AddWall({-0.4, 0.3}, {5.4, 0.3}, kWallHeight, p.light);
  w.AddWall({-0.4, -0.3}, {5.4, -0.3}, kWallHeight, p.light);
  w.AddWall({-0.4, -0.3}, {-0.4, 0.3}, kWallHeight, p.dark);
  w.AddWall({5.4, -0.3}, {5.4, 0.3}, kWallHeight, p.dark);
  // Pillars along the walls break the corridor's symmetry along x.
  w.AddBox({1.3, 0.25}, {0.12, 0.1}, 0, kWallHeight, p.dark);
  w.AddBox({2.9, -0.25}, {0.16, 0.1}, 0, kWallHeight, p.dark);
  w.AddBox({4.1, 0.25}, {0.1, 0.1}, 0, kWallHeight, p.dark);
  scene.route = {{0, 0}, {4.8, 0}};
  scene.light_level = 170;
  return scene;
}

Scene Curve(uint64_t seed) {
  Scene scene;
  scene.name = "curve";
  const Palette p = AddPalette(seed, 0.6, &scene.world);
  World& w = scene.world;
  // A 0.6 m corridor: 0.6 m straight, then an arc of radius 3 m over 80
  // degrees turning left, then 0.6 m straight.
  const double radius = 3.0, half_width = 0.3;
  const Eigen::Vector2d center(0.6, radius);
  const double sweep = DegreesToRadians(80);
  const int steps = 16;
  std::vector<Eigen::Vector2d> left, right, middle;
  const auto push = [&](const Eigen::Vector2d& on_center,
                        const Eigen::Vector2d& normal_left) {
    middle.push_back(on_center);
    left.push_back(on_center + half_width * normal_left);
    right.push_back(on_center - half_width * normal_left);
  };
  push({-0.4, 0}, {0, 1});
  for (int i = 0; i <= steps; ++i) {
    const double a = -kPi / 2 + sweep * i / steps;
    const Eigen::Vector2d radial(std::cos(a), std::sin(a));
    push(center + radius * radial, -radial);
  }
  const double a_end = -kPi / 2 + sweep;
  const Eigen::Vector2d tangent(-std::sin(a_end), std::cos(a_end));
  const Eigen::Vector2d radial_end(std::cos(a_end), std::sin(a_end));
  push(middle.back() + 1.0 * tangent, -radial_end);
  w.AddPolyline(left, false, kWallHeight, p.dark);
  w.AddPolyline(right, false, kWallHeight, p.light);
  w.AddWall(left.front(), right.front(), kWallHeight, p.light);
  w.AddWall(left.back(), right.back(), kWallHeight, p.dark);
  scene.route.assign(middle.begin() + 1, middle.end());
  scene.route.front() = Eigen::Vector2d(0, 0);
  scene.route.back() -= 0.25 * tangent;
  scene.light_level = 110;
  return scene;
}

Scene Loop(uint64_t seed) {
  Scene scene;
  scene.name = "loop";
  const Palette p = AddPalette(seed, 0.7, &scene.world);
  World& w = scene.world;
  // Outer 4 x 3 m; the inner block makes corridors 0.6 (south), 0.55
  // (east), 0.65 (north) and 0.7 m (west) wide.
  w.AddPolyline({{0, 0}, {4, 0}, {4, 3}, {0, 3}}, true, kWallHeight, p.light);
  w.AddWall({0.7, 0.6}, {3.45, 0.6}, kWallHeight, p.dark);
  w.AddWall({3.45, 0.6}, {3.45, 2.35}, kWallHeight, p.light);
  w.AddWall({3.45, 2.35}, {0.7, 2.35}, kWallHeight, p.dark);
  w.AddWall({0.7, 2.35}, {0.7, 0.6}, kWallHeight, p.light);
  // A few landmarks so the corridors are not self-similar.
  w.AddBox({1.6, 0.07}, {0.3, 0.14}, 0, kWallHeight, p.dark);
  w.AddBox({3.95, 1.9}, {0.1, 0.25}, 0, kWallHeight, p.dark);
  w.AddBox({2.2, 2.42}, {0.5, 0.14}, 0, kWallHeight, p.light);
  w.AddWall({0.0, 1.2}, {0.2, 1.4}, kWallHeight, p.dark);
  const double x_west = 0.35, x_east = 3.725, y_south = 0.3, y_north = 2.675;
  scene.route = {{2.0, y_south},
                 {x_east, y_south},
                 {x_east, y_north},
                 {x_west, y_north},
                 {x_west, y_south}};
  scene.route_closed = true;
  scene.laps = 1.5;
  scene.light_level = 140;
  return scene;
}

Scene Rooms(uint64_t seed) {
  Scene scene;
  scene.name = "rooms";
  const Palette p = AddPalette(seed, 0.8, &scene.world);
  World& w = scene.world;
  // Four rooms of 1.6 x 1.4 m in a 2 x 2 grid with a doorway (0.6 m) in
  // each inner wall, so the route can go round through all four.
  w.AddPolyline(
      {{0, 0}, {3.2, 0}, {3.2, 2.8}, {0, 2.8}}, true, kWallHeight, p.light);
  // Inner wall x = 1.6, doorways at y in [0.4, 1.0] and [1.8, 2.4].
  w.AddWall({1.6, 0}, {1.6, 0.4}, kWallHeight, p.dark);
  w.AddWall({1.6, 1.0}, {1.6, 1.8}, kWallHeight, p.dark);
  w.AddWall({1.6, 2.4}, {1.6, 2.8}, kWallHeight, p.dark);
  // Inner wall y = 1.4, doorways at x in [0.5, 1.1] and [2.1, 2.7].
  w.AddWall({0, 1.4}, {0.5, 1.4}, kWallHeight, p.light);
  w.AddWall({1.1, 1.4}, {2.1, 1.4}, kWallHeight, p.light);
  w.AddWall({2.7, 1.4}, {3.2, 1.4}, kWallHeight, p.light);
  // Furniture.
  w.AddBox({2.9, 2.5}, {0.3, 0.3}, 0.3, kWallHeight, p.dark);
  w.AddBox({0.25, 0.3}, {0.3, 0.4}, 0, 0.2, p.dark);
  w.AddBox({2.95, 0.25}, {0.4, 0.2}, 0, kWallHeight, p.light);
  scene.route = {{0.8, 0.7}, {2.4, 0.7}, {2.4, 2.1}, {0.8, 2.1}};
  scene.route_closed = true;
  scene.laps = 1.25;
  scene.light_level = 190;
  return scene;
}

// YAML helpers: every error names the file and line.
struct YamlReader {
  std::string path;

  [[noreturn]] void Fail(const YAML::Node& node,
                         const std::string& what) const {
    throw InputError(path, node.Mark().line + 1, what);
  }
  double Number(const YAML::Node& node, const std::string& what) const {
    try {
      const double value = node.as<double>();
      if (!std::isfinite(value)) Fail(node, "'" + what + "' must be finite");
      return value;
    } catch (const YAML::Exception&) {
      Fail(node, "'" + what + "' must be a number");
    }
  }
  Eigen::Vector2d Point(const YAML::Node& node, const std::string& what) const {
    if (!node.IsSequence() || node.size() != 2) {
      Fail(node, "'" + what + "' must be a list [x, y] in metres");
    }
    return {Number(node[0], what), Number(node[1], what)};
  }
  std::vector<Eigen::Vector2d> Points(const YAML::Node& node,
                                      const std::string& what) const {
    if (!node.IsSequence() || node.size() < 2) {
      Fail(node, "'" + what + "' must be a list of at least two [x, y]");
    }
    std::vector<Eigen::Vector2d> points;
    for (const auto& item : node) points.push_back(Point(item, what));
    return points;
  }
  Material ReadMaterial(const YAML::Node& node) const {
    Material m;
    if (!node.IsMap()) Fail(node, "a material must be a mapping");
    if (const YAML::Node albedo = node["albedo"]) {
      if (albedo.IsSequence()) {
        if (albedo.size() != 3)
          Fail(albedo, "albedo must be [b, g, r] or one number");
        m.albedo_bgr = Eigen::Vector3d(Number(albedo[0], "albedo"),
                                       Number(albedo[1], "albedo"),
                                       Number(albedo[2], "albedo"));
      } else {
        m.albedo_bgr.setConstant(Number(albedo, "albedo"));
      }
    }
    if (node["texture_contrast"]) {
      m.texture_contrast = Number(node["texture_contrast"], "texture_contrast");
    }
    if (node["texture_scale"]) {
      m.texture_scale_meters = Number(node["texture_scale"], "texture_scale");
      if (m.texture_scale_meters <= 0) {
        Fail(node["texture_scale"], "texture_scale must be positive (metres)");
      }
    }
    return m;
  }
};

}  // namespace

SE2d Scene::StartPose() const {
  if (route.size() < 2)
    return SE2d(
        route.empty() ? 0 : route[0].x(), route.empty() ? 0 : route[0].y(), 0);
  const Eigen::Vector2d d = route[1] - route[0];
  return SE2d(route[0].x(), route[0].y(), std::atan2(d.y(), d.x()));
}

std::vector<std::string> BuiltinSceneNames() {
  return {"hallway", "curve", "loop", "rooms"};
}

Scene BuiltinScene(const std::string& name, uint64_t seed) {
  if (name == "hallway") return Hallway(seed);
  if (name == "curve") return Curve(seed);
  if (name == "loop") return Loop(seed);
  if (name == "rooms") return Rooms(seed);
  throw InputError(name,
                   0,
                   "unknown scene: use hallway, curve, loop, rooms or a "
                   "floor-plan .yaml file (docs/simulation.md)");
}

Scene LoadSceneFile(const std::string& path) {
  if (!std::filesystem::exists(path)) {
    throw InputError(path, 0, "scene file is missing");
  }
  YAML::Node root;
  try {
    root = YAML::LoadFile(path);
  } catch (const YAML::Exception& e) {
    throw InputError(path, e.mark.line + 1, "YAML error: " + e.msg);
  }
  const YamlReader r{path};
  if (!root.IsMap()) throw InputError(path, 1, "expected a YAML mapping");
  if (root["format"] &&
      root["format"].as<std::string>("") != "stripe-scene/1") {
    r.Fail(root["format"], "format must be 'stripe-scene/1'");
  }
  Scene scene;
  scene.name = root["name"] ? root["name"].as<std::string>("scene")
                            : std::filesystem::path(path).stem().string();
  const double default_height =
      root["wall_height"] ? r.Number(root["wall_height"], "wall_height")
                          : kWallHeight;
  if (root["light_level"]) {
    scene.light_level = r.Number(root["light_level"], "light_level");
  }
  std::map<std::string, int> materials = {{"default", 0}};
  if (const YAML::Node m = root["materials"]) {
    if (!m.IsMap()) r.Fail(m, "'materials' must map names to materials");
    for (const auto& item : m) {
      materials[item.first.as<std::string>()] =
          scene.world.AddMaterial(r.ReadMaterial(item.second));
    }
  }
  if (const YAML::Node floor = root["floor"]) {
    scene.world.floor_material() = r.ReadMaterial(floor);
  }
  const auto material_of = [&](const YAML::Node& item) {
    if (!item["material"]) return 0;
    const std::string name = item["material"].as<std::string>("");
    const auto it = materials.find(name);
    if (it == materials.end()) {
      r.Fail(item["material"], "unknown material '" + name + "'");
    }
    return it->second;
  };
  const auto height_of = [&](const YAML::Node& item) {
    return item["height"] ? r.Number(item["height"], "height") : default_height;
  };
  const YAML::Node walls = root["walls"];
  if (!walls || !walls.IsSequence()) {
    throw InputError(path, 1, "missing 'walls': a list of wall polylines");
  }
  for (const auto& item : walls) {
    if (item.IsSequence()) {  // [x1, y1, x2, y2]
      if (item.size() != 4)
        r.Fail(item, "a wall list must be [x1, y1, x2, y2]");
      scene.world.AddWall({r.Number(item[0], "x1"), r.Number(item[1], "y1")},
                          {r.Number(item[2], "x2"), r.Number(item[3], "y2")},
                          default_height);
    } else if (item["points"]) {
      scene.world.AddPolyline(r.Points(item["points"], "points"),
                              item["closed"] && item["closed"].as<bool>(false),
                              height_of(item),
                              material_of(item));
    } else if (item["from"] && item["to"]) {
      scene.world.AddWall(r.Point(item["from"], "from"),
                          r.Point(item["to"], "to"),
                          height_of(item),
                          material_of(item));
    } else {
      r.Fail(item,
             "a wall needs 'points:' or 'from:'/'to:' or [x1, y1, x2, y2]");
    }
  }
  if (const YAML::Node boxes = root["boxes"]) {
    for (const auto& item : boxes) {
      if (!item["center"] || !item["size"]) {
        r.Fail(item, "a box needs 'center: [x, y]' and 'size: [sx, sy]'");
      }
      scene.world.AddBox(r.Point(item["center"], "center"),
                         r.Point(item["size"], "size"),
                         item["yaw"] ? r.Number(item["yaw"], "yaw") : 0.0,
                         height_of(item),
                         material_of(item));
    }
  }
  const YAML::Node route = root["route"];
  if (!route || !route["waypoints"]) {
    throw InputError(path, 1, "missing 'route: {waypoints: [[x, y], ...]}'");
  }
  scene.route = r.Points(route["waypoints"], "waypoints");
  scene.route_closed = route["closed"] && route["closed"].as<bool>(false);
  if (route["laps"]) scene.laps = r.Number(route["laps"], "laps");
  if (scene.laps <= 0) r.Fail(route["laps"], "laps must be positive");
  return scene;
}

Scene ResolveScene(const std::string& name_or_file, uint64_t seed) {
  const std::filesystem::path p(name_or_file);
  if (p.extension() == ".yaml" || p.extension() == ".yml") {
    return LoadSceneFile(name_or_file);
  }
  return BuiltinScene(name_or_file, seed);
}

void AddDistractors(uint64_t seed, Scene* scene) {
  Rng rng(HashCombine(seed, 0xD157));
  World& world = scene->world;
  const size_t num_walls = world.walls().size();
  if (num_walls == 0) return;
  // Red posters on a few walls: each wall gets its own copy of its material
  // with the patch, so the other walls stay plain.
  const int count = std::max<int>(2, static_cast<int>(num_walls) / 4);
  for (int k = 0; k < count; ++k) {
    const size_t index = static_cast<size_t>(rng.NextBits() % num_walls);
    Wall& wall = (*world.mutable_walls())[index];
    const double length = (wall.b - wall.a).norm();
    if (length < 0.3) continue;
    Material material = world.materials()[wall.material];
    Material::Patch patch;
    const double width = rng.Uniform(0.08, std::min(0.3, 0.5 * length));
    patch.s_min = rng.Uniform(0, length - width);
    patch.s_max = patch.s_min + width;
    patch.z_min = rng.Uniform(0.02, 0.12);
    patch.z_max = patch.z_min + rng.Uniform(0.05, 0.15);
    patch.albedo_bgr = Eigen::Vector3d(
        rng.Uniform(0.02, 0.1), rng.Uniform(0.02, 0.1), rng.Uniform(0.5, 0.9));
    material.patches.push_back(patch);
    wall.material = world.AddMaterial(material);
  }
}

}  // namespace stripeslam
