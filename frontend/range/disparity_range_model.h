#pragma once

#include "frontend/geometry/kinematic_chain.h"
#include "frontend/range/range_model.h"

#include <Eigen/Core>

#include <string>
#include <vector>

namespace stripeslam {

// The thesis's sensor model: the stripe's de-rotated pixel distance below
// the horizon, d, maps to the range r of the wall (horizontal, from the
// base origin) by a calibrated curve, the one `calibrate table` writes
// (table.yaml, format stripe-disparity/1):
//   d(r) = a_px + b_px_m / (r + c_m)
// (a plane's image offset from the horizon is f times height over depth;
// the depth is the range plus the camera's offset c), valid over
// [min_range_m, max_range_m]. Pixels of a camera with another focal length
// are rescaled by reference_fy_px / fy (0: no rescaling).
struct DisparityRangeCurve {
  double a_px = 0, b_px_m = 0, c_m = 0;
  double min_range_m = 0.25;
  double max_range_m = 0.61;
  double sigma_px = 0.7;  // scatter of the table around the curve
  double reference_fy_px = 0;

  double DisparityAt(double range_m) const;
  // The range whose disparity is d; false outside [min, max].
  bool RangeOf(double disparity_px, double* range_m) const;
  // d(d)/d(r) at r, pixels per metre.
  double Slope(double range_m) const;
};

// Least-squares fit of the curve to (range [m], disparity [px]) samples:
// linear in (a, b) for each c, c by a bracketed 1D search.
DisparityRangeCurve FitDisparityRangeCurve(
    const std::vector<Eigen::Vector2d>& samples);

// The thesis's Appendix C table (250-610 mm, 8 trials each, whole pixels),
// at 208 x 160 (fy 200.333). Not this robot's geometry: run `calibrate
// table` for real runs.
DisparityRangeCurve ThesisDisparityCurve();

class DisparityRangeModel : public RangeModel {
 public:
  DisparityRangeModel(PinholeCamera camera,
                      KinematicChain chain,
                      DisparityRangeCurve curve,
                      RangeModelOptions options = {});

  // Reads table.yaml (stripe-disparity/1, docs/calibration.md):
  //   model: {type: inverse_range, a_px, b_px_m, c_m}
  //   valid_range_m: [min, max]     # optional
  //   disparity_std_px: 0.7         # optional
  //   reference_fy_px: 200.333      # optional, this project's extension
  // Throws InputError naming the file and line.
  static DisparityRangeCurve CurveFromYaml(const std::string& path);
  static DisparityRangeModel FromYaml(const std::string& path,
                                      PinholeCamera camera,
                                      KinematicChain chain,
                                      RangeModelOptions options = {});

  std::string Name() const override { return "disparity"; }
  const PinholeCamera& camera() const override { return camera_; }
  const DisparityRangeCurve& curve() const { return curve_; }

  bool Measure(const std::vector<double>& joints,
               const BodyAttitude<double>& reported_ground,
               const Eigen::Vector2d& pixel,
               RangeMeasurement* measurement) const override;

 private:
  PinholeCamera camera_;
  KinematicChain chain_;
  DisparityRangeCurve curve_;
  RangeModelOptions options_;
};

}  // namespace stripeslam
