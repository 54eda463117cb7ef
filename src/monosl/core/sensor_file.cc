#include "monosl/core/sensor_file.h"

#include <algorithm>
#include <opencv2/core.hpp>
#include <nlohmann/json.hpp>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <set>

#include "monosl/core/error.h"
#include "monosl/core/file_checks.h"
#include "monosl/core/structured_text.h"

namespace monosl {
namespace {

// Keys the sensor file knows; any other key is an error.
const std::set<std::string> kKnownKeys = {
    "image_width", "image_height", "camera_matrix", "distortion_coefficients", "laser_planes",
    "camera_from_laser", "working_range_mm", "pixel_pitch_um", "laser_fan_angle_deg",
    "laser_line_spacing_deg", "laser_colour",
    // Written by OpenCV's calibration sample and by `monosl calibrate`; ignored here.
    "calibration_time", "nframes", "nr_of_frames", "board_width", "board_height", "square_size",
    "aspectRatio", "fix_aspect_ratio", "flags", "avg_reprojection_error", "per_view_reprojection_errors",
    "extrinsic_parameters", "image_points", "grid_points", "rms", "report"};
// The keys of an !!opencv-matrix (OpenCV's JSON names the type in type_id).
const std::set<std::string> kMatrixKeys = {"type_id", "rows", "cols", "dt", "data"};

// No matrix of a sensor file is larger than this on a side.
constexpr int kMaxMatrixSide = 1000;

using nlohmann::json;

// The file is read by yaml-cpp or nlohmann-json, not by OpenCV's parser,
// which can spin for ever on malformed text (found by fuzz/fuzz_sensor_file)
// and allocates a matrix's declared size before checking its data.
class Reader {
 public:
  Reader(const std::string& path) : where_(std::filesystem::path(path).filename().string()) {
    const std::string text = ReadStructuredFileText(path, "sensor file");
    try {
      root_ = ParseStructuredText(text, where_);
    } catch (const Error& e) {
      std::string problem = e.what();
      if (problem.rfind(where_ + ": ", 0) == 0) problem.erase(0, where_.size() + 2);
      for (const char* kind : {"not valid YAML (", "not valid JSON ("}) {
        if (problem.rfind(kind, 0) == 0 && problem.back() == ')') problem = problem.substr(std::string(kind).size(), problem.size() - std::string(kind).size() - 1);
      }
      throw Error(where_ + ": not a valid OpenCV YAML or JSON file (" + problem + "); see docs/formats.md for the layout");
    }
    if (!root_.is_object() || root_.empty()) throw Error(where_ + ": the file holds no keys; see docs/formats.md for the layout");
    RequireKnownKeys(root_, where_, kKnownKeys, "see docs/formats.md");
  }

  const std::string& where() const { return where_; }

  bool Has(const std::string& key) const { return root_.contains(key) && !root_[key].is_null(); }

  int PositiveInt(const std::string& key) const {
    const json& node = Required(key);
    const double v = node.is_number() ? node.get<double>() : NAN;
    if (std::floor(v) == v && v >= -1e6 && v <= 1e6) return CheckPositive(key, static_cast<int>(v));
    throw Error(where_ + ": " + key + " must be an integer 1…1000000, got " + (node.is_number() ? std::to_string(v) : TypeName(node)));
  }

  double Number(const std::string& key) const {
    const json& node = Required(key);
    if (!node.is_number()) throw Error(where_ + ": " + key + " must be a number, got " + TypeName(node));
    const double value = node.get<double>();
    if (!std::isfinite(value)) throw Error(where_ + ": " + key + " is not a finite number");
    return value;
  }

  std::string Text(const std::string& key) const {
    const json& node = Required(key);
    if (!node.is_string()) throw Error(where_ + ": " + key + " must be text, got " + TypeName(node));
    return node.get<std::string>();
  }

