#include "monosl/core/image_file.h"

#include <opencv2/imgcodecs.hpp>
#include <fstream>
#include <iterator>

#include "monosl/core/error.h"
#include "monosl/core/file_checks.h"
#include "monosl/core/image_bytes_check.h"

namespace monosl {

std::vector<uint8_t> ReadImageBytes(const std::string& path) {
  RequireInputFile(path, "image", kMaxImageBytes);
  std::ifstream file(path, std::ios::binary);
  std::vector<uint8_t> bytes((std::istreambuf_iterator<char>(file)), std::istreambuf_iterator<char>());
  if (!file.good() && !file.eof()) throw Error(path + ": cannot read the image file");
  return bytes;
}

cv::Mat DecodeImage(const std::vector<uint8_t>& bytes, const std::string& path) {
  RequireWholeImage(bytes, path);
  cv::Mat image;
  try {
    image = cv::imdecode(bytes, cv::IMREAD_UNCHANGED);
  } catch (const cv::Exception& e) {
    throw Error(path + ": cannot read the image (" + e.err + ")");
  }
  if (image.empty()) throw Error(path + ": the image cannot be decoded (a damaged file, or an unusual variant of its format)");
  return image;
}

cv::Mat ReadImage(const std::string& path) { return DecodeImage(ReadImageBytes(path), path); }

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
