#include "monosl/station/inspection_plan.h"

#include <openssl/evp.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <set>

#include "monosl/core/error.h"
#include "monosl/core/option_check.h"
#include "monosl/core/structured_text.h"
#include "monosl/station/base64.h"
#include "monosl/station/config_section.h"

namespace monosl::station {
namespace {

using nlohmann::json;

constexpr size_t kMaxPictureBytes = 4'000'000;
constexpr size_t kMaxFeatures = 1000;

bool IsFeatureName(const std::string& name) {
  if (name.empty() || name.size() > 64) return false;
  for (char c : name) {
    if (!(std::islower(static_cast<unsigned char>(c)) || std::isdigit(static_cast<unsigned char>(c)) || c == '_' || c == '-' || c == '.')) {
      return false;
    }
  }
  return true;
}

// The image type of a picture's bytes, or empty when it is none of PNG, JPEG, SVG.
std::string PictureType(const std::string& bytes) {
  if (bytes.rfind("\x89PNG\r\n\x1a\n", 0) == 0) return "image/png";
  if (bytes.size() > 3 && static_cast<unsigned char>(bytes[0]) == 0xFF && static_cast<unsigned char>(bytes[1]) == 0xD8) return "image/jpeg";
  if (bytes.find("<svg") != std::string::npos) return "image/svg+xml";
  return "";
}

std::string PictureFromFile(const std::string& path, const std::string& where) {
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec)) throw Error(where + ": no picture file " + path);
  if (std::filesystem::file_size(path, ec) > kMaxPictureBytes) {
    throw Error(where + ": the picture " + path + " is larger than " + std::to_string(kMaxPictureBytes / 1'000'000) + " MB");
  }
  std::ifstream in(path, std::ios::binary);
  const std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  const std::string type = PictureType(bytes);
  if (type.empty()) throw Error(where + ": the picture " + path + " is not a PNG, JPEG or SVG image");
  return "data:" + type + ";base64," + Base64(bytes);
}

PlanFeature ReadFeature(const json& value, const std::string& where) {
  const ConfigSection s(value, where, {"name", "description", "module", "gap_mm", "flush_mm", "edge", "edge_radius_mm", "reference", "frames",
                                       "marker", "source"});
  PlanFeature f;
  f.name = s.Text("name", "");
  f.description = s.Text("description", "");
  f.module = s.Text("module", "");
  for (const char* value_name : {"gap_mm", "flush_mm"}) {  // gap first, whatever the file's order
    if (!s.Has(value_name)) continue;
    for (ToleranceBand& band : ParseTolerances(json{{value_name, s.Raw(value_name)}}, where)) f.tolerances.push_back(band);
  }
  const std::string edge = s.Text("edge", "sharp");
  if (edge != "sharp" && edge != "rounded") throw Error(s.Where("edge") + " must be sharp or rounded, got '" + edge + "'");
  f.edge_radius_mm = s.Number("edge_radius_mm", 0);
  if (edge == "rounded" && !(f.edge_radius_mm > 0)) throw Error(where + ": a rounded edge needs edge_radius_mm > 0");
  if (edge == "sharp" && f.edge_radius_mm != 0) throw Error(where + ": edge_radius_mm is for edge: rounded");
  f.reference = s.Named("reference", f.reference, gapflush::ReferenceSideFromString);
  f.frames = s.Integer("frames", f.frames);
  if (s.Has("marker")) {
    const json& m = s.Raw("marker");
    if (!m.is_array() || m.size() != 2 || !m[0].is_number() || !m[1].is_number()) {
      throw Error(s.Where("marker") + " must be [x, y], fractions 0…1 of the picture's width and height");
    }
    f.marker_x = m[0].get<double>();
    f.marker_y = m[1].get<double>();
  }
  f.source = s.Text("source", "");
  return f;
}

}  // namespace

const PlanFeature* InspectionPlan::Find(const std::string& feature) const {
  for (const PlanFeature& f : features) {
    if (f.name == feature) return &f;
  }
  return nullptr;
}

