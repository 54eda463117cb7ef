#include "monosl/sim/scene_file.h"

#include <cmath>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <set>

#include "monosl/core/error.h"
#include "monosl/core/file_checks.h"
#include "monosl/core/structured_text.h"
#include "monosl/core/number_parsing.h"
#include "monosl/core/units.h"

namespace monosl::sim {
namespace {

using nlohmann::json;

// One value of the file; `where` names the file and the value's path in it
// ("scene.yaml: primitives[2].material").
class Entry {
 public:
  Entry(const json& value, std::string where) : value_(value), where_(std::move(where)) {}
  // The file's root: its keys' paths start after "<file>: ".
  static Entry Root(const json& value, const std::string& file) { return Entry(value, file, true); }

  bool Has(const std::string& key) const { return value_.is_object() && value_.contains(key); }
  std::string Where(const std::string& key) const { return where_ + (root_ ? ": " : ".") + key; }
  Entry operator[](const std::string& key) const {
    if (!Has(key)) throw Error(where_ + ": missing '" + key + "'");
    return Entry(value_.at(key), Where(key));
  }
  double Number() const {
    if (!value_.is_number()) throw Error(where_ + " must be a number");
    const double v = value_.get<double>();
    if (!std::isfinite(v)) throw Error(where_ + " must be finite");
    return v;
  }
  double Number(const std::string& key, double fallback) const { return Has(key) ? (*this)[key].Number() : fallback; }
  std::string Text(const std::string& key, const std::string& fallback) const {
    if (!Has(key)) return fallback;
    const json& v = value_.at(key);
    if (!v.is_string()) throw Error(Where(key) + " must be text");
    return v.get<std::string>();
  }
  bool Flag(const std::string& key, bool fallback) const {
    if (!Has(key)) return fallback;
    const json& v = value_.at(key);
    if (!v.is_boolean()) throw Error(Where(key) + " must be true or false");
    return v.get<bool>();
  }
  std::vector<double> Numbers(size_t count) const {
    if (!value_.is_array() || value_.size() != count) {
      throw Error(where_ + " must be a list of " + std::to_string(count) + " numbers");
    }
    std::vector<double> out;
    for (size_t i = 0; i < count; ++i) out.push_back(Entry(value_[i], where_ + "[" + std::to_string(i) + "]").Number());
    return out;
  }
  Eigen::Vector3d Vector3() const {
    const auto v = Numbers(3);
    return {v[0], v[1], v[2]};
  }
  // An albedo: one number (grey) or three (RGB), each 0…1.
  Eigen::Vector3d Colour() const {
    Eigen::Vector3d c;
    if (value_.is_number()) {
      c = Eigen::Vector3d::Constant(Number());
    } else {
      c = Vector3();
    }
    if (c.minCoeff() < 0.0 || c.maxCoeff() > 1.0) throw Error(where_ + " must lie in 0…1");
    return c;
  }
  // Refuses an entry that is not a map of the keys `known`.
  void RequireMap(const std::set<std::string>& known) const {
    if (!value_.is_object()) throw Error(where_ + " must be a map of keys (" + Listed(known) + "), got " + value_.type_name());
    RequireKnownKeys(value_, where_, known, "see docs/formats.md");
  }
  const json& raw() const { return value_; }
  const std::string& where() const { return where_; }

 private:
  Entry(const json& value, std::string where, bool root) : value_(value), where_(std::move(where)), root_(root) {}
  static std::string Listed(const std::set<std::string>& keys) {
    std::string text;
    for (const std::string& k : keys) text += (text.empty() ? "" : ", ") + k;
    return text;
  }

