// surface: the files for other tools of the results.
#include "monosl/io/surface_output.h"

#include <opencv2/imgproc.hpp>
#include <cmath>
#include <array>
#include <cstring>
#include <limits>
#include <fstream>

#include "monosl/core/error.h"
#include "monosl/core/image_file.h"
#include "monosl/core/json_values.h"
#include "monosl/io/status_names.h"

namespace monosl::io {

namespace {

template <typename T>
void Put(std::ofstream& out, T value) {
  out.write(reinterpret_cast<const char*>(&value), sizeof value);  // x86-64 is little-endian, as the header says
}

std::ofstream OpenBinary(const std::string& path) {
  std::ofstream out(path, std::ios::binary);
  if (!out) throw Error(path + ": cannot write the file (does its folder exist?)");
  return out;
}

}  // namespace

void WriteCloudPly(const std::string& path, const std::vector<surface::CloudPoint>& cloud) {
  std::ofstream out = OpenBinary(path);
  out << "ply\nformat binary_little_endian 1.0\ncomment monosl stripe points, laser (or common) frame, mm\n"
      << "element vertex " << cloud.size() << "\n"
      << "property float x\nproperty float y\nproperty float z\nproperty int plane\nproperty float intensity\nproperty int frame\n"
      << "end_header\n";
  for (const surface::CloudPoint& p : cloud) {
    Put<float>(out, static_cast<float>(p.position.x()));
    Put<float>(out, static_cast<float>(p.position.y()));
    Put<float>(out, static_cast<float>(p.position.z()));
    Put<int32_t>(out, p.plane);
    Put<float>(out, p.intensity);
    Put<int32_t>(out, p.frame);
  }
  if (!out) throw Error(path + ": writing failed");
}

void WriteGridMeshPly(const std::string& path, const surface::HeightGrid& grid) {
  std::vector<int> index(grid.rows() * grid.cols(), -1);
  int vertices = 0;
  for (int j = 0; j < grid.rows(); ++j)
    for (int i = 0; i < grid.cols(); ++i)
      if (grid.support.at<uint8_t>(j, i)) index[j * grid.cols() + i] = vertices++;
  std::vector<std::array<int, 3>> faces;
  for (int j = 0; j + 1 < grid.rows(); ++j) {
    for (int i = 0; i + 1 < grid.cols(); ++i) {
      const int a = index[j * grid.cols() + i], b = index[j * grid.cols() + i + 1];
      const int c = index[(j + 1) * grid.cols() + i], d = index[(j + 1) * grid.cols() + i + 1];
      if (a < 0 || b < 0 || c < 0 || d < 0) continue;
      faces.push_back({a, b, d});
      faces.push_back({a, d, c});
    }
  }
  std::ofstream out = OpenBinary(path);
  out << "ply\nformat binary_little_endian 1.0\ncomment monosl height grid, mm\n"
      << "element vertex " << vertices << "\nproperty float x\nproperty float y\nproperty float z\n"
      << "element face " << faces.size() << "\nproperty list uchar int vertex_indices\nend_header\n";
  for (int j = 0; j < grid.rows(); ++j) {
    for (int i = 0; i < grid.cols(); ++i) {
      if (index[j * grid.cols() + i] < 0) continue;
      Put<float>(out, static_cast<float>(grid.x0 + i * grid.cell));
      Put<float>(out, static_cast<float>(grid.y0 + j * grid.cell));
      Put<float>(out, grid.heights.at<float>(j, i));
    }
  }
  for (const auto& f : faces) {
    Put<uint8_t>(out, 3);
    for (int v : f) Put<int32_t>(out, v);
  }
  if (!out) throw Error(path + ": writing failed");
}

void WriteGridTiff(const std::string& path, const surface::HeightGrid& grid) {
  cv::Mat heights = grid.heights.clone();
  heights.setTo(std::numeric_limits<float>::quiet_NaN(), grid.support == 0);
  WriteImage(path, heights);
}

void WriteGridPng(const std::string& path, const surface::HeightGrid& grid) {
  double low, high;
  cv::minMaxLoc(grid.heights, &low, &high, nullptr, nullptr, grid.support);
  cv::Mat scaled;
  grid.heights.convertTo(scaled, CV_8U, high > low ? 255.0 / (high - low) : 0.0, high > low ? -255.0 * low / (high - low) : 128.0);
  cv::Mat colour;
  cv::applyColorMap(scaled, colour, cv::COLORMAP_TURBO);
  colour.setTo(cv::Scalar(0, 0, 0), grid.support == 0);
  // Small grids are enlarged so a person can see the cells.
  const int factor = std::max(1, 600 / std::max(grid.cols(), grid.rows()));
  if (factor > 1) cv::resize(colour, colour, cv::Size(), factor, factor, cv::INTER_NEAREST);
  WriteImage(path, colour);
}

void WriteGridEdges(const std::string& path, const surface::HeightGrid& grid) {
  WriteImage(path, grid.edges.empty() ? cv::Mat(cv::Mat::zeros(grid.heights.size(), CV_8U)) : grid.edges);
}

}  // namespace monosl::io
