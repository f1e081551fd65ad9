#pragma once

#include "backend/output/output_writer.h"

#include <yaml-cpp/yaml.h>

#include <string>

namespace stripeslam {

// The `output:` section of a config file (docs/config.md) applied over the
// defaults of OutputOptions: resolution_meters, max_range_meters, formats,
// write_saved_state, png_min_size_pixels and grid: {hit_probability,
// miss_probability, min_probability, max_probability, growth_margin_meters,
// max_cells}. A missing or null node keeps every default. Throws
// InputError(source, line, ...) for an unknown key, a value of the wrong
// type or not finite, or one OutputOptions::Check refuses.
OutputOptions LoadOutputOptions(const YAML::Node& output,
                                const std::string& source);

}  // namespace stripeslam
