#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <opencv2/core.hpp>
#include <vector>

namespace monosl::sim {

// A flat picture: shapes painted in order over a textured background, for
// 2D tests (circle detection, tracking) whose truth is a shape in the image
// rather than a 3D scene. Colours are BGR in 0…1.
struct FlatShape {
  enum class Kind { kEllipse, kRectangle };
  Kind kind = Kind::kEllipse;
  Eigen::Vector2d centre{0, 0};     // pixels, OpenCV convention (pixel centres at integers)
  Eigen::Vector2d half_size{1, 1};  // ellipse: semi-axes; rectangle: half width and height
  double angle_deg = 0.0;           // rotation of the first axis from image x, towards y
  Eigen::Vector3d colour{1, 1, 1};
  double shading = 0.0;             // 0…1: darker towards the rim, like a lit ball
  Eigen::Vector2d motion{0, 0};     // how far it moves while the shutter is open (px): motion blur, centred on `centre`
};

struct FlatPicture {
  int width = 640, height = 480;
  Eigen::Vector3d background{0.5, 0.5, 0.5};
  double texture_contrast = 0.1;  // low-frequency mottling of the background, 0…1
  double texture_cell_px = 24.0;
  uint64_t texture_seed = 1;
  std::vector<FlatShape> shapes;
  double illumination = 1.0;            // scales all light
  Eigen::Vector3d tint{1.0, 1.0, 1.0};  // colour of the light (per channel)
};

struct FlatCamera {
  int supersampling = 4;      // n×n samples per pixel for the shapes' coverage
  double blur_sigma_px = 0.7;
  double noise_sigma = 2.0;   // Gaussian noise, grey levels of 255
  int jpeg_quality = 0;       // 1…100: the frame goes through JPEG compression at this quality; 0 = none
};

// An 8-bit BGR image of the picture; the same seed gives the same bytes.
cv::Mat RenderFlat(const FlatPicture& picture, const FlatCamera& camera, uint64_t seed);

// True if `point` lies inside the shape.
bool Inside(const FlatShape& shape, const Eigen::Vector2d& point);

// Share of an ellipse's rim that is in the image and not covered by the
// shapes painted after it (index `index` in `picture.shapes`).
double VisibleRimFraction(const FlatPicture& picture, size_t index);

}  // namespace monosl::sim
