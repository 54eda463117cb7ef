#include "monosl/core/image_file.h"

#include <gtest/gtest.h>
#include <opencv2/imgcodecs.hpp>

#include <string>
#include <vector>

#include "monosl/core/error.h"

namespace monosl {
namespace {

std::vector<uint8_t> Encoded(const std::string& extension, int channels = 1) {
  cv::Mat image(48, 64, CV_8UC(channels));
  cv::randu(image, 0, 255);
  std::vector<uint8_t> bytes;
  EXPECT_TRUE(cv::imencode(extension, image, bytes)) << extension;
  return bytes;
}

// The message DecodeImage throws, and that nothing else reached stderr.
std::string DecodeError(const std::vector<uint8_t>& bytes) {
  ::testing::internal::CaptureStderr();
  std::string message = "decoded";
  try {
    DecodeImage(bytes, "frame");
  } catch (const Error& e) {
    message = e.what();
  }
  const std::string printed = ::testing::internal::GetCapturedStderr();
  EXPECT_EQ(printed, "") << message;
  return message;
}

bool Contains(const std::string& text, const std::string& part) { return text.find(part) != std::string::npos; }

std::vector<uint8_t> Half(std::vector<uint8_t> bytes) {
  bytes.resize(bytes.size() / 2);
  return bytes;
}

TEST(DecodeImage, EveryFormatReadWholeDecodesToItsSize) {
  for (const std::string extension : {".png", ".jpg", ".tiff", ".bmp", ".pgm", ".webp"}) {
    const cv::Mat image = DecodeImage(Encoded(extension), "frame" + extension);
    EXPECT_EQ(image.cols, 64) << extension;
    EXPECT_EQ(image.rows, 48) << extension;
  }
  EXPECT_EQ(DecodeImage(Encoded(".ppm", 3), "frame.ppm").channels(), 3);
}

TEST(DecodeImage, AFileCutShortIsRefusedInOneMessageAndTheDecoderStaysQuiet) {
  EXPECT_PRED2(Contains, DecodeError(Half(Encoded(".png"))), "frame: the PNG file is incomplete");
  EXPECT_PRED2(Contains, DecodeError(Half(Encoded(".jpg"))), "frame: the JPEG file is incomplete");
  EXPECT_PRED2(Contains, DecodeError(Half(Encoded(".bmp"))), "frame: the BMP file is incomplete (2075 of 4150 bytes)");
  EXPECT_PRED2(Contains, DecodeError(Half(Encoded(".pgm"))), "frame: the P5 image is incomplete (1");
  EXPECT_PRED2(Contains, DecodeError(Half(Encoded(".ppm", 3))), "of 9216 bytes");
  EXPECT_PRED2(Contains, DecodeError(Half(Encoded(".tiff"))), "frame: the image cannot be decoded");
}

TEST(DecodeImage, AsciiNetpbmCountsItsNumbers) {
  const std::string whole = "P2\n# a comment\n3 2\n255\n1 2 3\n4 5 6\n";
  const std::vector<uint8_t> bytes(whole.begin(), whole.end());
  EXPECT_EQ(DecodeImage(bytes, "frame").at<uint8_t>(1, 2), 6);
  const std::vector<uint8_t> cut(whole.begin(), whole.end() - 4);
  EXPECT_PRED2(Contains, DecodeError(cut), "the P2 image is incomplete (4 of 6 values)");
  const std::string bitmap = "P1\n4 2\n0101\n10";
  EXPECT_PRED2(Contains, DecodeError({bitmap.begin(), bitmap.end()}), "(6 of 8 values)");
  const std::string header = "P5\n64 x\n255\n";
  EXPECT_PRED2(Contains, DecodeError({header.begin(), header.end()}), "header is damaged");
}

TEST(DecodeImage, AFormatMonoslDoesNotReadIsNamedWithTheOnesItDoes) {
  const std::string text = "#?RADIANCE\nFORMAT=32-bit_rle_rgbe\n";
  EXPECT_PRED2(Contains, DecodeError({text.begin(), text.end()}), "not an image monosl reads; give PNG, TIFF, JPEG, BMP, PGM/PPM or WebP");
  EXPECT_PRED2(Contains, DecodeError({}), "frame: the file is empty");
}

}  // namespace
}  // namespace monosl
