#pragma once

#include <opencv2/core.hpp>
#include <string>

namespace monosl {

// Reads an image as stored (8 or 16 bit, mono or colour). Throws
// monosl::Error naming the file when it is missing or not an image.
cv::Mat ReadImage(const std::string& path);

// Writes an image; throws monosl::Error naming the file if it cannot.
void WriteImage(const std::string& path, const cv::Mat& image);

}  // namespace monosl
