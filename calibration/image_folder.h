#pragma once

#include <string>
#include <vector>

namespace stripeslam {

// The image files (png, jpg, jpeg, bmp, tif, tiff; any case) directly in a
// folder, sorted by name; when there are none, those of FOLDER/cam0/data
// (a capture from `simulate --capture`, or a run) or FOLDER/data. Throws
// InputError when the folder is missing or holds no images.
std::vector<std::string> ListImages(const std::string& folder);

}  // namespace stripeslam
