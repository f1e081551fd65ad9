#include "frontend/range/range_model.h"

#include "frontend/io/calibration_file.h"
#include "frontend/io/recorded_run.h"
#include "frontend/range/disparity_range_model.h"
#include "frontend/range/triangulation_range_model.h"

#include <stdexcept>

namespace stripeslam {

std::unique_ptr<RangeModel> MakeRangeModel(const std::string& name,
                                           const RecordedRun& run,
                                           const CalibrationValues* calibration,
                                           const RangeModelOptions& options,
                                           const std::string& table_yaml) {
  PinholeCamera camera = run.camera.camera;
  if (calibration != nullptr && calibration->camera) {
    const PinholeCamera& c = *calibration->camera;
    camera.fx = c.fx;
    camera.fy = c.fy;
    camera.cx = c.cx;
    camera.cy = c.cy;
    camera.k1 = c.k1;
    camera.k2 = c.k2;
    camera.p1 = c.p1;
    camera.p2 = c.p2;
    camera.k3 = c.k3;
  }
  if (name == "triangulation") {
    StripeGeometry geometry;
    geometry.chain = run.config.chain;
    geometry.laser = LaserPlaneParameterization(run.laser.plane);
    geometry.laser_frame = run.laser.frame;
    StripeCalibrationState state;
    if (calibration != nullptr) {
      if (calibration->laser_plane &&
          calibration->laser_frame != run.laser.frame) {
        // A plane in another frame replaces the nominal one outright.
        geometry.laser = LaserPlaneParameterization(*calibration->laser_plane);
        geometry.laser_frame = calibration->laser_frame;
      }
      state = CalibrationStateOf(geometry, *calibration);
    }
    return std::make_unique<TriangulationRangeModel>(
        camera, geometry, state, options);
  }
  if (name == "disparity") {
    const DisparityRangeCurve curve =
        table_yaml.empty() ? ThesisDisparityCurve()
                           : DisparityRangeModel::CurveFromYaml(table_yaml);
    return std::make_unique<DisparityRangeModel>(
        camera, run.config.chain, curve, options);
  }
  throw std::invalid_argument("unknown range model '" + name +
                              "' (expected triangulation or disparity)");
}

}  // namespace stripeslam
