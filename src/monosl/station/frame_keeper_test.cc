#include "monosl/station/frame_keeper.h"

#include <gtest/gtest.h>

#include <filesystem>

#include "monosl/testing/temporary_folder.h"

namespace monosl::station {
namespace {

class FrameKeeperTest : public ::testing::Test {
 protected:
  size_t FilesInFolder() const {
    size_t n = 0;
    for (const auto& e : std::filesystem::directory_iterator(folder_)) n += e.is_regular_file();
    return n;
  }
  testing::TemporaryFolder temporary_{"monosl-keeper"};
  std::filesystem::path folder_ = temporary_.path() / "kept";
  cv::Mat image_ = cv::Mat(40, 60, CV_8UC1, cv::Scalar(90));
};

TEST_F(FrameKeeperTest, KeepsTheNewestWithinTheCount) {
  FrameKeeper keeper(folder_, 3, UINT64_MAX);
  for (int i = 0; i < 5; ++i) ASSERT_TRUE(keeper.Keep(std::to_string(i) + ".png", image_));
  EXPECT_EQ(FilesInFolder(), 3u);
  EXPECT_TRUE(keeper.Find("0.png").empty());
  EXPECT_FALSE(keeper.Find("4.png").empty());
}

TEST_F(FrameKeeperTest, KeepsWithinTheBytesAndCountsWhatWasThereBefore) {
  { FrameKeeper first(folder_, 100, UINT64_MAX); for (int i = 0; i < 4; ++i) first.Keep(std::to_string(i) + ".png", image_); }
  const uint64_t one = std::filesystem::file_size(folder_ / "0.png");
  FrameKeeper keeper(folder_, 100, 2 * one);  // the four from before are over the cap at once
  EXPECT_EQ(FilesInFolder(), 2u);
  keeper.Keep("4.png", image_);
  EXPECT_EQ(FilesInFolder(), 2u);
  EXPECT_FALSE(keeper.Find("4.png").empty());
}

TEST_F(FrameKeeperTest, NothingLeavesTheFolder) {
  FrameKeeper keeper(folder_, 10, UINT64_MAX);
  EXPECT_FALSE(keeper.Keep("../escape.png", image_));
  EXPECT_FALSE(keeper.Keep("", image_));
  EXPECT_FALSE(std::filesystem::exists(folder_.parent_path() / "escape.png"));
  EXPECT_TRUE(keeper.Find("../../etc/passwd").empty());
  EXPECT_TRUE(keeper.Find("..").empty());
  std::filesystem::create_symlink("/etc/passwd", folder_ / "link.png");
  EXPECT_TRUE(keeper.Find("link.png").empty());  // a link planted in the folder is not followed
}

TEST_F(FrameKeeperTest, KeepsNothingWithACapOfZero) {
  FrameKeeper keeper(folder_, 10, 0);
  EXPECT_FALSE(keeper.Keep("a.png", image_));
  EXPECT_EQ(FilesInFolder(), 0u);
}

}  // namespace
}  // namespace monosl::station
