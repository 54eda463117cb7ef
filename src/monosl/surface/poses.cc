#include "monosl/surface/poses.h"

#include <cmath>
#include <fstream>
#include <sstream>

#include "monosl/core/error.h"
#include "monosl/core/file_checks.h"
#include "monosl/core/number_parsing.h"
#include "monosl/core/units.h"

namespace monosl::surface {
namespace {

std::vector<std::string> Split(const std::string& line) {
  std::vector<std::string> out;
  std::stringstream s(line);
  std::string item;
  while (std::getline(s, item, ',')) {
    const auto a = item.find_first_not_of(" \t\r"), b = item.find_last_not_of(" \t\r");
    out.push_back(a == std::string::npos ? "" : item.substr(a, b - a + 1));
  }
  return out;
}

}  // namespace

std::vector<FramePose> ReadPoses(const std::string& path) {
  RequireInputFile(path, "poses file", kMaxStructuredBytes);
  std::ifstream in(path);
  if (!in) throw Error(path + ": cannot read the poses file");
  std::string line;
  if (!std::getline(in, line)) throw Error(path + ": the poses file is empty");
  const std::vector<std::string> header = Split(line);
  const bool quaternion = header == std::vector<std::string>{"image", "tx", "ty", "tz", "qw", "qx", "qy", "qz"};
  const bool vector = header == std::vector<std::string>{"image", "tx", "ty", "tz", "rx", "ry", "rz"};
  if (!quaternion && !vector) {
    throw Error(path + ": the header must be image,tx,ty,tz,qw,qx,qy,qz or image,tx,ty,tz,rx,ry,rz (docs/formats.md)");
  }
  std::vector<FramePose> poses;
  for (int number = 2; std::getline(in, line); ++number) {
    if (line.find_first_not_of(" \t\r") == std::string::npos) continue;
    const std::vector<std::string> fields = Split(line);
    const std::string where = path + " line " + std::to_string(number);
    if (fields.size() != header.size()) {
      throw Error(where + ": expected " + std::to_string(header.size()) + " values, got " + std::to_string(fields.size()));
    }
    std::vector<double> v;
    for (size_t i = 1; i < fields.size(); ++i) v.push_back(ParseNumber(fields[i], where + ", " + header[i]));
    // Beyond a kilometre, or a turn of more than a whole revolution, is a typing error, and
    // would lose the precision of the points it moves.
    for (size_t i = 0; i < 3; ++i) {
      if (!(std::abs(v[i]) <= 1e6)) throw Error(where + ": " + header[i + 1] + " must be within ±1000000 mm, got " + fields[i + 1]);
    }
    if (vector && !(Eigen::Vector3d(v[3], v[4], v[5]).norm() <= 360.0)) {
      throw Error(where + ": the rotation vector (rx, ry, rz) is a turn of more than 360°; give the angle of the turn, 0…360°");
    }
    FramePose pose;
    pose.image = fields[0];
    pose.world_from_laser.translation() = Eigen::Vector3d(v[0], v[1], v[2]);
    if (quaternion) {
      const Eigen::Quaterniond q(v[3], v[4], v[5], v[6]);
      if (std::abs(q.norm() - 1.0) > 1e-3) throw Error(where + ": the quaternion is not a unit quaternion (norm " + std::to_string(q.norm()) + ")");
      pose.world_from_laser.linear() = q.normalized().toRotationMatrix();
    } else {
      const Eigen::Vector3d r = Eigen::Vector3d(v[3], v[4], v[5]) * kRadPerDeg;
      pose.world_from_laser.linear() = r.norm() > 0 ? Eigen::AngleAxisd(r.norm(), r.normalized()).toRotationMatrix()
                                                    : Eigen::Matrix3d::Identity();
    }
    poses.push_back(pose);
  }
  if (poses.empty()) throw Error(path + ": no poses after the header");
  return poses;
}

}  // namespace monosl::surface
