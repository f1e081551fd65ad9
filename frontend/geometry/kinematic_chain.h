#pragma once

#include "frontend/geometry/angle.h"
#include "frontend/geometry/rigid3.h"

#include <Eigen/Core>

#include <string>
#include <vector>

namespace stripeslam {

// One link of a URDF-style chain: a fixed offset `origin`, then (for a
// revolute joint) a rotation by the joint's value about `axis`.
struct ChainLink {
  std::string name;  // joint name, or the fixed link's name (e.g. "cam0")
  bool is_joint = false;
  Eigen::Vector3d origin_xyz = Eigen::Vector3d::Zero();
  Eigen::Vector3d origin_rpy = Eigen::Vector3d::Zero();
  Eigen::Vector3d axis = Eigen::Vector3d::UnitZ();  // unit, joints only
};

// The chain body -> ... -> cam0 of run.yaml, evaluated at joint values.
class KinematicChain {
 public:
  KinematicChain() = default;
  explicit KinematicChain(std::vector<ChainLink> links);

  const std::vector<ChainLink>& links() const { return links_; }
  // Joint names in chain order; joint values are passed in this order.
  const std::vector<std::string>& joint_names() const { return joint_names_; }
  int num_joints() const { return static_cast<int>(joint_names_.size()); }
  // Index of a joint in joint_names(), or -1.
  int JointIndex(const std::string& name) const;

  // body_from_cam0 at the given joint values (chain order, radians).
  template <typename T>
  Rigid3<T> BodyFromCamera(const T* joint_values) const {
    Rigid3<T> body_from_link;
    int joint = 0;
    for (const ChainLink& link : links_) {
      const Rigid3<T> offset =
          RigidFromXyzRpy<double>(link.origin_xyz, link.origin_rpy)
              .template cast<T>();
      body_from_link = body_from_link * offset;
      if (link.is_joint) {
        const Eigen::Matrix<T, 3, 1> axis = link.axis.cast<T>();
        body_from_link = body_from_link *
                         Rigid3<T>(AxisAngleRotation(axis, joint_values[joint]),
                                   Eigen::Matrix<T, 3, 1>::Zero());
        ++joint;
      }
    }
    return body_from_link;
  }
  Rigid3d BodyFromCamera(const std::vector<double>& joint_values) const {
    return BodyFromCamera<double>(joint_values.data());
  }

 private:
  std::vector<ChainLink> links_;
  std::vector<std::string> joint_names_;
};

// Pose of the robot body over its footprint (`base`): translated up by
// height, then rotated by Ry(pitch) Rx(roll) (positive pitch = nose down).
template <typename T>
struct BodyAttitude {
  T height{0}, pitch{0}, roll{0};
};

template <typename T>
Rigid3<T> BaseFromBody(const BodyAttitude<T>& attitude) {
  return Rigid3<T>(RotationFromRpy(attitude.roll, attitude.pitch, T(0)),
                   Eigen::Matrix<T, 3, 1>(T(0), T(0), attitude.height));
}

}  // namespace stripeslam
