#include "monosl/core/sensor_file.h"

#include <algorithm>
#include <opencv2/core.hpp>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <set>

#include "monosl/core/error.h"
#include "monosl/core/file_checks.h"

namespace monosl {
namespace {

// Keys the sensor file knows; any other top-level key gets a warning.
const std::set<std::string> kKnownKeys = {
    "image_width", "image_height", "camera_matrix", "distortion_coefficients", "laser_planes",
    "camera_from_laser", "working_range_mm", "pixel_pitch_um", "laser_fan_angle_deg",
    "laser_line_spacing_deg", "laser_colour",
    // Written by OpenCV's calibration sample and by `monosl calibrate`; ignored here.
    "calibration_time", "nframes", "nr_of_frames", "board_width", "board_height", "square_size",
    "aspectRatio", "fix_aspect_ratio", "flags", "avg_reprojection_error", "per_view_reprojection_errors",
    "extrinsic_parameters", "image_points", "grid_points", "rms", "report"};

// No matrix of a sensor file is larger than this on a side.
constexpr int kMaxMatrixSide = 1000;

class Reader {
 public:
  Reader(const std::string& path) : where_(std::filesystem::path(path).filename().string()) {
    RequireInputFile(path, "sensor file", kMaxStructuredBytes);
    std::ifstream in(path, std::ios::binary);
    const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    RequireShallowText(text, where_);
    try {
      storage_.open(text, cv::FileStorage::READ | cv::FileStorage::MEMORY);
    } catch (const cv::Exception& e) {
      throw Error(where_ + ": not a valid OpenCV YAML or JSON file (" + Trim(e.err) +
                  "); see docs/formats.md for the layout");
    } catch (const std::exception& e) {  // OpenCV's parser lets some of its own failures through as these
      throw Error(where_ + ": not a valid OpenCV YAML or JSON file (the parser failed: " + e.what() +
                  "); see docs/formats.md for the layout");
    }
    if (!storage_.isOpened()) throw Error(where_ + ": cannot read the file as OpenCV YAML or JSON");
    if (storage_.root().empty() || !storage_.root().isMap()) {
      throw Error(where_ + ": the file holds no keys; see docs/formats.md for the layout");
    }
    std::vector<std::string> keys;
    for (const cv::FileNode& node : storage_.root()) {
      if (std::find(keys.begin(), keys.end(), node.name()) != keys.end()) {
        throw Error(where_ + ": the key " + node.name() + " appears twice; keep one");
      }
      keys.push_back(node.name());
    }
  }

  const std::string& where() const { return where_; }

  void WarnUnknownKeys(std::vector<std::string>* warnings) const {
    if (!warnings) return;
    for (const std::string& key : storage_.root().keys()) {
      if (!kKnownKeys.count(key)) warnings->push_back(where_ + ": unknown key '" + key + "' ignored");
    }
  }

  bool Has(const std::string& key) const {
    const cv::FileNode node = storage_[key];
    return !node.empty() && !node.isNone();
  }

  int PositiveInt(const std::string& key) const {
    const cv::FileNode node = Required(key);
    if (!node.isInt()) {
      const double v = node.isReal() ? node.real() : NAN;
      if (std::floor(v) == v && v >= 1 && v <= 1e6) return CheckPositive(key, static_cast<int>(v));
      throw Error(where_ + ": " + key + " must be an integer 1…1000000, got " + (node.isReal() ? std::to_string(v) : TypeName(node)));
    }
    return CheckPositive(key, static_cast<int>(node));
  }

  double Number(const std::string& key) const {
    const cv::FileNode node = Required(key);
    if (!node.isInt() && !node.isReal()) throw Error(where_ + ": " + key + " must be a number, got " + TypeName(node));
    const double value = node.real();
    if (!std::isfinite(value)) throw Error(where_ + ": " + key + " is not a finite number");
    return value;
  }

  std::string Text(const std::string& key) const {
    const cv::FileNode node = Required(key);
    if (!node.isString()) throw Error(where_ + ": " + key + " must be text, got " + TypeName(node));
    return node.string();
  }

