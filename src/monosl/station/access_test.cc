#include "monosl/station/access.h"

#include <gtest/gtest.h>
#include <opencv2/imgcodecs.hpp>

#include <filesystem>
#include <fstream>

#include "monosl/testing/error_message.h"

namespace monosl::station {
namespace {

using testing::ErrorMessageOf;

std::string Encoded(const std::string& extension, int width, int height) {
  std::vector<uint8_t> bytes;
  cv::imencode(extension, cv::Mat(height, width, CV_8UC1, cv::Scalar(40)), bytes);
  return std::string(bytes.begin(), bytes.end());
}

TEST(ImageUpload, ReadsTheSizeFromPngJpegAndTiffHeaders) {
  for (const char* extension : {".png", ".jpg", ".tiff"}) {
    const ImageHeader h = CheckImageUpload(Encoded(extension, 321, 123));
    EXPECT_EQ(h.width, 321) << extension;
    EXPECT_EQ(h.height, 123) << extension;
  }
}

TEST(ImageUpload, RefusesWhatIsNotAnImageOrTooLarge) {
  EXPECT_NE(ErrorMessageOf([] { CheckImageUpload("GIF89a........"); }).find("not a PNG, JPEG or TIFF"), std::string::npos);
  EXPECT_NE(ErrorMessageOf([] { CheckImageUpload(""); }).find("not a PNG, JPEG or TIFF"), std::string::npos);
  // A PNG header claiming 100000 × 100000 pixels: refused before anything is decoded.
  std::string png = Encoded(".png", 8, 8);
  for (int at : {16, 20}) {
    png[at] = 0;
    png[at + 1] = 1;
    png[at + 2] = char(0x86);
    png[at + 3] = char(0xa0);
  }
  EXPECT_NE(ErrorMessageOf([&] { CheckImageUpload(png); }).find("100000×100000 pixels"), std::string::npos);
  EXPECT_NE(ErrorMessageOf([] { CheckImageUpload(std::string("\x89PNG\r\n\x1a\n", 8)); }).find("no image header"), std::string::npos);
  EXPECT_NE(ErrorMessageOf([] { CheckImageUpload(std::string("\xff\xd8\xff\xe0\x00\x02", 6)); }).find("JPEG"), std::string::npos);
}

// Found by fuzz/fuzz_station: a directory offset of 0xfffffffe wrapped round
// in 32-bit arithmetic and the header was read far beyond the upload.
TEST(ImageUpload, ATiffDirectoryOffsetNearTwoToThe32IsRefused) {
  const std::string tiff("II*\0\xfe\xff\xff\xff\x08\0\0\0", 12);
  EXPECT_NE(ErrorMessageOf([&] { CheckImageUpload(tiff); }).find("first directory lies beyond its end"), std::string::npos);
}

TEST(Access, TellsLoopbackFromOtherAddresses) {
  EXPECT_TRUE(IsLoopbackAddress("127.0.0.1"));
  EXPECT_TRUE(IsLoopbackAddress("127.1.2.3"));
  EXPECT_TRUE(IsLoopbackAddress("::1"));
  EXPECT_TRUE(IsLoopbackAddress("localhost"));
  EXPECT_FALSE(IsLoopbackAddress("0.0.0.0"));
  EXPECT_FALSE(IsLoopbackAddress("192.168.1.4"));
  EXPECT_FALSE(IsLoopbackAddress("::"));
}

TEST(Access, ComparesTokens) {
  EXPECT_TRUE(TokensMatch("0123456789abcdef", "0123456789abcdef"));
  EXPECT_FALSE(TokensMatch("0123456789abcdeF", "0123456789abcdef"));
  EXPECT_FALSE(TokensMatch("0123456789abcde", "0123456789abcdef"));
  EXPECT_FALSE(TokensMatch("", "0123456789abcdef"));
}

TEST(Access, ReadsATokenFileAndRefusesAShortToken) {
  const std::filesystem::path path = std::filesystem::temp_directory_path() / ("monosl-token-" + std::to_string(::getpid()));
  std::ofstream(path) << "s3cr3t-t0ken-0123456789\nsecond line\n";
  EXPECT_EQ(ReadTokenFile(path.string()), "s3cr3t-t0ken-0123456789");
  std::ofstream(path) << "short\n";
  EXPECT_NE(ErrorMessageOf([&] { ReadTokenFile(path.string()); }).find("at least 16 characters"), std::string::npos);
  std::filesystem::remove(path);
  EXPECT_NE(ErrorMessageOf([&] { ReadTokenFile(path.string()); }).find("token file"), std::string::npos);
}

}  // namespace
}  // namespace monosl::station
