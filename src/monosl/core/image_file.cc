#include "monosl/core/image_file.h"

#include <opencv2/imgcodecs.hpp>
#include <filesystem>

#include "monosl/core/error.h"

namespace monosl {

cv::Mat ReadImage(const std::string& path) {
  if (!std::filesystem::exists(path)) throw Error(path + ": cannot read the image: the file does not exist");
  if (std::filesystem::is_directory(path)) throw Error(path + ": is a folder, not an image");
  cv::Mat image;
  try {
    image = cv::imread(path, cv::IMREAD_UNCHANGED);
  } catch (const cv::Exception& e) {
    throw Error(path + ": cannot read the image (" + e.err + ")");
  }
  if (image.empty()) throw Error(path + ": not an image OpenCV can read (PNG, TIFF, JPEG, BMP …)");
  return image;
}

void WriteImage(const std::string& path, const cv::Mat& image) {
  bool ok = false;
  try {
    ok = cv::imwrite(path, image);
  } catch (const cv::Exception& e) {
    throw Error(path + ": cannot write the image (" + e.err + ")");
  }
  if (!ok) throw Error(path + ": cannot write the image (does the folder exist, and is the extension .png or .tiff?)");
}

}  // namespace monosl