  // A matrix of `rows`×`cols` (a value < 0 means any); accepts an
  // !!opencv-matrix, a flat list (when the shape is known) or a list of rows.
  cv::Mat Matrix(const std::string& key, int rows, int cols) const {
    const cv::FileNode node = Required(key);
    cv::Mat m;
    if (node.isMap()) {
      // The shape is checked against the data before OpenCV allocates it.
      const cv::FileNode node_rows = node["rows"], node_cols = node["cols"], data = node["data"];
      const bool shaped = node_rows.isInt() && node_cols.isInt() && data.isSeq() && static_cast<int>(node_rows) > 0 &&
                          static_cast<int>(node_cols) > 0 && static_cast<int>(node_rows) <= kMaxMatrixSide &&
                          static_cast<int>(node_cols) <= kMaxMatrixSide &&
                          data.size() == static_cast<size_t>(static_cast<int>(node_rows)) * static_cast<int>(node_cols);
      if (!shaped) {
        throw Error(where_ + ": " + key + " must be an !!opencv-matrix with rows and cols (1…" + std::to_string(kMaxMatrixSide) +
                    ") and rows × cols values in data");
      }
      try {
        node >> m;
      } catch (const std::exception&) {  // cv::Exception, or the parser's own length and allocation failures
        m = cv::Mat();
      }
      if (m.empty()) throw Error(where_ + ": " + key + " must be an !!opencv-matrix with rows, cols, dt and data");
      if (m.channels() != 1) {
        throw Error(where_ + ": " + key + " must be a single-channel matrix, got " + std::to_string(m.channels()) + " channels");
      }
      m.convertTo(m, CV_64F);
    } else if (node.isSeq()) {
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
  cv::FileNode Required(const std::string& key) const {
    const cv::FileNode node = storage_[key];
    if (node.empty() || node.isNone()) throw Error(where_ + ": missing key " + key + " (see docs/formats.md)");
    return node;
  }

  int CheckPositive(const std::string& key, int value) const {
    if (value <= 0) throw Error(where_ + ": " + key + " must be positive, got " + std::to_string(value));
    return value;
  }

  cv::Mat FromSequence(const std::string& key, const cv::FileNode& node, int rows, int cols) const {
    std::vector<std::vector<double>> values;
    bool nested = false;
    for (const cv::FileNode& item : node) {
      if (item.isSeq()) {
        nested = true;
        std::vector<double> row;
        for (const cv::FileNode& v : item) row.push_back(NumberIn(key, v));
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
    cv::Mat m(static_cast<int>(values.size()), static_cast<int>(width), CV_64F);
    for (int r = 0; r < m.rows; ++r)
      for (int c = 0; c < m.cols; ++c) m.at<double>(r, c) = values[r][c];
    return m;
  }

  double NumberIn(const std::string& key, const cv::FileNode& v) const {
    if (!v.isInt() && !v.isReal()) throw Error(where_ + ": " + key + " must hold numbers, got " + TypeName(v));
    return v.real();
  }

  static std::string Shape(int rows, int cols) {
    return (rows < 0 ? std::string("N") : std::to_string(rows)) + "×" + (cols < 0 ? std::string("N") : std::to_string(cols));
  }

  static std::string TypeName(const cv::FileNode& node) {
    if (node.isString()) return "the text '" + node.string() + "'";
    if (node.isSeq()) return "a list";
    if (node.isMap()) return "a map";
    if (node.isInt()) return "an integer";
    if (node.isReal()) return "a number";
    return "an empty value";
  }

  static std::string Trim(const std::string& s) {
    const auto end = s.find_last_not_of(" \n\r\t");
    return end == std::string::npos ? s : s.substr(0, end + 1);
  }

  std::string where_;
  cv::FileStorage storage_;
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
  return PinholeCamera(width, height, camera_matrix, distortion);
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

PinholeCamera LoadCamera(const std::string& path, std::vector<std::string>* warnings) {
  const Reader reader(path);
  reader.WarnUnknownKeys(warnings);
  return ReadCamera(reader);
}

Sensor LoadSensor(const std::string& path, std::vector<std::string>* warnings) {
  const Reader reader(path);
  reader.WarnUnknownKeys(warnings);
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

void SaveCamera(const PinholeCamera& camera, const std::string& path,
                const std::vector<std::pair<std::string, double>>& extra_scalars) {
  cv::FileStorage fs = OpenForWriting(path);
  WriteCameraKeys(fs, camera);
  for (const auto& [key, value] : extra_scalars) fs << key << value;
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
