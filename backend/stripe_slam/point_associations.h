#pragma once

#include "backend/stripe_slam/stripe_observation.h"

#include <Eigen/Core>

#include <vector>

namespace stripeslam {

// A wall-point correspondence for one EM round: observation `a` should lie
// on the local wall line through observation `b` (normal fixed for the
// round), with the combined standard deviation along the normal.
struct PointAssociation {
  int a = 0;
  int b = 0;
  Eigen::Vector2d normal = Eigen::Vector2d::UnitX();
  double sigma_m = 0.003;
};

struct AssociationOptions {
  double radius_m = 0.05;           // nearest neighbour must be this close
  double normal_radius_m = 0.06;    // neighbourhood of the local line fit
  double max_line_thickness = 0.1;  // sqrt(lambda_min / lambda_max) bound
  int min_line_points = 5;
  double min_pan_separation_rad = 0.15;  // same-keyframe pairs only
  double model_sigma_m = 0.003;
};

// Finds, for every wall observation (not a floor hit), its nearest wall
// observation of another keyframe, or of another frame of the same keyframe
// whose head pan differs enough, and the local line there. Deterministic:
// the result depends only on the inputs' order.
std::vector<PointAssociation> AssociatePoints(
    const std::vector<StripeObservation>& observations,
    const std::vector<Eigen::Vector2d>& points_in_world,
    const std::vector<bool>& usable,
    const AssociationOptions& options);

}  // namespace stripeslam
