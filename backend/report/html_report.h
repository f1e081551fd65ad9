#pragma once

#include "backend/output/output_writer.h"
#include "backend/output/smoothing_result.h"

#include <opencv2/core.hpp>

#include <optional>
#include <string>

namespace stripeslam {

// What the report needs beyond the result.
struct HtmlReportInputs {
  std::string title = "stripeslam report";
  // map.png as already rendered (8-bit BGR or grey); when absent the map is
  // built from the result's scans with `map_options`.
  std::optional<cv::Mat> map_image;
  OutputOptions map_options;
};

// report.html: ONE self-contained page (inline CSS, images as base64 PNG
// data URIs, no scripts, nothing fetched) with the map, the trajectory
// before and after smoothing, histograms of the normalized residuals by
// factor type (report["residuals"][kind], arrays of numbers), the
// calibration before/after with standard deviations, the time per stage
// (report["seconds"] or report["timings"]) and every count of the report.
std::string RenderHtmlReport(const SmoothingResult& result,
                             const HtmlReportInputs& extra = {});

// Writes RenderHtmlReport() to out_dir/report.html atomically; returns the
// path. Throws std::runtime_error when it cannot be written.
std::string WriteHtmlReport(const SmoothingResult& result,
                            const std::string& out_dir,
                            const HtmlReportInputs& extra = {});

// Standard base64 (RFC 4648, with padding), for data URIs.
std::string Base64Encode(const std::string& bytes);

// Escapes &, <, >, " and ' for HTML text and attributes.
std::string HtmlEscape(const std::string& text);

}  // namespace stripeslam