  // A matrix of `rows`×`cols` (a value < 0 means any); accepts an
  // !!opencv-matrix (rows, cols, dt, data), a flat list (when the shape is
  // known) or a list of rows.
  cv::Mat Matrix(const std::string& key, int rows, int cols) const {
    const json& node = Required(key);
    cv::Mat m;
    if (node.is_object()) {
      m = FromOpenCvMatrix(key, node);
    } else if (node.is_array()) {
      m = FromSequence(key, node, rows, cols);
    } else {
      throw Error(where_ + ": " + key + " must be a matrix, got " + TypeName(node));
    }
    if ((rows >= 0 && m.rows != rows) || (cols >= 0 && m.cols != cols)) {
      throw Error(where_ + ": " + key + " must be " + Shape(rows, cols) + ", got " + std::to_string(m.rows) + "×" +
                  std::to_string(m.cols));
    }
    for (int r = 0; r < m.rows; ++r) {
      for (int c = 0; c < m.cols; ++c) {
        if (!std::isfinite(m.at<double>(r, c))) {
          throw Error(where_ + ": " + key + " has a non-finite value at row " + std::to_string(r) + ", column " +
                      std::to_string(c));
        }
      }
    }
    return m;
  }

 private:
  const json& Required(const std::string& key) const {
    if (!Has(key)) throw Error(where_ + ": missing key " + key + " (see docs/formats.md)");
    return root_[key];
  }

  int CheckPositive(const std::string& key, int value) const {
    if (value <= 0) throw Error(where_ + ": " + key + " must be positive, got " + std::to_string(value));
    return value;
  }

  // OpenCV's matrix map; its shape is checked against the data.
  cv::Mat FromOpenCvMatrix(const std::string& key, const json& node) const {
    RequireKnownKeys(node, where_ + ": " + key, kMatrixKeys, "an !!opencv-matrix has rows, cols, dt and data");
    const auto side = [&](const char* name) {
      const double v = node.contains(name) && node[name].is_number() ? node[name].get<double>() : 0.0;
      return std::floor(v) == v && v >= 1 && v <= kMaxMatrixSide ? static_cast<int>(v) : 0;
    };
    const int r = side("rows"), c = side("cols");
    const bool shaped = r > 0 && c > 0 && node.contains("data") && node["data"].is_array() &&
                        node["data"].size() == static_cast<size_t>(r) * static_cast<size_t>(c);
    if (!shaped) {
      throw Error(where_ + ": " + key + " must be an !!opencv-matrix with rows and cols (1…" + std::to_string(kMaxMatrixSide) +
                  ") and rows × cols values in data");
    }
    cv::Mat m(r, c, CV_64F);
    for (int i = 0; i < r * c; ++i) m.at<double>(i / c, i % c) = NumberIn(key, node["data"][static_cast<size_t>(i)]);
    return m;
  }

  cv::Mat FromSequence(const std::string& key, const json& node, int rows, int cols) const {
    std::vector<std::vector<double>> values;
    bool nested = false;
    for (const json& item : node) {
      if (item.is_array()) {
        nested = true;
        std::vector<double> row;
        for (const json& v : item) row.push_back(NumberIn(key, v));
        values.push_back(row);
      } else {
        if (nested) throw Error(where_ + ": " + key + " mixes numbers and lists");
        if (values.empty()) values.emplace_back();
        values.front().push_back(NumberIn(key, item));
      }
    }
    if (values.empty()) throw Error(where_ + ": " + key + " is an empty list");
    if (!nested) {
      // A flat list: reshape to the expected shape when the count fits.
      const int n = static_cast<int>(values.front().size());
      int r = rows, c = cols;
      if (r < 0 && c < 0) r = 1;  // a flat list of unknown shape is one row
      if (r < 0 && c > 0 && n % c == 0) r = n / c;
      if (c < 0 && r > 0 && n % r == 0) c = n / r;
      if (r < 0 || c < 0 || r * c != n) {
        throw Error(where_ + ": " + key + " has " + std::to_string(n) + " values, must be " + Shape(rows, cols));
      }
      cv::Mat m(r, c, CV_64F);
      for (int i = 0; i < n; ++i) m.at<double>(i / c, i % c) = values.front()[i];
      return m;
    }
    const size_t width = values.front().size();
    for (const auto& row : values) {
      if (row.size() != width) throw Error(where_ + ": " + key + " rows have different lengths");
    }
    if (values.size() > static_cast<size_t>(kMaxMatrixSide) || width > static_cast<size_t>(kMaxMatrixSide) || width == 0) {
      throw Error(where_ + ": " + key + " must have 1…" + std::to_string(kMaxMatrixSide) + " rows and columns");
    }
    cv::Mat m(static_cast<int>(values.size()), static_cast<int>(width), CV_64F);
    for (int r = 0; r < m.rows; ++r)
      for (int c = 0; c < m.cols; ++c) m.at<double>(r, c) = values[r][c];
    return m;
  }

