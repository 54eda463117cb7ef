#include "monosl/station/access.h"

#include <fstream>

#include "monosl/core/error.h"
#include "monosl/core/file_checks.h"

namespace monosl::station {
namespace {

uint32_t Big32(const std::string& b, size_t at) {
  return (uint32_t(uint8_t(b[at])) << 24) | (uint32_t(uint8_t(b[at + 1])) << 16) | (uint32_t(uint8_t(b[at + 2])) << 8) | uint8_t(b[at + 3]);
}
uint16_t Big16(const std::string& b, size_t at) { return static_cast<uint16_t>((uint8_t(b[at]) << 8) | uint8_t(b[at + 1])); }
uint32_t Read32(const std::string& b, size_t at, bool little) {
  if (!little) return Big32(b, at);
  return uint8_t(b[at]) | (uint32_t(uint8_t(b[at + 1])) << 8) | (uint32_t(uint8_t(b[at + 2])) << 16) | (uint32_t(uint8_t(b[at + 3])) << 24);
}
uint16_t Read16(const std::string& b, size_t at, bool little) {
  return little ? static_cast<uint16_t>(uint8_t(b[at]) | (uint8_t(b[at + 1]) << 8)) : Big16(b, at);
}

ImageHeader PngHeader(const std::string& b) {
  if (b.size() < 33 || b.compare(12, 4, "IHDR") != 0) throw Error("the PNG upload has no image header (IHDR)");
  return {"png", static_cast<int>(std::min<uint32_t>(Big32(b, 16), INT32_MAX)), static_cast<int>(std::min<uint32_t>(Big32(b, 20), INT32_MAX))};
}

// The frame size from the first start-of-frame marker (SOF0…SOF15 but DHT, JPG, DAC).
ImageHeader JpegHeader(const std::string& b) {
  size_t at = 2;
  while (at + 9 < b.size()) {
    if (uint8_t(b[at]) != 0xff) throw Error("the JPEG upload is malformed (no marker at byte " + std::to_string(at) + ")");
    const uint8_t marker = uint8_t(b[at + 1]);
    if (marker == 0xff) {
      ++at;
      continue;
    }
    const uint16_t length = Big16(b, at + 2);
    if (marker >= 0xc0 && marker <= 0xcf && marker != 0xc4 && marker != 0xc8 && marker != 0xcc) {
      return {"jpeg", Big16(b, at + 7), Big16(b, at + 5)};
    }
    if (length < 2) break;
    at += 2 + length;
  }
  throw Error("the JPEG upload has no frame header (SOF)");
}

ImageHeader TiffHeader(const std::string& b) {
  const bool little = b[0] == 'I';
  const size_t ifd = Read32(b, 4, little);  // size_t: an offset near 2³² must not wrap round when added to
  if (ifd + 2 > b.size()) throw Error("the TIFF upload's first directory lies beyond its end");
  const uint16_t entries = Read16(b, ifd, little);
  ImageHeader h{"tiff", 0, 0};
  for (uint32_t i = 0; i < entries; ++i) {
    const size_t e = ifd + 2 + 12 * size_t{i};
    if (e + 12 > b.size()) throw Error("the TIFF upload's first directory is cut short");
    const uint16_t tag = Read16(b, e, little), type = Read16(b, e + 2, little);
    const uint32_t value = type == 3 ? Read16(b, e + 8, little) : Read32(b, e + 8, little);
    if (tag == 256) h.width = static_cast<int>(std::min<uint32_t>(value, INT32_MAX));
    if (tag == 257) h.height = static_cast<int>(std::min<uint32_t>(value, INT32_MAX));
  }
  return h;
}

}  // namespace

bool IsLoopbackAddress(const std::string& address) {
  return address == "localhost" || address == "::1" || address.rfind("127.", 0) == 0;
}

std::string ReadTokenFile(const std::string& path) {
  RequireInputFile(path, "token file", 4096);
  std::ifstream in(path);
  std::string token;
  std::getline(in, token);
  while (!token.empty() && (token.back() == '\r' || token.back() == ' ')) token.pop_back();
  if (token.size() < 16) throw Error(path + ": the token must be at least 16 characters on the first line (e.g. from `openssl rand -hex 16`)");
  return token;
}

bool TokensMatch(const std::string& given, const std::string& expected) {
  unsigned char difference = given.size() == expected.size() ? 0 : 1;
  for (size_t i = 0; i < expected.size(); ++i) difference |= static_cast<unsigned char>(expected[i] ^ (i < given.size() ? given[i] : 0));
  return difference == 0;
}

ImageHeader CheckImageUpload(const std::string& b, int max_side, int64_t max_pixels) {
  ImageHeader h;
  if (b.size() >= 8 && b.compare(0, 8, "\x89PNG\r\n\x1a\n") == 0) {
    h = PngHeader(b);
  } else if (b.size() >= 4 && uint8_t(b[0]) == 0xff && uint8_t(b[1]) == 0xd8 && uint8_t(b[2]) == 0xff) {
    h = JpegHeader(b);
  } else if (b.size() >= 8 && (b.compare(0, 4, "II*\0", 4) == 0 || b.compare(0, 4, "MM\0*", 4) == 0)) {
    h = TiffHeader(b);
  } else {
    throw Error("the upload is not a PNG, JPEG or TIFF image");
  }
  if (h.width <= 0 || h.height <= 0) throw Error("the " + h.format + " upload gives no image size");
  if (h.width > max_side || h.height > max_side || int64_t{h.width} * h.height > max_pixels) {
    throw Error("the " + h.format + " upload is " + std::to_string(h.width) + "×" + std::to_string(h.height) + " pixels, more than " +
                std::to_string(max_side) + " a side or " + std::to_string(max_pixels / 1000000) + " megapixels");
  }
  return h;
}

}  // namespace monosl::station