InspectionPlan ParsePlan(const std::string& text, const std::string& where, const std::string& folder) {
  const json root = ParseStructuredText(text, where);
  const ConfigSection s(root, where, {"plan", "product", "picture", "features"});
  InspectionPlan plan;
  if (!s.Has("plan")) throw Error(where + ": missing 'plan' (the plan's name, a-z 0-9 _ -)");
  plan.name = s.Text("plan", "");
  plan.product = s.Text("product", "");
  plan.picture = s.Text("picture", "");
  if (!plan.picture.empty() && plan.picture.rfind("data:", 0) != 0 && plan.picture.rfind("builtin:", 0) != 0) {
    // An uploaded plan reads no file of the station's: it carries its picture.
    if (folder.empty()) throw Error(s.Where("picture") + ": a plan sent to the station carries its picture as a data:image/…;base64, URL");
    const std::filesystem::path p(plan.picture);
    plan.picture = PictureFromFile(p.is_absolute() ? p.string() : (std::filesystem::path(folder) / p).string(), s.Where("picture"));
  }
  if (!s.Has("features") || !s.Raw("features").is_array()) throw Error(where + ": needs 'features', a list of features");
  const json& features = s.Raw("features");
  if (features.size() > kMaxFeatures) throw Error(where + ": has " + std::to_string(features.size()) + " features, more than 1000");
  for (size_t i = 0; i < features.size(); ++i) plan.features.push_back(ReadFeature(features[i], where + ": features[" + std::to_string(i) + "]"));
  CheckPlan(plan, where);
  return plan;
}

InspectionPlan LoadPlan(const std::string& path) {
  const std::string text = ReadStructuredFileText(path, "inspection plan");
  const std::filesystem::path p(path);
  return ParsePlan(text, p.filename().string(), p.has_parent_path() ? p.parent_path().string() : ".");
}

InspectionPlan LoadPlanSource(const std::string& path) {
  if (path == "builtin:demo-door") return DemoPlan();
  if (path.rfind("builtin:", 0) == 0) throw Error("plans: no built-in plan '" + path.substr(8) + "' (there is builtin:demo-door)");
  return LoadPlan(path);
}

void CheckPlan(const InspectionPlan& plan, const std::string& where) {
  if (!IsPlainName(plan.name)) throw Error(where + ": plan must be 1…32 of a-z, 0-9, _ and -, got '" + plan.name + "'");
  if (plan.features.empty()) throw Error(where + ": has no features");
  if (!plan.picture.empty() && plan.picture != "builtin:door") {
    try {
      PictureBytes(plan.picture);
    } catch (const Error& e) {
      throw Error(where + ": picture: " + e.what());
    }
  }
  std::set<std::string> names;
  for (size_t i = 0; i < plan.features.size(); ++i) {
    const PlanFeature& f = plan.features[i];
    const std::string at = where + ": features[" + std::to_string(i) + "]";
    if (!IsFeatureName(f.name)) throw Error(at + ".name must be 1…64 of a-z, 0-9, _, - and ., got '" + f.name + "'");
    if (!names.insert(f.name).second) throw Error(at + ": the feature name '" + f.name + "' is used twice");
    if (f.module.empty()) throw Error(at + ": missing 'module' (the gap & flush module that measures it)");
    if (f.tolerances.empty()) throw Error(at + ": needs gap_mm or flush_mm, {nominal, tolerance}, to be judged");
    const OptionCheck check(at);
    check.Range("frames", f.frames, 1, 100);
    check.Range("edge_radius_mm", f.edge_radius_mm, 0, 50, "mm");
    check.Range("marker[0]", f.marker_x, 0, 1);
    check.Range("marker[1]", f.marker_y, 0, 1);
    check.Rule(f.description.size() <= 200, "description", "at most 200 characters");
  }
  if (plan.product.size() > 200) throw Error(where + ": product must be at most 200 characters");
}

void CheckPlanModules(const InspectionPlan& plan, const std::vector<ModuleConfig>& modules, const std::string& where) {
  for (size_t i = 0; i < plan.features.size(); ++i) {
    const PlanFeature& f = plan.features[i];
    const std::string at = where + ": features[" + std::to_string(i) + "].module";
    const ModuleConfig* module = nullptr;
    for (const ModuleConfig& m : modules) {
      if (m.name == f.module) module = &m;
    }
    if (!module) throw Error(at + ": the station has no module '" + f.module + "'");
    if (module->kind != MeasurementKind::kGapFlush) {
      throw Error(at + ": module '" + f.module + "' measures " + ToString(module->kind) + "; a feature needs a gapflush module");
    }
  }
}