  double NumberIn(const std::string& key, const json& v) const {
    if (!v.is_number()) throw Error(where_ + ": " + key + " must hold numbers, got " + TypeName(v));
    return v.get<double>();
  }

  static std::string Shape(int rows, int cols) {
    return (rows < 0 ? std::string("N") : std::to_string(rows)) + "×" + (cols < 0 ? std::string("N") : std::to_string(cols));
  }

  static std::string TypeName(const json& node) {
    if (node.is_string()) return "the text '" + node.get<std::string>() + "'";
    if (node.is_array()) return "a list";
    if (node.is_object()) return "a map";
    if (node.is_boolean()) return node.get<bool>() ? "true" : "false";
    if (node.is_number_integer()) return "an integer";
    if (node.is_number()) return "a number";
    return "an empty value";
  }

  std::string where_;
  json root_;
};

PinholeCamera ReadCamera(const Reader& reader) {
  const std::string& where = reader.where();
  const int width = reader.PositiveInt("image_width");
  const int height = reader.PositiveInt("image_height");
  const cv::Mat k = reader.Matrix("camera_matrix", 3, 3);
  Eigen::Matrix3d camera_matrix;
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c) camera_matrix(r, c) = k.at<double>(r, c);
  if (!(camera_matrix(0, 0) > 0.0) || !(camera_matrix(1, 1) > 0.0)) {
    throw Error(where + ": camera_matrix focal lengths fx, fy must be positive, got fx = " +
                std::to_string(camera_matrix(0, 0)) + ", fy = " + std::to_string(camera_matrix(1, 1)));
  }
  if (camera_matrix(1, 0) != 0.0 || camera_matrix(2, 0) != 0.0 || camera_matrix(2, 1) != 0.0 || camera_matrix(2, 2) != 1.0) {
    throw Error(where + ": camera_matrix must have the form [fx s cx; 0 fy cy; 0 0 1]");
  }
  std::vector<double> distortion;
  if (reader.Has("distortion_coefficients")) {
    cv::Mat d = reader.Matrix("distortion_coefficients", -1, -1);
    if (d.rows != 1 && d.cols != 1) {
      throw Error(where + ": distortion_coefficients must be a 1×N or N×1 list, got " + std::to_string(d.rows) + "×" +
                  std::to_string(d.cols));
    }
    d = d.reshape(1, 1);
    distortion.assign(d.ptr<double>(), d.ptr<double>() + d.cols);
    const size_t n = distortion.size();
    if (n != 4 && n != 5 && n != 8 && n != 12) {
      throw Error(where + ": distortion_coefficients must have 4, 5, 8 or 12 values (OpenCV order k1 k2 p1 p2 k3 …), got " +
                  std::to_string(n));
    }
  }
  try {
    return PinholeCamera(width, height, camera_matrix, distortion);
  } catch (const Error& e) {
    throw Error(where + ": " + e.what());
  }
}

void WriteMatrix(cv::FileStorage& fs, const std::string& key, const Eigen::MatrixXd& m) {
  cv::Mat mat(static_cast<int>(m.rows()), static_cast<int>(m.cols()), CV_64F);
  for (int r = 0; r < mat.rows; ++r)
    for (int c = 0; c < mat.cols; ++c) mat.at<double>(r, c) = m(r, c);
  fs << key << mat;
}

cv::FileStorage OpenForWriting(const std::string& path) {
  cv::FileStorage fs;
  try {
    fs.open(path, cv::FileStorage::WRITE);
  } catch (const cv::Exception& e) {
    throw Error(path + ": cannot write the file (" + e.err + ")");
  }
  if (!fs.isOpened()) throw Error(path + ": cannot write the file (does its folder exist?)");
  return fs;
}

void WriteCameraKeys(cv::FileStorage& fs, const PinholeCamera& camera) {
  fs << "image_width" << camera.width() << "image_height" << camera.height();
  WriteMatrix(fs, "camera_matrix", camera.camera_matrix());
  Eigen::MatrixXd d(1, camera.distortion().size());
  for (size_t i = 0; i < camera.distortion().size(); ++i) d(0, i) = camera.distortion()[i];
  if (!camera.distortion().empty()) WriteMatrix(fs, "distortion_coefficients", d);
}

}  // namespace