  const json& value_;
  std::string where_;
  bool root_ = false;
};

Eigen::Isometry3d ReadPose(const Entry& e) {
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
  if (!e.Has("pose")) return pose;
  const Entry p = e["pose"];
  p.RequireMap({"matrix", "translation", "rotation_deg"});
  if (p.Has("matrix")) {
    const json& m = p["matrix"].raw();
    if (!m.is_array() || m.size() != 4) throw Error(p.Where("matrix") + " must be 4 rows of 4 numbers");
    for (int r = 0; r < 4; ++r) {
      const auto row = Entry(m[r], p.Where("matrix") + "[" + std::to_string(r) + "]").Numbers(4);
      for (int c = 0; c < 4; ++c) pose.matrix()(r, c) = row[c];
    }
    const Eigen::Matrix3d r = pose.linear();
    if ((r.transpose() * r - Eigen::Matrix3d::Identity()).norm() > 1e-6) throw Error(p.Where("matrix") + " is not a rigid transform");
    return pose;
  }
  if (p.Has("translation")) pose.translation() = p["translation"].Vector3();
  if (p.Has("rotation_deg")) {
    const Eigen::Vector3d a = p["rotation_deg"].Vector3() * kRadPerDeg;
    pose.linear() = (Eigen::AngleAxisd(a.z(), Eigen::Vector3d::UnitZ()) * Eigen::AngleAxisd(a.y(), Eigen::Vector3d::UnitY()) *
                     Eigen::AngleAxisd(a.x(), Eigen::Vector3d::UnitX()))
                        .toRotationMatrix();
  }
  return pose;
}

Material ReadMaterial(const Entry& e) {
  Material m;
  if (!e.Has("material")) return m;
  const Entry me = e["material"];
  me.RequireMap({"albedo", "specular", "shininess", "texture"});
  if (me.Has("albedo")) m.albedo = me["albedo"].Colour();
  m.specular = me.Number("specular", 0.0);
  m.shininess = me.Number("shininess", m.shininess);
  if (m.specular < 0 || m.shininess <= 0) throw Error(me.where() + ": specular must be ≥ 0 and shininess > 0");
  if (me.Has("texture")) {
    const Entry t = me["texture"];
    const std::string type = t.Text("type", "none");
    if (type != "none" && type != "checker" && type != "rectangle" && type != "noise") {
      throw Error(t.Where("type") + " must be none, checker, rectangle or noise, got '" + type + "'");
    }
    std::set<std::string> known = {"type", "albedo2"};
    if (type == "checker") known.insert({"square", "origin", "size"});
    if (type == "rectangle") known.insert({"origin", "size"});
    if (type == "noise") known.insert({"amplitude", "scale", "seed"});
    t.RequireMap(known);
    Texture& tx = m.texture;
    if (t.Has("albedo2")) tx.albedo2 = t["albedo2"].Colour();
    if (type == "none") {
      tx.kind = Texture::Kind::kNone;
    } else if (type == "checker") {
      tx.kind = Texture::Kind::kChecker;
      tx.square_mm = t.Number("square", 10.0);
      if (t.Has("origin")) tx.origin = Eigen::Vector2d(t["origin"].Numbers(2)[0], t["origin"].Numbers(2)[1]);
      tx.size = Eigen::Vector2d(0, 0);
      if (t.Has("size")) tx.size = Eigen::Vector2d(t["size"].Numbers(2)[0], t["size"].Numbers(2)[1]);
      if (!(tx.square_mm > 0)) throw Error(t.Where("square") + " must be positive");
    } else if (type == "rectangle") {
      tx.kind = Texture::Kind::kRectangle;
      tx.origin = Eigen::Vector2d(t["origin"].Numbers(2)[0], t["origin"].Numbers(2)[1]);
      tx.size = Eigen::Vector2d(t["size"].Numbers(2)[0], t["size"].Numbers(2)[1]);
    } else if (type == "noise") {
      tx.kind = Texture::Kind::kNoise;
      tx.amplitude = t.Number("amplitude", 0.05);
      tx.scale_mm = t.Number("scale", 2.0);
      tx.seed = static_cast<uint64_t>(t.Number("seed", 1));
      if (!(tx.scale_mm > 0)) throw Error(t.Where("scale") + " must be positive");
    }
  }
  return m;
}

cv::Mat ReadHeights(const Entry& e) {
  const json& rows = e["heights"].raw();
  if (!rows.is_array() || rows.size() < 2) throw Error(e.Where("heights") + " must be a list of at least 2 rows");
  const size_t width = rows[0].is_array() ? rows[0].size() : 0;
  cv::Mat heights(static_cast<int>(rows.size()), static_cast<int>(width), CV_64F);
  for (size_t r = 0; r < rows.size(); ++r) {
    const auto row = Entry(rows[r], e.Where("heights") + "[" + std::to_string(r) + "]").Numbers(width);
    for (size_t c = 0; c < width; ++c) heights.at<double>(static_cast<int>(r), static_cast<int>(c)) = row[c];
  }
  return heights;
}

// The keys of each kind of primitive, beyond type, name, pose and material.
std::set<std::string> PrimitiveKeys(const std::string& type) {
  std::set<std::string> known = {"type", "name", "pose", "material"};
  if (type == "rectangle" || type == "box") known.insert("size");
  if (type == "cylinder") known.insert({"radius", "length", "angles_deg"});
  if (type == "sphere") known.insert({"centre", "radius"});
  if (type == "heightfield") known.insert({"heights", "cell"});
  return known;
}

Primitive ReadPrimitive(const Entry& e, int index) {
  if (!e.raw().is_object()) e.RequireMap(PrimitiveKeys(""));  // says what a primitive is
  const std::string type = e.Text("type", "");
  if (type != "rectangle" && type != "box" && type != "cylinder" && type != "sphere" && type != "heightfield") {
    throw Error(e.Where("type") + " must be rectangle, box, cylinder, sphere or heightfield, got '" + type + "'");
  }
  e.RequireMap(PrimitiveKeys(type));
  const std::string name = e.Text("name", type + "_" + std::to_string(index));
  const Eigen::Isometry3d pose = ReadPose(e);
  const Material material = ReadMaterial(e);
  auto positive = [&](const std::string& key) {
    const double v = e[key].Number();
    if (!(v > 0)) throw Error(e.Where(key) + " must be positive");
    return v;
  };
  if (type == "rectangle") {
    const auto size = e["size"].Numbers(2);
    if (!(size[0] > 0 && size[1] > 0)) throw Error(e.Where("size") + " must be positive");
    return Primitive::Rectangle(name, pose, size[0], size[1], material);
  }
  if (type == "box") {
    const Eigen::Vector3d size = e["size"].Vector3();
    if (size.minCoeff() <= 0) throw Error(e.Where("size") + " must be positive");
    return Primitive::Box(name, pose, size, material);
  }
  if (type == "cylinder") {
    double from = -180, to = 180;
    if (e.Has("angles_deg")) {
      const auto a = e["angles_deg"].Numbers(2);
      from = a[0];
      to = a[1];
      if (!(to > from)) throw Error(e.Where("angles_deg") + " must be [from, to] with to > from");
    }
    return Primitive::Cylinder(name, pose, positive("radius"), positive("length"), from * kRadPerDeg, to * kRadPerDeg, material);
  }
  if (type == "sphere") {
    const Eigen::Vector3d centre = e.Has("centre") ? e["centre"].Vector3() : pose.translation();
    return Primitive::Sphere(name, centre, positive("radius"), material);
  }
  return Primitive::HeightField(name, pose, ReadHeights(e), positive("cell"), material);
}
}  // namespace

Scene SceneFromJson(const json& description, const std::string& where) {
  const Entry root = Entry::Root(description, where);
  if (!description.is_object()) throw Error(where + ": a scene file must be a map of keys (see docs/formats.md)");
  RequireKnownKeys(description, where, {"frame", "ambient", "primitives", "stray_spots", "truth"}, "see docs/formats.md");
  Scene scene;
  const std::string frame = root.Text("frame", "laser");
  if (frame == "laser") {
    scene.frame = Scene::Frame::kLaser;
  } else if (frame == "camera") {
    scene.frame = Scene::Frame::kCamera;
  } else {
    throw Error(root.Where("frame") + " must be laser or camera, got '" + frame + "'");
  }
  scene.ambient = root.Number("ambient", scene.ambient);
  if (scene.ambient < 0) throw Error(root.Where("ambient") + " must be ≥ 0");
  const json& primitives = root["primitives"].raw();
  if (!primitives.is_array() || primitives.empty()) throw Error(root.Where("primitives") + " must be a non-empty list");
  for (size_t i = 0; i < primitives.size(); ++i) {
    scene.primitives.push_back(ReadPrimitive(Entry(primitives[i], root.Where("primitives") + "[" + std::to_string(i) + "]"),
                                             static_cast<int>(i)));
  }
  if (root.Has("stray_spots")) {
    const json& spots = root["stray_spots"].raw();
    if (!spots.is_array()) throw Error(root.Where("stray_spots") + " must be a list");
    for (size_t i = 0; i < spots.size(); ++i) {
      const Entry s(spots[i], root.Where("stray_spots") + "[" + std::to_string(i) + "]");
      s.RequireMap({"pixel", "radius", "intensity", "in_laser_off"});
      StraySpot spot;
      const auto pixel = s["pixel"].Numbers(2);
      spot.pixel = Eigen::Vector2d(pixel[0], pixel[1]);
      spot.radius_px = s.Number("radius", spot.radius_px);
      spot.intensity = s.Number("intensity", spot.intensity);
      spot.in_laser_off = s.Flag("in_laser_off", false);
      scene.stray_spots.push_back(spot);
    }
  }
  return scene;
}

Scene LoadSceneFile(const std::string& path, json* truth) {
  const json description = LoadStructuredFile(path, "scene file");
  const std::string where = std::filesystem::path(path).filename().string();
  Scene scene = SceneFromJson(description, where);
  if (truth) *truth = description.contains("truth") ? description["truth"] : json::object();
  return scene;
}

}  // namespace monosl::sim
