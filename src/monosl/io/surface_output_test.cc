#include "monosl/io/surface_output.h"

#include <gtest/gtest.h>
#include <opencv2/imgcodecs.hpp>

#include <filesystem>
#include <fstream>
#include <sstream>

namespace monosl::io {
namespace {

std::string Temp(const std::string& name) {
  return (std::filesystem::temp_directory_path() / ("monosl_io_" + std::to_string(::getpid()) + "_" + name)).string();
}

TEST(SurfaceOutput, CloudPlyHasAStandardHeaderAndTheBinaryPoints) {
  std::vector<surface::CloudPoint> cloud{{Eigen::Vector3d(1.5, -2.25, 220.125), 3, 40.0f, 1},
                                         {Eigen::Vector3d(0, 0, 200), 0, 10.0f, 0}};
  const std::string path = Temp("cloud.ply");
  WriteCloudPly(path, cloud);
  std::ifstream in(path, std::ios::binary);
  std::string line, header;
  while (std::getline(in, line) && line != "end_header") header += line + "\n";
  EXPECT_NE(header.find("format binary_little_endian 1.0"), std::string::npos);
  EXPECT_NE(header.find("element vertex 2"), std::string::npos);
  EXPECT_NE(header.find("property float x\nproperty float y\nproperty float z"), std::string::npos);
  float xyz[3];
  int32_t plane;
  in.read(reinterpret_cast<char*>(xyz), sizeof xyz);
  in.read(reinterpret_cast<char*>(&plane), sizeof plane);
  EXPECT_FLOAT_EQ(xyz[0], 1.5f);
  EXPECT_FLOAT_EQ(xyz[1], -2.25f);
  EXPECT_FLOAT_EQ(xyz[2], 220.125f);
  EXPECT_EQ(plane, 3);
  const auto size = std::filesystem::file_size(path);
  EXPECT_EQ(size, header.size() + std::string("end_header\n").size() + 2 * (3 * 4 + 4 + 4 + 4));
}

TEST(SurfaceOutput, GridTiffIsFloatWithNaNWhereThereIsNoData) {
  surface::HeightGrid grid;
  grid.heights = (cv::Mat_<float>(2, 3) << 1.25f, 2.5f, 3.0f, 4.0f, 5.0f, 6.5f);
  grid.support = (cv::Mat_<uint8_t>(2, 3) << 255, 255, 0, 255, 255, 255);
  const std::string tiff = Temp("grid.tiff"), png = Temp("grid.png"), mesh = Temp("grid.ply");
  WriteGridTiff(tiff, grid);
  const cv::Mat back = cv::imread(tiff, cv::IMREAD_UNCHANGED);
  ASSERT_EQ(back.type(), CV_32F);
  EXPECT_FLOAT_EQ(back.at<float>(1, 2), 6.5f);
  EXPECT_TRUE(std::isnan(back.at<float>(0, 2)));
  WriteGridPng(png, grid);
  EXPECT_EQ(cv::imread(png).channels(), 3);
  WriteGridMeshPly(mesh, grid);
  std::ifstream in(mesh);
  std::stringstream text;
  text << in.rdbuf();
  EXPECT_NE(text.str().find("element vertex 5"), std::string::npos);
  EXPECT_NE(text.str().find("element face 2"), std::string::npos);  // only the left cell has four supported nodes
}

TEST(SurfaceOutput, EdgeMaskFileAndJsonSayWhichNodesStraddleAStep) {
  surface::HeightGrid grid;
  grid.heights = cv::Mat::zeros(2, 3, CV_32F);
  grid.support = cv::Mat(2, 3, CV_8U, cv::Scalar(255));
  grid.edges = (cv::Mat_<uint8_t>(2, 3) << 0, 255, 255, 0, 0, 255);
  grid.smoothing = surface::GridSmoothing::kRobust;
  grid.solves = 4;
  grid.noise_mm = 0.02;
  const std::string png = Temp("edges.png");
  WriteGridEdges(png, grid);
  const cv::Mat back = cv::imread(png, cv::IMREAD_UNCHANGED);
  ASSERT_EQ(back.type(), CV_8U);
  EXPECT_EQ(cv::countNonZero(back != grid.edges), 0);
  const nlohmann::json json = GridToJson(grid);
  EXPECT_EQ(json["edge_nodes"], 3);
  EXPECT_EQ(json["smoothing"], "robust");
  EXPECT_EQ(json["solves"], 4);
  EXPECT_DOUBLE_EQ(json["noise_mm"].get<double>(), 0.02);
}

}  // namespace
}  // namespace monosl::io
