#pragma once

#include <Eigen/Geometry>
#include <string>
#include <vector>

namespace monosl::surface {

struct FramePose {
  std::string image;  // the image file the pose belongs to (as written in the CSV)
  Eigen::Isometry3d world_from_laser = Eigen::Isometry3d::Identity();
};

// Reads sensor poses from a CSV with a header (docs/formats.md "Poses"):
// image,tx,ty,tz followed by qw,qx,qy,qz (a unit quaternion) or
// rx,ry,rz (a rotation vector in degrees); millimetres; the pose of the laser
// frame in the common frame. Throws monosl::Error naming the line.
std::vector<FramePose> ReadPoses(const std::string& path);

}  // namespace monosl::surface