json PlanJson(const InspectionPlan& plan) {
  json features = json::array();
  for (const PlanFeature& f : plan.features) {
    json feature = {{"name", f.name}, {"module", f.module}, {"edge", f.edge_radius_mm > 0 ? "rounded" : "sharp"},
                    {"reference", gapflush::ToString(f.reference)}, {"frames", f.frames}, {"marker", {f.marker_x, f.marker_y}}};
    if (!f.description.empty()) feature["description"] = f.description;
    if (f.edge_radius_mm > 0) feature["edge_radius_mm"] = f.edge_radius_mm;
    for (const ToleranceBand& band : f.tolerances) feature[band.value] = {{"nominal", band.nominal}, {"tolerance", band.tolerance}};
    if (!f.source.empty()) feature["source"] = f.source;
    features.push_back(feature);
  }
  json out = {{"plan", plan.name}, {"product", plan.product}, {"features", features}};
  if (!plan.picture.empty()) out["picture"] = plan.picture;
  return out;
}

std::pair<std::string, std::string> PictureBytes(const std::string& url) {
  const size_t comma = url.find(',');
  const std::string head = url.substr(0, comma);
  if (url.rfind("data:", 0) != 0 || comma == std::string::npos || head.size() < 12 || head.substr(head.size() - 7) != ";base64") {
    throw Error("a picture must be a PNG, JPEG or SVG file, or a data:image/…;base64, URL");
  }
  const std::string type = head.substr(5, head.size() - 12);
  const std::string text = url.substr(comma + 1);
  if (text.size() % 4 != 0 || text.size() > 2 * kMaxPictureBytes) throw Error("the picture's base64 text is damaged or too long");
  std::string bytes(text.size() / 4 * 3, '\0');
  const int n = EVP_DecodeBlock(reinterpret_cast<unsigned char*>(bytes.data()), reinterpret_cast<const unsigned char*>(text.data()),
                                static_cast<int>(text.size()));
  if (n < 0) throw Error("the picture's base64 text is damaged");
  size_t padding = 0;
  for (size_t i = text.size(); i > 0 && text[i - 1] == '=' && padding < 2; --i) ++padding;
  bytes.resize(static_cast<size_t>(n) - padding);
  if (PictureType(bytes) != type) throw Error("the picture is said to be " + type + " but is not a PNG, JPEG or SVG image of that type");
  return {bytes, type};
}

InspectionPlan DemoPlan() {
  InspectionPlan plan;
  plan.name = "demo-door";
  plan.product = "front door, left (simulated)";
  plan.picture = "builtin:door";
  // Each joint simulated with its own gap and flush; one is out of tolerance,
  // so that a run through the plan shows red as well as green.
  struct Joint {
    const char* name;
    const char* description;
    double gap, flush, radius;
    gapflush::ReferenceSide reference;
    double x, y;
  };
  const Joint joints[] = {
      {"fender-top", "door to front fender, top", 4.05, 0.10, 0, gapflush::ReferenceSide::kLeft, 0.12, 0.22},
      {"fender-middle", "door to front fender, middle", 4.00, -0.05, 0, gapflush::ReferenceSide::kLeft, 0.10, 0.52},
      {"fender-bottom", "door to front fender, bottom", 4.45, 0.20, 0, gapflush::ReferenceSide::kLeft, 0.11, 0.82},
      {"rear-top", "door to rear door, top", 3.90, -0.20, 0, gapflush::ReferenceSide::kRight, 0.90, 0.25},
      {"rear-bottom", "door to rear door, bottom", 4.10, 0.15, 1.5, gapflush::ReferenceSide::kRight, 0.88, 0.80},
      {"sill", "door to sill", 5.00, 0.30, 0, gapflush::ReferenceSide::kLeft, 0.50, 0.95},
  };
  for (const Joint& j : joints) {
    PlanFeature f;
    f.name = j.name;
    f.description = j.description;
    f.module = "door";
    f.tolerances = {{"gap_mm", j.name == std::string("sill") ? 5.0 : 4.0, 0.3}, {"flush_mm", 0.0, 0.5}};
    f.edge_radius_mm = j.radius;
    f.reference = j.reference;
    f.marker_x = j.x;
    f.marker_y = j.y;
    char source[160];
    std::snprintf(source, sizeof source, "sim:gapflush?gap=%.2f&flush=%.2f&radius=%.1f&frames=8&sweep=4", j.gap, j.flush, j.radius);
    f.source = source;
    plan.features.push_back(f);
  }
  return plan;
}

}  // namespace monosl::station
