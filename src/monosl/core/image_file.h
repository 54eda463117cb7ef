#pragma once

#include <opencv2/core.hpp>
#include <cstdint>
#include <string>
#include <vector>

namespace monosl {

// Reads an image as stored (8 or 16 bit, mono or colour). Throws
// monosl::Error naming the file when it is missing or not an image.
cv::Mat ReadImage(const std::string& path);

// The bytes of an image file, read but not decoded (a stream decodes them
// on its measuring threads), and their decoding as stored. Both throw
// monosl::Error naming the file, like ReadImage.
std::vector<uint8_t> ReadImageBytes(const std::string& path);
cv::Mat DecodeImage(const std::vector<uint8_t>& bytes, const std::string& path);

// Writes an image; throws monosl::Error naming the file if it cannot.
void WriteImage(const std::string& path, const cv::Mat& image);

}  // namespace monosl
