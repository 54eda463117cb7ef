#include "monosl/core/image_file.h"

#include <opencv2/imgcodecs.hpp>
#include <zlib.h>
#include <algorithm>
#include <cctype>
#include <filesystem>
#include <initializer_list>
#include <fstream>
#include <iterator>

#include "monosl/core/error.h"
#include "monosl/core/file_checks.h"

namespace monosl {

std::vector<uint8_t> ReadImageBytes(const std::string& path) {
  RequireInputFile(path, "image", kMaxImageBytes);
  std::ifstream file(path, std::ios::binary);
  std::vector<uint8_t> bytes((std::istreambuf_iterator<char>(file)), std::istreambuf_iterator<char>());
  if (!file.good() && !file.eof()) throw Error(path + ": cannot read the image file");
  return bytes;
}

namespace {

bool StartsWith(const std::vector<uint8_t>& bytes, std::initializer_list<uint8_t> head) {
  return bytes.size() >= head.size() && std::equal(head.begin(), head.end(), bytes.begin());
}

bool EndsWith(const std::vector<uint8_t>& bytes, std::initializer_list<uint8_t> tail) {
  return bytes.size() >= tail.size() && std::equal(tail.begin(), tail.end(), bytes.end() - static_cast<long>(tail.size()));
}

uint32_t Big32(const std::vector<uint8_t>& b, size_t at) {
  return (uint32_t{b[at]} << 24) | (uint32_t{b[at + 1]} << 16) | (uint32_t{b[at + 2]} << 8) | b[at + 3];
}

// Every chunk of a PNG file: a length that fits, a type of four letters and
// its CRC. A damaged file is refused here, before libpng prints its own
// complaint on stderr.
void RequireIntactPngChunks(const std::vector<uint8_t>& bytes, const std::string& path) {
  size_t at = 8;
  for (int chunk = 1; at + 12 <= bytes.size(); ++chunk) {
    const size_t length = Big32(bytes, at);
    const std::string type(bytes.begin() + static_cast<long>(at) + 4, bytes.begin() + static_cast<long>(at) + 8);
    const bool letters = std::all_of(type.begin(), type.end(), [](char c) { return std::isalpha(static_cast<unsigned char>(c)); });
    if (!letters || length > bytes.size() - at - 12) {
      throw Error(path + ": the PNG file is damaged (chunk " + std::to_string(chunk) + " is malformed): a copy cut short or changed?");
    }
    const uLong crc = crc32(0L, bytes.data() + at + 4, static_cast<uInt>(length + 4));
    if (crc != Big32(bytes, at + 8 + length)) {
      throw Error(path + ": the PNG file is damaged (chunk " + std::to_string(chunk) + ", " + type +
                  ", fails its checksum): a copy cut short or changed?");
    }
    at += 12 + length;
    if (type == "IEND") return;
  }
}

// A PNG or JPEG file cut short or damaged: refused here, before the decoder
// prints its own complaint on stderr (or, for JPEG, decodes what is there).
void RequireWholeFile(const std::vector<uint8_t>& bytes, const std::string& path) {
  const bool png = StartsWith(bytes, {0x89, 'P', 'N', 'G', '\r', '\n', 0x1a, '\n'});
  if (png && !EndsWith(bytes, {'I', 'E', 'N', 'D', 0xae, 0x42, 0x60, 0x82})) {
    throw Error(path + ": the PNG file is incomplete (no end chunk): cut short while copying or writing?");
  }
  if (png) RequireIntactPngChunks(bytes, path);
  const bool jpeg = StartsWith(bytes, {0xff, 0xd8, 0xff});
  if (jpeg) {
    // The end-of-image marker, allowing trailing padding some cameras write.
    const size_t from = bytes.size() > 4096 ? bytes.size() - 4096 : 0;
    bool end = false;
    for (size_t i = bytes.size() - 1; i > from && !end; --i) end = bytes[i - 1] == 0xff && bytes[i] == 0xd9;
    if (!end) throw Error(path + ": the JPEG file is incomplete (no end-of-image marker): cut short while copying or writing?");
  }
}

}  // namespace

cv::Mat DecodeImage(const std::vector<uint8_t>& bytes, const std::string& path) {
  RequireWholeFile(bytes, path);
  cv::Mat image;
  try {
    if (!bytes.empty()) image = cv::imdecode(bytes, cv::IMREAD_UNCHANGED);
  } catch (const cv::Exception& e) {
    throw Error(path + ": cannot read the image (" + e.err + ")");
  }
  if (image.empty()) throw Error(path + ": not an image OpenCV can read (PNG, TIFF, JPEG, BMP …)");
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
