#include "backend/output/point_cloud_file.h"

#include "backend/output/binary_io.h"

namespace stripeslam {

std::string FormatPointCloudPly(const std::vector<MapScan>& scans) {
  size_t count = 0;
  for (const MapScan& scan : scans) count += scan.points_in_base.size();
  ByteWriter body;
  body.Reserve(count * 12);
  for (const MapScan& scan : scans) {
    for (const Eigen::Vector3f& point_in_base : scan.points_in_base) {
      const Eigen::Vector2d xy_in_world =
          scan.world_from_base *
          Eigen::Vector2d(point_in_base.x(), point_in_base.y());
      body.Put(static_cast<float>(xy_in_world.x()));
      body.Put(static_cast<float>(xy_in_world.y()));
      body.Put(point_in_base.z());
    }
  }
  std::string out =
      "ply\nformat binary_little_endian 1.0\n"
      "comment stripeslam: stripe points in world (metres)\n"
      "element vertex " +
      std::to_string(count) +
      "\nproperty float x\nproperty float y\nproperty float z\nend_header\n";
  out += body.bytes();
  return out;
}

}  // namespace stripeslam
