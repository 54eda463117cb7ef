#include "monosl/sim/clear_coat.h"

#include <gtest/gtest.h>

#include "monosl/core/error.h"
#include "monosl/sim/builtin_scenes.h"
#include "monosl/sim/renderer.h"
#include "monosl/testing/test_sensors.h"

namespace monosl::sim {
namespace {

TEST(ClearCoat, SchlickReflectanceRisesFromF0AtNormalIncidenceToOneAtGrazing) {
  EXPECT_DOUBLE_EQ(SchlickReflectance(0.05, 1.0), 0.05);
  EXPECT_DOUBLE_EQ(SchlickReflectance(0.05, 0.0), 1.0);
  EXPECT_NEAR(SchlickReflectance(0.04, 0.5), 0.04 + 0.96 / 32.0, 1e-15);
  double last = 0.0;
  for (double c = 1.0; c >= 0.0; c -= 0.05) {
    EXPECT_GE(SchlickReflectance(0.06, c), last);
    last = SchlickReflectance(0.06, c);
  }
}

// The pixel of a point given in the laser frame.
Eigen::Vector2d PixelOf(const Sensor& sensor, const Eigen::Vector3d& laser_point) {
  return sensor.camera().Project(sensor.camera_from_laser() * laser_point);
}

// A lamp mirrored in the coat: a saturated band along the joint where the
// mirror geometry puts it, the same in the laser-on and the laser-off image;
// nothing where the paint has no coat.
TEST(ClearCoat, MirroredRoomLightIsABandInBothExposures) {
  const Sensor sensor = testing::SmallTestSensor();
  auto render = [&](const std::string& coat) {
    const SimulationCase c = BuildBuiltinScene("gapflush", sensor, {{"albedo", "0.1"}, {"coat", coat}, {"room_lights", "1"}, {"room_light_width", "3"}});
    RenderOptions options = RenderOptions::Ideal();
    options.camera.bits = 8;
    return Renderer(sensor, c.views[0].scene, options).Render(1, true);
  };
  const RenderedFrame glossy = render("0.05"), matte = render("0");
  // The first lamp is mirrored 7 mm from the reference panel's edge, on its top (specimen w = 0).
  const SimulationCase c = BuildBuiltinScene("gapflush", sensor, {});
  Eigen::Isometry3d laser_from_specimen = Eigen::Isometry3d::Identity();
  for (int r = 0; r < 4; ++r)
    for (int k = 0; k < 4; ++k) laser_from_specimen.matrix()(r, k) = c.truth["laser_from_specimen"][r][k];
  int bright = 0, checked = 0;
  for (double v = -20.0; v <= 20.0; v += 2.0) {
    const Eigen::Vector2d band = PixelOf(sensor, laser_from_specimen * Eigen::Vector3d(-7.0, v, 0.0));
    const Eigen::Vector2d beside = PixelOf(sensor, laser_from_specimen * Eigen::Vector3d(-15.0, v, 0.0));
    const int x = static_cast<int>(std::round(band.x())), y = static_cast<int>(std::round(band.y()));
    const int bx = static_cast<int>(std::round(beside.x())), by = static_cast<int>(std::round(beside.y()));
    if (x < 0 || y < 0 || x >= glossy.image.cols || y >= glossy.image.rows || bx < 0 || by < 0 || bx >= glossy.image.cols ||
        by >= glossy.image.rows) {
      continue;
    }
    ++checked;
    EXPECT_EQ(glossy.laser_off.at<uint8_t>(y, x), 255) << "band at (" << x << ", " << y << ")";
    EXPECT_EQ(glossy.image.at<uint8_t>(y, x), 255);
    EXPECT_LT(glossy.laser_off.at<uint8_t>(by, bx), 60) << "beside the band at (" << bx << ", " << by << ")";
    EXPECT_LT(matte.laser_off.at<uint8_t>(y, x), 60);
    bright += glossy.laser_off.at<uint8_t>(y, x) == 255;
  }
  EXPECT_GE(checked, 10);
  EXPECT_EQ(bright, checked);
}

// One mirror bounce: a coated floor mirrors the laser's sheets onto a matte
// wall standing on it. Every lit point of the wall lies on a sheet or on a
// sheet mirrored in the floor's plane (z = h: (n_x, n_y, n_z, d) →
// (n_x, n_y, −n_z, d + 2h·n_z)), and the mirrored lines appear only when the
// floor has a coat.
TEST(ClearCoat, AMirrorBounceDrawsGhostLinesWhereTheMirroredSheetsLand) {
  const Sensor sensor = testing::SmallTestSensor();
  const double h = 230.0, wall_x = 25.0;
  const Eigen::Isometry3d laser_from_camera = sensor.camera_from_laser().inverse();
  std::vector<Plane> direct, mirrored;
  for (const Plane& sheet : sensor.laser_planes()) {
    const Plane s = sheet.TransformedBy(laser_from_camera);
    direct.push_back(s);
    mirrored.push_back(Plane{Eigen::Vector3d(s.normal.x(), s.normal.y(), -s.normal.z()), s.offset + 2.0 * h * s.normal.z()});
  }
  auto render = [&](double coat, Primitive* wall_out) {
    Scene scene;
    Material floor;
    floor.albedo = Eigen::Vector3d::Constant(0.05);
    floor.coat = coat;
    Eigen::Isometry3d at_h = Eigen::Isometry3d::Identity();
    at_h.translation() = Eigen::Vector3d(0, 0, h);
    scene.primitives.push_back(Primitive::Rectangle("floor", at_h, 300, 300, floor));
    Eigen::Isometry3d wall_pose = Eigen::Isometry3d::Identity();
    wall_pose.linear().col(0) = Eigen::Vector3d(0, 0, 1);
    wall_pose.linear().col(1) = Eigen::Vector3d(0, 1, 0);
    wall_pose.linear().col(2) = Eigen::Vector3d(-1, 0, 0);  // facing the laser
    wall_pose.translation() = Eigen::Vector3d(wall_x, 0, h - 20.0);
    Material paint;
    paint.albedo = Eigen::Vector3d::Constant(0.8);
    scene.primitives.push_back(Primitive::Rectangle("wall", wall_pose, 40, 300, paint));
    *wall_out = scene.primitives.back();
    RenderOptions options = RenderOptions::Ideal();
    options.laser.sheet_sigma_mm = 0.2;
    const RenderedFrame frame = Renderer(sensor, scene, options).Render(1, true);
    cv::Mat light;
    cv::subtract(frame.image, frame.laser_off, light, cv::noArray(), CV_64F);
    return light;
  };
  auto nearest = [](const std::vector<Plane>& planes, const Eigen::Vector3d& p) {
    double best = 1e300;
    for (const Plane& plane : planes) best = std::min(best, std::abs(plane.SignedDistance(p)));
    return best;
  };
  for (double coat : {0.08, 0.0}) {
    Primitive wall;
    const cv::Mat light = render(coat, &wall);
    double peak = 0;
    cv::minMaxLoc(light, nullptr, &peak);
    ASSERT_GT(peak, 0.0);
    int on_direct = 0, on_mirrored = 0, elsewhere = 0;
    for (int y = 0; y < light.rows; ++y) {
      for (int x = 0; x < light.cols; ++x) {
        if (light.at<double>(y, x) < 0.002 * peak) continue;
        // Pixels wholly on the wall: their neighbours' rays hit it too.
        Hit hit;
        bool inside = true;
        for (const auto& [dx, dy] : {std::pair{0, 0}, std::pair{-1, 0}, std::pair{1, 0}, std::pair{0, -1}, std::pair{0, 1}}) {
          const Eigen::Vector2d n = sensor.camera().PixelToNormalised(Eigen::Vector2d(x + dx, y + dy));
          const Eigen::Vector3d direction = (laser_from_camera.linear() * Eigen::Vector3d(n.x(), n.y(), 1.0)).normalized();
          Hit h;
          inside = inside && Intersect(wall, laser_from_camera.translation(), direction, 1e-6, 1e9, &h);
          if (dx == 0 && dy == 0) hit = h;
        }
        if (!inside) continue;
        const double to_direct = nearest(direct, hit.point), to_mirrored = nearest(mirrored, hit.point);
        if (to_direct < 1.5) {
          ++on_direct;
        } else if (to_mirrored < 1.5) {
          ++on_mirrored;
        } else {
          ++elsewhere;
        }
      }
    }
    EXPECT_GT(on_direct, 20) << "coat " << coat << ", on mirrored sheets " << on_mirrored;
    EXPECT_EQ(elsewhere, 0) << "coat " << coat;
    if (coat > 0) {
      EXPECT_GT(on_mirrored, 20);
    } else {
      EXPECT_EQ(on_mirrored, 0);
    }
  }
}

TEST(ClearCoat, GapFlushSceneRefusesAnImpossibleCoat) {
  const Sensor sensor = testing::SmallTestSensor();
  EXPECT_THROW(BuildBuiltinScene("gapflush", sensor, {{"coat", "1.5"}}), Error);
  EXPECT_THROW(BuildBuiltinScene("gapflush", sensor, {{"coat_exponent", "0"}}), Error);
  EXPECT_THROW(BuildBuiltinScene("gapflush", sensor, {{"room_light_width", "0"}}), Error);
}

}  // namespace
}  // namespace monosl::sim
