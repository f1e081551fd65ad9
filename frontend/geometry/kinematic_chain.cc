#include "frontend/geometry/kinematic_chain.h"

#include <utility>

namespace stripeslam {

KinematicChain::KinematicChain(std::vector<ChainLink> links)
    : links_(std::move(links)) {
  for (ChainLink& link : links_) {
    if (link.is_joint) {
      link.axis.normalize();
      joint_names_.push_back(link.name);
    }
  }
}

int KinematicChain::JointIndex(const std::string& name) const {
  for (size_t i = 0; i < joint_names_.size(); ++i) {
    if (joint_names_[i] == name) return static_cast<int>(i);
  }
  return -1;
}

}  // namespace stripeslam
