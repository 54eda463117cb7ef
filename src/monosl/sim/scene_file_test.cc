#include "monosl/sim/scene_file.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "monosl/core/error.h"

namespace monosl::sim {
namespace {

std::string Write(const std::string& name, const std::string& text) {
  const auto path = std::filesystem::temp_directory_path() / ("monosl_scene_" + std::to_string(::getpid()) + "_" + name);
  std::ofstream(path) << text;
  return path.string();
}

TEST(SceneFile, ReadsEveryPrimitiveKindFromYaml) {
  const std::string path = Write("all.yaml", R"(
frame: laser
ambient: 0.2
primitives:
  - type: rectangle
    name: floor
    size: [200, 150]
    pose: {translation: [0, 0, 240], rotation_deg: [180, 0, 0]}
    material: {albedo: [0.7, 0.6, 0.5], texture: {type: checker, square: 5, albedo2: 0.1}}
  - {type: box, size: [10, 10, 5], pose: {translation: [0, 0, 230]}}
  - {type: cylinder, radius: 2, length: 40, angles_deg: [-90, 0], material: {albedo: 0.3, specular: 0.5}}
  - {type: sphere, centre: [5, 5, 200], radius: 3}
  - type: heightfield
    cell: 2
    heights: [[0, 1, 0], [1, 2, 1]]
stray_spots: [{pixel: [100, 50], radius: 8, intensity: 0.7}]
truth: {answer: 42}
)");
  nlohmann::json truth;
  const Scene scene = LoadSceneFile(path, &truth);
  ASSERT_EQ(scene.primitives.size(), 5u);
  EXPECT_EQ(scene.primitives[0].name, "floor");
  EXPECT_EQ(scene.primitives[0].material.texture.kind, Texture::Kind::kChecker);
  EXPECT_NEAR(scene.primitives[0].world_from_local.translation().z(), 240.0, 1e-12);
  EXPECT_NEAR(scene.primitives[0].world_from_local.linear()(2, 2), -1.0, 1e-12);
  EXPECT_EQ(scene.primitives[2].kind, Primitive::Kind::kCylinder);
  EXPECT_NEAR(scene.primitives[2].angle_from, -M_PI / 2, 1e-12);
  EXPECT_EQ(scene.primitives[4].heights.rows, 2);
  EXPECT_DOUBLE_EQ(scene.ambient, 0.2);
  ASSERT_EQ(scene.stray_spots.size(), 1u);
  EXPECT_EQ(truth["answer"], 42);
}

TEST(SceneFile, ReadsJson) {
  const Scene scene = LoadSceneFile(Write("s.json", R"({"frame": "camera", "primitives": [{"type": "sphere", "radius": 4}]})"));
  EXPECT_EQ(scene.frame, Scene::Frame::kCamera);
  ASSERT_EQ(scene.primitives.size(), 1u);
}

TEST(SceneFile, ErrorsNameTheEntry) {
  auto message = [](const std::string& name, const std::string& text) {
    try {
      LoadSceneFile(Write(name, text));
    } catch (const Error& e) {
      return std::string(e.what());
    }
    return std::string("(no error)");
  };
  EXPECT_NE(message("a.yaml", "primitives: [{type: cone}]").find("primitives[0].type must be rectangle"), std::string::npos);
  EXPECT_NE(message("b.yaml", "primitives: [{type: box, size: [1, 2]}]").find("primitives[0].size must be a list of 3 numbers"),
            std::string::npos);
  EXPECT_NE(message("c.yaml", "frame: world\nprimitives: [{type: sphere, radius: 1}]").find("frame must be laser or camera"),
            std::string::npos);
  EXPECT_NE(message("d.yaml", "primitives: []").find("primitives must be a non-empty list"), std::string::npos);
  EXPECT_NE(message("e.yaml", "primitives: [{type: sphere, radius: -1}]").find("radius must be positive"), std::string::npos);
  EXPECT_NE(message("f.yaml", "primitives: [{type: rectangle, size: [1, 1], material: {albedo: 2}}]").find("albedo must lie in 0…1"),
            std::string::npos);
  EXPECT_NE(message("g.json", "{ not json").find("not valid JSON"), std::string::npos);
  EXPECT_NE(message("h.yaml", "primitives: [{type: box\n  - x").find("not valid YAML"), std::string::npos);
}

// A misspelt key is an error naming the file and where the key is, at every depth.
TEST(SceneFile, UnknownKeysAreErrorsNamingTheFileAndThePath) {
  auto message = [](const std::string& name, const std::string& text) {
    const std::string path = Write(name, text);
    try {
      LoadSceneFile(path);
    } catch (const Error& e) {
      // The file's name as Write made it, shortened to `name`.
      const std::string file = std::filesystem::path(path).filename().string();
      std::string m = e.what();
      return m.rfind(file, 0) == 0 ? name + m.substr(file.size()) : m;
    }
    return std::string("(no error)");
  };
  EXPECT_EQ(message("top.yaml", "primitives: [{type: sphere, radius: 1}]\nambiant: 0.2\n"),
            "top.yaml: unknown key 'ambiant' (see docs/formats.md)");
  EXPECT_EQ(message("nested.yaml", "primitives:\n  - {type: sphere, radius: 1}\n  - {type: box, size: [1, 1, 1], colr: red}\n"),
            "nested.yaml: primitives[1]: unknown key 'colr' (see docs/formats.md)");
  EXPECT_EQ(message("deep.json", R"({"primitives": [{"type": "sphere", "radius": 1, "material": {"albdo": 0.5}}]})"),
            "deep.json: primitives[0].material: unknown key 'albdo' (see docs/formats.md)");
  // A key of another kind of primitive or texture is not one of this one's.
  EXPECT_EQ(message("kind.yaml", "primitives: [{type: box, size: [1, 1, 1], radius: 2}]"),
            "kind.yaml: primitives[0]: unknown key 'radius' (see docs/formats.md)");
  EXPECT_EQ(message("texture.yaml", "primitives: [{type: sphere, radius: 1, material: {texture: {type: noise, square: 2}}}]"),
            "texture.yaml: primitives[0].material.texture: unknown key 'square' (see docs/formats.md)");
  EXPECT_EQ(message("spot.yaml", "primitives: [{type: sphere, radius: 1}]\nstray_spots: [{pixel: [1, 2], size: 3}]"),
            "spot.yaml: stray_spots[0]: unknown key 'size' (see docs/formats.md)");
}

// JSON or YAML is told by the content: a file's name does not change how it reads.
TEST(SceneFile, JsonAndYamlReadTheSameWhateverTheFilesName) {
  const std::string json_text = R"({"frame": "camera", "ambient": 0.3, "primitives": [{"type": "box", "size": [1, 2, 3]}]})";
  const std::string yaml_text = "frame: camera\nambient: 0.3\nprimitives:\n  - {type: box, size: [1, 2, 3]}\n";
  for (const auto& [name, text] : {std::pair{"json_in.yaml", json_text}, {"yaml_in.json", yaml_text}, {"plain.json", json_text}}) {
    const Scene scene = LoadSceneFile(Write(name, text));
    EXPECT_EQ(scene.frame, Scene::Frame::kCamera) << name;
    EXPECT_DOUBLE_EQ(scene.ambient, 0.3) << name;
    ASSERT_EQ(scene.primitives.size(), 1u) << name;
    EXPECT_EQ(scene.primitives[0].kind, Primitive::Kind::kBox) << name;
    EXPECT_DOUBLE_EQ(scene.primitives[0].size.z(), 3.0) << name;
  }
}

}  // namespace
}  // namespace monosl::sim
