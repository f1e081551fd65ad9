#pragma once

#include <optional>
#include <string>
#include <utility>
#include <vector>

namespace stripeslam {

// The stripe-disparity curve of table.yaml (format stripe-disparity/1, keys
// in docs/calibration.md): the pixel distance of the stripe below the
// horizon as a physical triangulation curve of the range,
//   disparity_px = a_px + b_px_m / (range_m + c_m),
// which is exact for a plane-camera pair looking at a vertical wall (the
// stripe's height on the wall is linear in the distance; its image offset
// from the horizon is f times height over depth, and the depth is the
// range plus the camera's offset c from the range's origin).
struct DisparityCurve {
  double a_px = 0;
  double b_px_m = 0;
  double c_m = 0;
  double min_range_m = 0, max_range_m = 0;  // where it was calibrated
  double disparity_std_px = 0;              // scatter of the fit
  // The thesis's whole-pixel lookup table (pixel, range): kept so the
  // thesis's method can be compared; empty when not written.
  std::vector<std::pair<double, double>> lookup;

  double DisparityAt(double range_m) const;
  // The range of a disparity; empty where the curve has no inverse (at or
  // beyond the asymptote a_px, or a non-positive range).
  std::optional<double> RangeAt(double disparity_px) const;
  // d range / d disparity at a range (metres per pixel), for propagating
  // the pixel noise into a range standard deviation.
  double RangePerPixelAt(double range_m) const;
};

// Reads table.yaml; throws InputError naming the file, line and key.
DisparityCurve ReadDisparityTable(const std::string& path);
// The table.yaml text; `source` goes into the header comment.
std::string FormatDisparityTable(const DisparityCurve& curve,
                                 const std::string& source);

}  // namespace stripeslam
