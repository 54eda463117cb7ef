#include "monosl/core/image_bytes_check.h"

#include <zlib.h>

#include <algorithm>
#include <cctype>
#include <initializer_list>

#include "monosl/core/error.h"
#include "monosl/core/file_checks.h"

namespace monosl {
namespace {

using Bytes = std::vector<uint8_t>;

const char* const kCutShort = ": cut short while copying or writing?";

bool StartsWith(const Bytes& bytes, std::initializer_list<uint8_t> head) {
  return bytes.size() >= head.size() && std::equal(head.begin(), head.end(), bytes.begin());
}

bool EndsWith(const Bytes& bytes, std::initializer_list<uint8_t> tail) {
  return bytes.size() >= tail.size() && std::equal(tail.begin(), tail.end(), bytes.end() - static_cast<long>(tail.size()));
}

uint32_t Big32(const Bytes& b, size_t at) {
  return (uint32_t{b[at]} << 24) | (uint32_t{b[at + 1]} << 16) | (uint32_t{b[at + 2]} << 8) | b[at + 3];
}

uint32_t Little32(const Bytes& b, size_t at) {
  return (uint32_t{b[at + 3]} << 24) | (uint32_t{b[at + 2]} << 16) | (uint32_t{b[at + 1]} << 8) | b[at];
}

// Every chunk: a length that fits, a type of four letters, and its CRC.
void RequireWholePng(const Bytes& bytes, const std::string& path) {
  if (!EndsWith(bytes, {'I', 'E', 'N', 'D', 0xae, 0x42, 0x60, 0x82})) {
    throw Error(path + ": the PNG file is incomplete (no end chunk)" + kCutShort);
  }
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

// The size IHDR states: 1 pixel or more, within kMaxImagePixels, and image
// data enough for it. zlib packs at most about 1032:1, so fewer compressed
// bytes than that cannot hold the rows (a damaged file or a decompression bomb).
void RequirePngSize(const Bytes& bytes, const std::string& path) {
  if (bytes.size() < 33 || Big32(bytes, 8) != 13 || !std::equal(bytes.begin() + 12, bytes.begin() + 16, "IHDR")) {
    throw Error(path + ": the PNG file is damaged (it does not begin with its IHDR header)");
  }
  const uint32_t width = Big32(bytes, 16), height = Big32(bytes, 20);
  const int bit_depth = bytes[24], colour_type = bytes[25];
  if (width == 0 || height == 0) {
    throw Error(path + ": the PNG header states an image of " + std::to_string(width) + " × " + std::to_string(height) + " pixels");
  }
  const long long pixels = static_cast<long long>(width) * height;
  if (pixels > kMaxImagePixels) {
    throw Error(path + ": the PNG header states " + std::to_string(width) + " × " + std::to_string(height) + " pixels, more than the " +
                std::to_string(kMaxImagePixels) + " monosl reads");
  }
  const int channels = colour_type == 2 ? 3 : colour_type == 4 ? 2 : colour_type == 6 ? 4 : 1;
  const long long row_bytes = (static_cast<long long>(width) * channels * bit_depth + 7) / 8 + 1;
  long long compressed = 0;
  for (size_t at = 8; at + 12 <= bytes.size();) {
    const size_t length = Big32(bytes, at);
    if (std::equal(bytes.begin() + static_cast<long>(at) + 4, bytes.begin() + static_cast<long>(at) + 8, "IDAT")) compressed += length;
    at += 12 + length;
  }
  if (compressed * 1032 < row_bytes * height) {
    throw Error(path + ": the PNG file holds " + std::to_string(compressed) + " bytes of image data, too few for the " + std::to_string(width) +
                " × " + std::to_string(height) + " pixels its header states (damaged, or a decompression bomb)");
  }
}

// The end-of-image marker, allowing the trailing padding some cameras write.
void RequireWholeJpeg(const Bytes& bytes, const std::string& path) {
  const size_t from = bytes.size() > 4096 ? bytes.size() - 4096 : 0;
  bool end = false;
  for (size_t i = bytes.size() - 1; i > from && !end; --i) end = bytes[i - 1] == 0xff && bytes[i] == 0xd9;
  if (!end) throw Error(path + ": the JPEG file is incomplete (no end-of-image marker)" + kCutShort);
}

// The file size the header states, and the pixels' offset within it.
void RequireWholeBmp(const Bytes& bytes, const std::string& path) {
  if (bytes.size() < 54) throw Error(path + ": the BMP file is incomplete (its header is cut)" + kCutShort);
  const uint32_t size = Little32(bytes, 2), pixels = Little32(bytes, 10);
  if (size > bytes.size()) {
    throw Error(path + ": the BMP file is incomplete (" + std::to_string(bytes.size()) + " of " + std::to_string(size) + " bytes)" +
                kCutShort);
  }
  if (pixels >= bytes.size()) throw Error(path + ": the BMP file is damaged (its pixels lie beyond its end)");
}

// Netpbm: magic, width, height and (but for P1/P4) the largest value, then
// the raster — binary with a size the header fixes, or ASCII numbers.
void RequireWholePnm(const Bytes& bytes, const std::string& path) {
  const char kind = static_cast<char>(bytes[1]);
  size_t at = 2;
  auto header_number = [&]() -> uint64_t {
    while (at < bytes.size()) {  // whitespace and # comments
      if (bytes[at] == '#') {
        while (at < bytes.size() && bytes[at] != '\n') ++at;
      } else if (std::isspace(bytes[at])) {
        ++at;
      } else {
        break;
      }
    }
    uint64_t value = 0;
    const size_t start = at;
    while (at < bytes.size() && std::isdigit(bytes[at]) && at - start < 9) value = value * 10 + (bytes[at++] - '0');
    if (at == start || (at < bytes.size() && !std::isspace(bytes[at]))) {
      throw Error(path + ": the P" + std::string(1, kind) + " image's header is damaged (width, height and largest value)");
    }
    return value;
  };
  const uint64_t width = header_number(), height = header_number();
  const bool bitmap = kind == '1' || kind == '4';
  const uint64_t largest = bitmap ? 1 : header_number();
  if (width == 0 || height == 0 || largest == 0 || largest > 65535) {
    throw Error(path + ": the P" + std::string(1, kind) + " image's header is damaged (width, height and largest value)");
  }
  const uint64_t channels = (kind == '3' || kind == '6') ? 3 : 1;
  const uint64_t values = width * height * channels;
  ++at;  // the single whitespace before the raster
  uint64_t present = 0, needed = values;
  if (kind == '4') {
    needed = (width + 7) / 8 * height;
    present = bytes.size() >= at ? bytes.size() - at : 0;
  } else if (kind == '5' || kind == '6') {
    needed = values * (largest > 255 ? 2 : 1);
    present = bytes.size() >= at ? bytes.size() - at : 0;
  } else {  // ASCII: count the numbers (P1 digits may touch)
    bool in_number = false;
    for (size_t i = at - 1; i < bytes.size() && present < values; ++i) {
      const bool digit = std::isdigit(bytes[i]) != 0;
      if (digit && (!in_number || kind == '1')) ++present;
      in_number = digit;
    }
  }
  if (present < needed) {
    throw Error(path + ": the P" + std::string(1, kind) + " image is incomplete (" + std::to_string(present) + " of " +
                std::to_string(needed) + (kind <= '3' ? " values)" : " bytes)") + kCutShort);
  }
}

bool IsTiff(const Bytes& b) { return StartsWith(b, {'I', 'I', 42, 0}) || StartsWith(b, {'M', 'M', 0, 42}); }
bool IsWebp(const Bytes& b) { return b.size() >= 12 && std::equal(b.begin() + 8, b.begin() + 12, "WEBP"); }
bool IsPnm(const Bytes& b) { return b.size() >= 3 && b[0] == 'P' && b[1] >= '1' && b[1] <= '6' && std::isspace(b[2]); }

}  // namespace

void RequireWholeImage(const Bytes& bytes, const std::string& path) {
  if (StartsWith(bytes, {0x89, 'P', 'N', 'G', '\r', '\n', 0x1a, '\n'})) {
    RequireWholePng(bytes, path);
    return RequirePngSize(bytes, path);
  }
  if (StartsWith(bytes, {0xff, 0xd8, 0xff})) return RequireWholeJpeg(bytes, path);
  if (StartsWith(bytes, {'B', 'M'})) return RequireWholeBmp(bytes, path);
  if (IsPnm(bytes)) return RequireWholePnm(bytes, path);
  if (IsTiff(bytes) || IsWebp(bytes)) return;  // their decoders fail quietly
  throw Error(path + (bytes.empty() ? ": the file is empty" : ": not an image monosl reads") +
              "; give PNG, TIFF, JPEG, BMP, PGM/PPM or WebP");
}

}  // namespace monosl
