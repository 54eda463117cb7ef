#pragma once

#include <cstdint>
#include <string>
#include <vector>

namespace monosl {

// Checks an image file's bytes before they are decoded: a format monosl
// reads (PNG, JPEG, TIFF, BMP, PGM/PPM/PBM, WebP) and, where the format
// tells, a file that is whole: PNG chunks and their checksums, JPEG's end
// marker, the size BMP and binary PNM headers promise. A damaged file is
// refused with one line naming it, before a decoder prints its own
// complaint on stderr or decodes half a frame. Throws monosl::Error.
void RequireWholeImage(const std::vector<uint8_t>& bytes, const std::string& path);

}  // namespace monosl
