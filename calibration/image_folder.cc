#include "calibration/image_folder.h"

#include "frontend/io/input_error.h"

#include <algorithm>
#include <cctype>
#include <filesystem>

namespace stripeslam {

namespace {

std::vector<std::string> ImagesIn(const std::string& folder) {
  namespace fs = std::filesystem;
  std::error_code error;
  std::vector<std::string> images;
  for (const auto& entry : fs::directory_iterator(folder, error)) {
    if (!entry.is_regular_file()) continue;
    std::string ext = entry.path().extension().string();
    std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) {
      return static_cast<char>(std::tolower(c));
    });
    if (ext == ".png" || ext == ".jpg" || ext == ".jpeg" || ext == ".bmp" ||
        ext == ".tif" || ext == ".tiff") {
      images.push_back(entry.path().string());
    }
  }
  std::sort(images.begin(), images.end());
  return images;
}

}  // namespace

std::vector<std::string> ListImages(const std::string& folder) {
  namespace fs = std::filesystem;
  std::error_code error;
  if (!fs::is_directory(folder, error)) {
    throw InputError(folder, 0, "not a folder: pass --images DIR");
  }
  std::vector<std::string> images = ImagesIn(folder);
  // A capture folder as `simulate --capture` writes it, or a run.
  for (const char* sub : {"cam0/data", "data"}) {
    if (!images.empty()) break;
    const fs::path nested = fs::path(folder) / sub;
    if (fs::is_directory(nested, error)) images = ImagesIn(nested.string());
  }
  if (images.empty()) {
    throw InputError(folder,
                     0,
                     "no images (png, jpg, bmp, tif) in the folder, nor in "
                     "its cam0/data/ or data/");
  }
  return images;
}

}  // namespace stripeslam
