#include "monosl/acquire/aravis_source.h"

#include <gtest/gtest.h>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/videoio.hpp>

#include <filesystem>

#include "monosl/acquire/frame_source.h"
#include "monosl/core/build_parts.h"
#include "monosl/core/error.h"
#include "monosl/testing/error_message.h"
#include "monosl/core/image_file.h"
#include "monosl/core/sensor_design.h"
#include "monosl/gapflush/gauge.h"
#include "monosl/testing/rendered_scene.h"

namespace monosl::acquire {
namespace {

namespace fs = std::filesystem;

fs::path TempFolder(const std::string& name) {
  const fs::path dir = fs::temp_directory_path() / ("monosl_acquire_" + std::to_string(::getpid()) + "_" + name);
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir;
}

// Three joints of known gaps rendered for the small test sensor, as PNG files.
struct Joints {
  Sensor sensor = testing::SmallTestSensor();
  std::vector<double> gaps{3.0, 4.0, 5.0};
  fs::path folder;
};

Joints RenderJoints(const std::string& name) {
  Joints j;
  j.folder = TempFolder(name);
  sim::RenderOptions options;
  options.camera.supersampling = 1;
  for (size_t k = 0; k < j.gaps.size(); ++k) {
    const testing::RenderedScene r = testing::RenderScene(j.sensor, "gapflush", {{"gap", std::to_string(j.gaps[k])}}, options, k + 1);
    cv::imwrite((j.folder / ("joint_" + std::to_string(k) + ".png")).string(), r.frame.image);
  }
  return j;
}

TEST(FrameSources, AFolderIsReadInNameOrderAndItsFramesMeasured) {
  const Joints j = RenderJoints("folder");
  std::unique_ptr<FrameSource> source = OpenSource("dir:" + j.folder.string());
  EXPECT_FALSE(source->live());
  const gapflush::GapFlushGauge gauge(j.sensor, gapflush::GapFlushOptions{});
  Frame frame;
  for (double gap : j.gaps) {
    ASSERT_TRUE(source->Next(&frame));
    EXPECT_TRUE(frame.image.empty()) << "folder frames come encoded, for the measuring thread to decode";
    const gapflush::GapFlushResult r = gauge.Measure(DecodeImage(frame.encoded, frame.name));
    ASSERT_EQ(r.status, gapflush::GapFlushStatus::kOk) << frame.name << ": " << r.reason;
    EXPECT_NEAR(r.gap_mm, gap, 0.05) << frame.name;
  }
  EXPECT_FALSE(source->Next(&frame));
  EXPECT_EQ(source->counts().received, 3u);
}

TEST(FrameSources, AVideoGivesItsFramesWithTheirIndex) {
  const fs::path dir = TempFolder("video");
  const std::string path = (dir / "clip.avi").string();
  {
    cv::VideoWriter writer(path, cv::VideoWriter::fourcc('M', 'J', 'P', 'G'), 25, cv::Size(64, 48), false);
    ASSERT_TRUE(writer.isOpened());
    for (int k = 0; k < 4; ++k) writer.write(cv::Mat(48, 64, CV_8UC1, cv::Scalar(40 * k)));
  }
  std::unique_ptr<FrameSource> source = OpenSource(path);
  Frame frame;
  int count = 0;
  while (source->Next(&frame)) {
    EXPECT_EQ(frame.name, path + ":" + std::to_string(count));
    EXPECT_NEAR(cv::mean(frame.image)[0], 40 * count, 3);
    ++count;
  }
  EXPECT_EQ(count, 4);
  EXPECT_NEAR(source->frame_rate(), 25, 0.01);
}

TEST(FrameSources, TheSimulatorStreamsAJointMovingAlongItsLength) {
  std::unique_ptr<FrameSource> source = OpenSource("sim:gapflush?gap=4.3&frames=2&sweep=20");
  const Sensor sensor = BuiltinSensor("thesis");
  const gapflush::GapFlushGauge gauge(sensor, gapflush::GapFlushOptions{});
  Frame frame;
  std::vector<cv::Mat> images;
  while (source->Next(&frame)) {
    EXPECT_EQ(frame.name, "sim:gapflush#" + std::to_string(images.size()));
    const gapflush::GapFlushResult r = gauge.Measure(frame.image);
    ASSERT_EQ(r.status, gapflush::GapFlushStatus::kOk) << r.reason;
    EXPECT_NEAR(r.gap_mm, 4.3, 0.02);
    images.push_back(frame.image);
  }
  ASSERT_EQ(images.size(), 2u);
  EXPECT_GT(cv::norm(images[0], images[1], cv::NORM_L1), 0) << "the specimen moved between the frames";
  EXPECT_NE(testing::ErrorMessageOf([] { OpenSource("sim:plane?sweep=5"); }).find("moves by its own frames"), std::string::npos);
  EXPECT_NE(testing::ErrorMessageOf([] { OpenSource("sim:gapflush?gapp=4"); }).find("has no parameter 'gapp'"), std::string::npos);
  EXPECT_NE(testing::ErrorMessageOf([] { OpenSource("sim:gapflush?frames=0"); }).find("frames must be 1…100000"), std::string::npos);
}

TEST(FrameSources, BadUrisAreNamed) {
  EXPECT_NE(testing::ErrorMessageOf([] { OpenSource("ftp://camera"); }).find("unknown frame source 'ftp://camera'"), std::string::npos);
  EXPECT_NE(testing::ErrorMessageOf([] { OpenSource("dir:/nonexistent/frames"); }).find("not a folder"), std::string::npos);
  if (!MONOSL_WITH_ARAVIS) return;  // without Aravis: CamerasAreRefusedInOneLineWithoutAravis
  EXPECT_NE(testing::ErrorMessageOf([] { OpenSource("aravis:"); }).find("give a device id"), std::string::npos);
  EXPECT_NE(testing::ErrorMessageOf([] { OpenSource("aravis:Fake_1?shutter=3"); }).find("unknown setting 'shutter'"), std::string::npos);
  EXPECT_NE(testing::ErrorMessageOf([] { OpenSource("aravis:Fake_1?format=YUV422"); }).find("format must be one of"), std::string::npos);
  EXPECT_NE(testing::ErrorMessageOf([] { OpenSource("aravis:NoSuchCamera_9"); }).find("not found"), std::string::npos);
}

TEST(FrameSources, CamerasAreRefusedInOneLineWithoutAravis) {
  if (MONOSL_WITH_ARAVIS) GTEST_SKIP() << "this monosl has Aravis cameras";
  const std::string expected = "monosl was built without Aravis cameras (";
  EXPECT_EQ(testing::ErrorMessageOf([] { OpenSource("aravis:Fake_1"); }).rfind(expected, 0), 0u);
  EXPECT_EQ(testing::ErrorMessageOf([] { CheckSourceUri("aravis:Fake_1?fps=5"); }).rfind(expected, 0), 0u);
  EXPECT_EQ(testing::ErrorMessageOf([] { ListCameras(true); }).rfind(expected, 0), 0u);
}

TEST(AravisFakeCamera, AStreamThatStopsDeliveringGivesAClearErrorNotAHang) {
  if (!MONOSL_WITH_ARAVIS) GTEST_SKIP() << "this monosl has no Aravis cameras";
  std::unique_ptr<FrameSource> camera = OpenSource("aravis:Fake_1?fps=0.1&timeout=0.3");
  Frame frame;
  const auto start = std::chrono::steady_clock::now();
  std::string message;
  for (int k = 0; k < 3 && message.empty(); ++k) message = testing::ErrorMessageOf([&] { camera->Next(&frame); });
  EXPECT_NE(message.find("no frame within 0.30 s"), std::string::npos) << message;
  EXPECT_LT(std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count(), 15.0);
}

TEST(AravisFakeCamera, IsListedAndStreamsTheSimulatorsFramesMeasuredAgainstTheTruth) {
  if (!MONOSL_WITH_ARAVIS) GTEST_SKIP() << "this monosl has no Aravis cameras";
  bool listed = false;
  for (const CameraInfo& c : ListCameras(true)) listed = listed || c.id == "Fake_1";
  EXPECT_TRUE(listed);

  const Joints j = RenderJoints("fake");
  std::unique_ptr<FrameSource> camera = OpenSource("aravis:Fake_1?fill=" + j.folder.string() + "&fps=50&buffers=4");
  EXPECT_TRUE(camera->live());
  EXPECT_NE(camera->description().find("648×486"), std::string::npos) << camera->description();
  const gapflush::GapFlushGauge gauge(j.sensor, gapflush::GapFlushOptions{});
  Frame frame;
  uint64_t last_id = 0;
  for (int k = 0; k < 6; ++k) {
    ASSERT_TRUE(camera->Next(&frame));
    EXPECT_EQ(frame.pixel_format, "Mono8");
    EXPECT_EQ(frame.image.size(), cv::Size(648, 486));
    EXPECT_NE(frame.lease, nullptr) << "a camera frame views its buffer";
    if (k > 0) {
      EXPECT_GT(frame.id, last_id);
    }
    last_id = frame.id;
    const gapflush::GapFlushResult r = gauge.Measure(frame.image);
    ASSERT_EQ(r.status, gapflush::GapFlushStatus::kOk) << frame.name << ": " << r.reason;
    // The fake camera plays the joints in a loop, one per frame.
    EXPECT_NEAR(r.gap_mm, j.gaps[k % 3], 0.05) << frame.name;
  }
  EXPECT_EQ(camera->counts().received, 6u);
}

}  // namespace
}  // namespace monosl::acquire
