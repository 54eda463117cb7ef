#pragma once

#include <cstdint>
#include <string>

namespace monosl::station {

// True for 127.0.0.0/8, ::1 and "localhost".
bool IsLoopbackAddress(const std::string& address);

// The token in a file (its first line, at least 16 characters). Throws
// monosl::Error naming the file and what is wrong.
std::string ReadTokenFile(const std::string& path);

// Compares in time independent of where the texts differ.
bool TokensMatch(const std::string& given, const std::string& expected);

// What an uploaded image's header says, read before it is decoded.
struct ImageHeader {
  std::string format;  // png, jpeg, tiff
  int width = 0, height = 0;
};

// Checks an upload's bytes before a decoder sees them: a PNG, JPEG or TIFF
// whose header gives a size of at most `max_side` pixels a side and
// `max_pixels` in all. Throws monosl::Error saying what is wrong.
ImageHeader CheckImageUpload(const std::string& bytes, int max_side = 16384, int64_t max_pixels = 64'000'000);

}  // namespace monosl::station