PinholeCamera LoadCamera(const std::string& path) {
  const Reader reader(path);
  return ReadCamera(reader);
}

Sensor LoadSensor(const std::string& path, std::vector<std::string>* warnings) {
  const Reader reader(path);
  SensorParts parts;
  parts.camera = ReadCamera(reader);
  const cv::Mat planes = reader.Matrix("laser_planes", -1, 4);
  if (planes.rows == 0) throw Error(reader.where() + ": laser_planes must have at least one row");
  for (int r = 0; r < planes.rows; ++r) {
    parts.laser_planes.push_back(Plane::FromCoefficients(
        {planes.at<double>(r, 0), planes.at<double>(r, 1), planes.at<double>(r, 2), planes.at<double>(r, 3)}));
  }
  if (reader.Has("camera_from_laser")) {
    const cv::Mat t = reader.Matrix("camera_from_laser", 4, 4);
    Eigen::Matrix4d m;
    for (int r = 0; r < 4; ++r)
      for (int c = 0; c < 4; ++c) m(r, c) = t.at<double>(r, c);
    Eigen::Isometry3d pose;
    pose.matrix() = m;
    parts.camera_from_laser = pose;
  }
  if (reader.Has("working_range_mm")) {
    const cv::Mat range = reader.Matrix("working_range_mm", 1, 2);
    parts.working_range = WorkingRange{range.at<double>(0, 0), range.at<double>(0, 1)};
  }
  if (reader.Has("pixel_pitch_um")) parts.pixel_pitch_um = reader.Number("pixel_pitch_um");
  if (reader.Has("laser_fan_angle_deg")) parts.fan_angle_deg = reader.Number("laser_fan_angle_deg");
  if (reader.Has("laser_line_spacing_deg")) parts.line_spacing_deg = reader.Number("laser_line_spacing_deg");
  if (reader.Has("laser_colour")) {
    try {
      parts.laser_colour = LaserColourFromString(reader.Text("laser_colour"));
    } catch (const Error& e) {
      throw Error(reader.where() + ": laser_colour: " + e.what());
    }
  }
  return Sensor::FromParts(std::move(parts), warnings, reader.where());
}

void SaveSensor(const Sensor& sensor, const std::string& path) {
  cv::FileStorage fs = OpenForWriting(path);
  WriteCameraKeys(fs, sensor.camera());
  Eigen::MatrixXd planes(sensor.plane_count(), 4);
  for (int i = 0; i < sensor.plane_count(); ++i) planes.row(i) = sensor.laser_planes()[i].Coefficients().transpose();
  WriteMatrix(fs, "laser_planes", planes);
  WriteMatrix(fs, "camera_from_laser", sensor.camera_from_laser().matrix());
  if (sensor.working_range()) {
    Eigen::MatrixXd range(1, 2);
    range << sensor.working_range()->min_mm, sensor.working_range()->max_mm;
    WriteMatrix(fs, "working_range_mm", range);
  }
  if (sensor.pixel_pitch_um()) fs << "pixel_pitch_um" << *sensor.pixel_pitch_um();
  if (sensor.fan_angle_deg()) fs << "laser_fan_angle_deg" << *sensor.fan_angle_deg();
  if (sensor.line_spacing_deg()) fs << "laser_line_spacing_deg" << *sensor.line_spacing_deg();
  if (sensor.laser_colour() != LaserColour::kAuto) fs << "laser_colour" << ToString(sensor.laser_colour());
}

}  // namespace monosl
