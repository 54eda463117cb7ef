#include "monosl/core/sensor_file.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>

#include "monosl/core/error.h"
#include "monosl/core/sensor_design.h"

namespace monosl {
namespace {

namespace fs = std::filesystem;

std::string TempPath(const std::string& name) {
  const fs::path dir = fs::temp_directory_path() / ("monosl_sensor_file_test_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  return (dir / name).string();
}

// A value that marks where a test writes text no number can express (.Nan, .Inf).
constexpr double kSentinel = 123456.75;
std::string WithSentinel(std::string text, const std::string& replacement) {
  return text.replace(text.find("123456.75"), 9, replacement);
}

std::string MatrixText(int rows, int cols, const std::vector<double>& values) {
  std::ostringstream s;
  s.precision(17);
  s << "!!opencv-matrix\n   rows: " << rows << "\n   cols: " << cols << "\n   dt: d\n   data: [ ";
  for (size_t i = 0; i < values.size(); ++i) s << (i ? ", " : "") << values[i];
  s << " ]";
  return s.str();
}

// The keys of a valid thesis-sensor file as text, to be edited case by case.
std::map<std::string, std::string> ValidKeys() {
  const Sensor sensor = BuiltinSensor("thesis");
  std::map<std::string, std::string> keys;
  keys["image_width"] = "2590";
  keys["image_height"] = "1942";
  const Eigen::Matrix3d& k = sensor.camera().camera_matrix();
  keys["camera_matrix"] = MatrixText(3, 3, {k(0, 0), 0, k(0, 2), 0, k(1, 1), k(1, 2), 0, 0, 1});
  keys["distortion_coefficients"] = MatrixText(1, 5, {0, 0, 0, 0, 0});
  std::vector<double> planes;
  for (const Plane& p : sensor.laser_planes()) {
    for (int c = 0; c < 4; ++c) planes.push_back(p.Coefficients()[c]);
  }
  keys["laser_planes"] = MatrixText(5, 4, planes);
  std::vector<double> pose;
  for (int r = 0; r < 4; ++r)
    for (int c = 0; c < 4; ++c) pose.push_back(sensor.camera_from_laser().matrix()(r, c));
  keys["camera_from_laser"] = MatrixText(4, 4, pose);
  keys["working_range_mm"] = "[ 172.0, 268.0 ]";
  return keys;
}

std::vector<double> PlaneValues() {
  std::vector<double> planes;
  const Sensor sensor = BuiltinSensor("thesis");
  for (const Plane& p : sensor.laser_planes()) {
    for (int c = 0; c < 4; ++c) planes.push_back(p.Coefficients()[c]);
  }
  return planes;
}

std::string WriteYaml(const std::string& name, const std::map<std::string, std::string>& keys) {
  const std::string path = TempPath(name);
  std::ofstream out(path);
  out << "%YAML:1.0\n---\n";
  for (const auto& [key, value] : keys) out << key << ": " << value << "\n";
  return path;
}

std::string LoadError(const std::string& path) {
  try {
    LoadSensor(path);
  } catch (const Error& e) {
    return e.what();
  }
  return "(loaded without error)";
}

TEST(SensorFile, RoundTripIsExact) {
  SensorParts parts = BuiltinSensor("thesis").parts();
  Eigen::Matrix3d k = parts.camera.camera_matrix();
  parts.camera = PinholeCamera(2590, 1942, k, {-0.0812345678901234, 0.1234567890123, 1.1e-4, -2.3e-4, 0.0101});
  parts.fan_angle_deg = 24.25;
  const Sensor sensor = Sensor::FromParts(parts);
  for (const std::string name : {"round_trip.yaml", "round_trip.json"}) {
    const std::string path = TempPath(name);
    SaveSensor(sensor, path);
    const Sensor loaded = LoadSensor(path);
    EXPECT_LT((loaded.camera().camera_matrix() - sensor.camera().camera_matrix()).cwiseAbs().maxCoeff(), 1e-12);
    ASSERT_EQ(loaded.camera().distortion().size(), 5u);
    for (int i = 0; i < 5; ++i) EXPECT_NEAR(loaded.camera().distortion()[i], sensor.camera().distortion()[i], 1e-12);
    ASSERT_EQ(loaded.plane_count(), sensor.plane_count());
    for (int i = 0; i < sensor.plane_count(); ++i) {
      EXPECT_LT((loaded.laser_planes()[i].Coefficients() - sensor.laser_planes()[i].Coefficients()).cwiseAbs().maxCoeff(),
                1e-12);
    }
    EXPECT_LT((loaded.camera_from_laser().matrix() - sensor.camera_from_laser().matrix()).cwiseAbs().maxCoeff(), 1e-12);
    EXPECT_DOUBLE_EQ(loaded.working_range()->min_mm, 172.0);
    EXPECT_DOUBLE_EQ(*loaded.pixel_pitch_um(), 2.2);
    EXPECT_DOUBLE_EQ(*loaded.fan_angle_deg(), 24.25);
  }
}

// JSON or YAML is told by the content: a JSON file named .yaml, and a YAML
// file named .json, read as what they hold.
TEST(SensorFile, JsonInAYamlFileAndYamlInAJsonFileReadTheSame) {
  const Sensor sensor = BuiltinSensor("thesis");
  const std::string json_path = TempPath("written.json"), yaml_path = TempPath("written.yaml");
  SaveSensor(sensor, json_path);
  SaveSensor(sensor, yaml_path);
  const std::string json_as_yaml = TempPath("json_inside.yaml"), yaml_as_json = TempPath("yaml_inside.json");
  fs::copy_file(json_path, json_as_yaml, fs::copy_options::overwrite_existing);
  fs::copy_file(yaml_path, yaml_as_json, fs::copy_options::overwrite_existing);
  for (const std::string& path : {json_as_yaml, yaml_as_json}) {
    const Sensor loaded = LoadSensor(path);
    EXPECT_LT((loaded.camera().camera_matrix() - sensor.camera().camera_matrix()).cwiseAbs().maxCoeff(), 1e-12) << path;
    ASSERT_EQ(loaded.plane_count(), sensor.plane_count()) << path;
    EXPECT_LT((loaded.laser_planes()[2].Coefficients() - sensor.laser_planes()[2].Coefficients()).cwiseAbs().maxCoeff(), 1e-12) << path;
  }
}

TEST(SensorFile, OpenCvCalibrationFileLoadsAsTheCamera) {
  // Written by OpenCV's calibration sample: 5×1 distortion, extra keys.
  const std::string path = std::string(MONOSL_OPENCV_SAMPLES) + "/left_intrinsics.yml";
  ASSERT_TRUE(fs::exists(path)) << "opencv-doc is not installed";
  const PinholeCamera camera = LoadCamera(path);  // every key of OpenCV's sample is one the format knows
  EXPECT_EQ(camera.width(), 640);
  EXPECT_EQ(camera.height(), 480);
  EXPECT_NEAR(camera.fx(), 535.91573396163199, 1e-9);
  EXPECT_NEAR(camera.cy(), 235.57082909788173, 1e-9);
  ASSERT_EQ(camera.distortion().size(), 5u);
  EXPECT_NEAR(camera.distortion()[0], -0.26637260909660682, 1e-12);
  EXPECT_NEAR(camera.distortion()[4], 0.23839153080878486, 1e-12);

  // The same file with laser planes appended is a sensor file.
  std::ifstream in(path);
  std::stringstream text;
  text << in.rdbuf();
  const std::string sensor_path = TempPath("opencv_plus_planes.yml");
  std::ofstream out(sensor_path);
  out << text.str() << "laser_planes: "
      << MatrixText(1, 4, {0.0, 0.98058067569092, -0.19611613513818, 58.8348405414}) << "\n";
  out.close();
  const Sensor sensor = LoadSensor(sensor_path);
  EXPECT_EQ(sensor.plane_count(), 1);
  EXPECT_NEAR(sensor.camera().fx(), 535.91573396163199, 1e-9);
}

TEST(SensorFile, PlainListsAreAccepted) {
  auto keys = ValidKeys();
  keys["working_range_mm"] = "[ 180, 260 ]";
  keys["distortion_coefficients"] = "[ 0.01, 0, 0, 0 ]";
  const Sensor sensor = LoadSensor(WriteYaml("lists.yaml", keys));
  EXPECT_DOUBLE_EQ(sensor.working_range()->min_mm, 180.0);
  EXPECT_EQ(sensor.camera().distortion().size(), 4u);
}

struct MalformedCase {
  std::string name;
  std::function<void(std::map<std::string, std::string>&)> edit;
  std::string expected;  // a part of the message
};

TEST(SensorFile, MalformedFilesAreRejectedWithTheKeyAndTheProblem) {
  const std::vector<double> planes = PlaneValues();
  auto scaled_row = [&](double factor) {
    std::vector<double> p = planes;
    for (int c = 0; c < 4; ++c) p[4 + c] *= factor;
    return MatrixText(5, 4, p);
  };
  const std::vector<MalformedCase> cases = {
      {"missing_width", [](auto& k) { k.erase("image_width"); }, "missing key image_width"},
      {"zero_width", [](auto& k) { k["image_width"] = "0"; }, "image_width must be positive, got 0"},
      {"text_height", [](auto& k) { k["image_height"] = "tall"; }, "image_height must be an integer 1…1000000, got the text 'tall'"},
      {"huge_width", [](auto& k) { k["image_width"] = "1e20"; }, "image_width must be an integer 1…1000000"},
      {"missing_matrix", [](auto& k) { k.erase("camera_matrix"); }, "missing key camera_matrix"},
      {"matrix_3x4", [](auto& k) { k["camera_matrix"] = MatrixText(3, 4, {1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0}); },
       "camera_matrix must be 3×3, got 3×4"},
      {"matrix_nan", [](auto& k) { k["camera_matrix"] = WithSentinel(MatrixText(3, 3, {kSentinel, 0, 640, 0, 1000, 480, 0, 0, 1}), ".Nan"); },
       "camera_matrix has a non-finite value at row 0, column 0"},
      {"negative_focal", [](auto& k) { k["camera_matrix"] = MatrixText(3, 3, {-7272, 0, 1294, 0, 7272, 970, 0, 0, 1}); },
       "camera_matrix focal lengths fx, fy must be positive"},
      {"bad_bottom_row", [](auto& k) { k["camera_matrix"] = MatrixText(3, 3, {7272, 0, 1294, 0, 7272, 970, 0, 0, 2}); },
       "camera_matrix must have the form"},
      {"three_coefficients", [](auto& k) { k["distortion_coefficients"] = MatrixText(1, 3, {0.1, 0.01, 0.0}); },
       "distortion_coefficients must have 4, 5, 8 or 12 values"},
      {"coefficient_grid", [](auto& k) { k["distortion_coefficients"] = MatrixText(2, 3, {0, 0, 0, 0, 0, 0}); },
       "distortion_coefficients must be a 1×N or N×1 list, got 2×3"},
      {"missing_planes", [](auto& k) { k.erase("laser_planes"); }, "missing key laser_planes"},
      {"planes_3_columns", [](auto& k) { k["laser_planes"] = MatrixText(2, 3, {0, 1, 0, 0, 1, 0}); },
       "laser_planes must be N×4, got 2×3"},
      {"planes_infinite", [&](auto& k) {
         std::vector<double> p = planes;
         p[3] = kSentinel;
         k["laser_planes"] = WithSentinel(MatrixText(5, 4, p), ".Inf");
       },
       "laser_planes has a non-finite value"},
      {"non_unit_normal", [&](auto& k) { k["laser_planes"] = scaled_row(2.0); },
       "laser_planes row 1: normal (a, b, c) must be a unit vector, its length is 2.000000"},
      {"zero_normal", [&](auto& k) { k["laser_planes"] = scaled_row(0.0); }, "laser_planes row 1 has a zero normal"},
      {"pose_3x3", [](auto& k) { k["camera_from_laser"] = MatrixText(3, 3, {1, 0, 0, 0, 1, 0, 0, 0, 1}); },
       "camera_from_laser must be 4×4, got 3×3"},
      {"pose_not_rigid", [](auto& k) { k["camera_from_laser"] = MatrixText(4, 4, {2, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1}); },
       "camera_from_laser rotation part is not a rotation"},
      {"pose_bottom_row", [](auto& k) { k["camera_from_laser"] = MatrixText(4, 4, {1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 1, 1}); },
       "camera_from_laser last row must be [0, 0, 0, 1]"},
      {"planes_off_axis", [](auto& k) { k["camera_from_laser"] = MatrixText(4, 4, {1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1}); },
       "does not contain the laser X axis of camera_from_laser"},
      {"planes_no_common_axis", [&](auto& k) {
         std::vector<double> p = planes;
         p[4 * 4 + 3] += 3.0;
         k["laser_planes"] = MatrixText(5, 4, p);
         k.erase("camera_from_laser");
       }, "laser_planes do not share one axis"},
      {"planes_out_of_order", [&](auto& k) {
         std::vector<double> p = planes;
         for (int c = 0; c < 4; ++c) std::swap(p[c], p[4 + c]);
         k["laser_planes"] = MatrixText(5, 4, p);
       }, "row 1 lies above row 0"},
      {"range_reversed", [](auto& k) { k["working_range_mm"] = "[ 268.0, 172.0 ]"; },
       "working_range_mm must be [min, max] with 0 < min < max"},
      {"range_three_values", [](auto& k) { k["working_range_mm"] = "[ 1, 2, 3 ]"; },
       "working_range_mm has 3 values, must be 1×2"},
      // A misspelt key is an error, at the top and inside a matrix: its value would otherwise be silently left out.
      {"unknown_key", [](auto& k) { k["lazer_planes"] = "1"; },
       "unknown_key.yaml: unknown key 'lazer_planes' (see docs/formats.md)"},
      {"unknown_matrix_key", [](auto& k) { k["camera_matrix"] = "!!opencv-matrix\n   rows: 3\n   cols: 3\n   dt: d\n   dat: [ 1 ]"; },
       "unknown_matrix_key.yaml: camera_matrix: unknown key 'dat'"},
      {"negative_pitch", [](auto& k) { k["pixel_pitch_um"] = "-2.2"; }, "pixel_pitch_um must be a positive number"},
      {"matrix_as_text", [](auto& k) { k["camera_matrix"] = "identity"; }, "camera_matrix must be a matrix, got the text"},
  };
  ASSERT_GE(cases.size(), 15u);
  for (const MalformedCase& c : cases) {
    auto keys = ValidKeys();
    c.edit(keys);
    const std::string message = LoadError(WriteYaml(c.name + ".yaml", keys));
    EXPECT_NE(message.find(c.expected), std::string::npos) << c.name << ": got \"" << message << "\"";
    EXPECT_EQ(message.rfind(c.name + ".yaml: ", 0), 0u) << c.name << ": message must start with the file name: " << message;
  }
}

TEST(SensorFile, UnreadableFilesAreRejected) {
  EXPECT_NE(LoadError("/nonexistent/sensor.yaml").find("does not exist"), std::string::npos);
  const std::string empty = TempPath("empty.yaml");
  std::ofstream(empty).close();
  EXPECT_NE(LoadError(empty).find("empty.yaml: "), std::string::npos);
  const std::string garbage = TempPath("garbage.yaml");
  std::ofstream(garbage) << "%YAML:1.0\n---\ncamera_matrix: [1, 2\nimage_width: {{{\n";
  EXPECT_NE(LoadError(garbage).find("not a valid OpenCV YAML or JSON file"), std::string::npos) << LoadError(garbage);
}

// Inputs the fuzzer found (fuzz/): a key OpenCV's parser fails on with a
// std::length_error, and a matrix shape it would allocate 48 GB for.
TEST(SensorFile, ParserFailuresAndHugeMatrixShapesAreErrorsNotCrashes) {
  const std::string thesis = TempPath("fuzz_thesis.yaml");
  SaveSensor(BuiltinSensor("thesis"), thesis);
  std::ifstream in(thesis);
  const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  auto variant = [&](const std::string& name, const std::string& from, const std::string& to) {
    std::string changed = text;
    const size_t at = changed.find(from);
    EXPECT_NE(at, std::string::npos) << from;
    changed.replace(at, from.size(), to);
    const std::string path = TempPath(name);
    std::ofstream(path) << changed;
    return LoadError(path);
  };
  EXPECT_NE(variant("fuzz_key.yaml", "   dt: d", "   :td d").find("not a valid OpenCV YAML or JSON file"), std::string::npos);
  EXPECT_NE(variant("fuzz_shape.yaml", "   cols: 3", "   cols: 300000000").find("camera_matrix must be an !!opencv-matrix with rows and cols (1…1000)"),
            std::string::npos);
}

// 86 bytes on which OpenCV's own YAML parser never returns (found by the fuzzer).
TEST(SensorFile, TextOpenCvsParserSpinsOnIsRefusedWithoutReachingIt) {
  const std::string path = TempPath("fuzz_spin.yaml");
  std::ofstream(path, std::ios::binary) << "%YAML:1.0\n" "---%YAML:1.0\n" "--m-\n" "iage_widimage_widthmatrix\n" "0 \xe0" "rows: 8\n" "   cols: 3\xea" "-a: [ 7.2\n";
  EXPECT_NE(LoadError(path).find("fuzz_spin.yaml: not a valid OpenCV YAML or JSON file (illegal map value at line 5)"), std::string::npos)
      << LoadError(path);
}

TEST(SensorFile, NearlyUnitNormalsAreNormalisedWithAWarning) {
  std::vector<double> planes = PlaneValues();
  for (int c = 0; c < 4; ++c) planes[8 + c] *= 1.0004;
  auto keys = ValidKeys();
  keys["laser_planes"] = MatrixText(5, 4, planes);
  std::vector<std::string> warnings;
  const Sensor sensor = LoadSensor(WriteYaml("near_unit.yaml", keys), &warnings);
  EXPECT_NEAR(sensor.laser_planes()[2].normal.norm(), 1.0, 1e-15);
  ASSERT_EQ(warnings.size(), 1u);
  EXPECT_NE(warnings[0].find("laser_planes row 2: normal length 1.000400000 normalised to 1"), std::string::npos)
      << warnings[0];
}

}  // namespace
}  // namespace monosl
