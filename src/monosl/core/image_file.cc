#include "monosl/core/image_file.h"

#include <opencv2/imgcodecs.hpp>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>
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

// Encoded in memory and written here, so that a file that cannot be made is
// reported in monosl's words (with the system's reason), not by the codec.
void WriteImage(const std::string& path, const cv::Mat& image) {
  const std::string extension = std::filesystem::path(path).extension().string();
  std::vector<uint8_t> bytes;
  bool encoded = false;
  try {
    encoded = !extension.empty() && cv::imencode(extension, image, bytes);
  } catch (const cv::Exception& e) {
    throw Error(path + ": cannot write the image (" + e.err + ")");
  }
  if (!encoded) throw Error(path + ": cannot write an image of this kind; give a .png or .tiff file name");
  std::FILE* file = std::fopen(path.c_str(), "wb");
  if (!file) throw Error(path + ": cannot write the image (" + std::strerror(errno) + ")");
  const bool written = std::fwrite(bytes.data(), 1, bytes.size(), file) == bytes.size();
  const int error = errno;
  if (std::fclose(file) != 0 || !written) throw Error(path + ": cannot write the image (" + std::strerror(written ? errno : error) + ")");
}

}  // namespace monosl
