#pragma once

#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "monosl/station/station_config.h"

namespace monosl::station {

// One feature of a plan: a joint of the part, measured by a gap & flush
// module with the feature's own edge, reference side and tolerances.
struct PlanFeature {
  std::string name;          // 1…64 of a-z 0-9 _ - .; the characteristic's number in a Q-DAS export
  std::string description;   // free text for the page, the report and the export
  std::string module;        // the station's gap & flush module that measures it
  std::vector<ToleranceBand> tolerances;  // gap_mm and/or flush_mm, nominal ± tolerance
  double edge_radius_mm = 0.0;            // 0: sharp edges; else rounded edges of this radius
  gapflush::ReferenceSide reference = gapflush::ReferenceSide::kLeft;  // the reference panel
  int frames = 1;                         // frames combined into one measurement, 1…100
  double marker_x = 0.5, marker_y = 0.5;  // the marker on the picture: fractions of its width and height from its top left
  std::string source;                     // frames from this source instead of the module's (a simulated joint); empty: the module's
};

// An inspection plan: the features of one product, in the order the
// operator measures them, with a picture of the part to show them on.
struct InspectionPlan {
  std::string name;     // 1…32 of a-z 0-9 _ -
  std::string product;  // what is inspected, e.g. "front door, left"
  std::string picture;  // "builtin:door" (the demonstration's drawing), or a data: URL of a PNG, JPEG or SVG image
  std::vector<PlanFeature> features;

  const PlanFeature* Find(const std::string& feature) const;
};

// Reads a plan (YAML or JSON, docs/station.md "Inspections"). A picture
// given as a file is read (relative to `folder`) into the plan; with
// `folder` empty (a plan sent over the API) no file is read, and the picture
// must be a data: URL. Throws monosl::Error naming `where`, the key and what is wrong.
InspectionPlan ParsePlan(const std::string& text, const std::string& where, const std::string& folder);
InspectionPlan LoadPlan(const std::string& path);
// A plan file or "builtin:demo-door".
InspectionPlan LoadPlanSource(const std::string& path_or_builtin);

// The plan in the form ParsePlan reads back (the store keeps it so).
nlohmann::json PlanJson(const InspectionPlan& plan);

// Names, ranges and the features' names unique. Throws monosl::Error naming `where`.
void CheckPlan(const InspectionPlan& plan, const std::string& where);
// That each feature's module is one of `modules` and measures gap & flush.
void CheckPlanModules(const InspectionPlan& plan, const std::vector<ModuleConfig>& modules, const std::string& where);

// The demonstration's plan: a door with six joints, on the demo station's
// gap & flush module, each feature on a simulated joint of its own.
InspectionPlan DemoPlan();

// The picture's bytes and content type (a data: URL decoded); throws monosl::Error.
std::pair<std::string, std::string> PictureBytes(const std::string& data_url);

}  // namespace monosl::station
