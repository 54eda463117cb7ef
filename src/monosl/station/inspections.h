#pragma once

#include <cstdint>
#include <functional>
#include <map>
#include <memory>
#include <mutex>
#include <nlohmann/json.hpp>
#include <string>
#include <utility>
#include <vector>

#include "monosl/station/inspection_plan.h"
#include "monosl/station/results_store.h"
#include "monosl/station/station_module.h"

namespace monosl::station {

class Station;

// Where a feature of an inspection stands, from its current entry.
enum class FeatureState { kToDo, kPass, kFail, kNotOk, kSkipped };
const char* ToString(FeatureState state);
FeatureState StateOf(const FeatureEntry* current);
// Done: measured ok (pass or fail), or skipped with a reason.
bool IsDone(FeatureState state);

// One inspection as read back from the store: its record, the plan version
// it was made with, every entry (superseded ones too) and the current entry
// of each feature.
struct LoadedInspection {
  InspectionRecord record;
  std::shared_ptr<const InspectionPlan> plan;
  std::vector<FeatureEntry> entries;                // oldest first
  std::map<std::string, const FeatureEntry*> current;  // by feature, into `entries`

  const FeatureEntry* CurrentOf(const std::string& feature) const;
  // The first feature of the plan not done; null when every one is.
  const PlanFeature* Next() const;
};

// The station's inspection plans and inspections (docs/station.md
// "Inspections"): a part measured feature by feature against a plan, every
// step stored in the results store before it is acknowledged.
class Inspections {
 public:
  // Stores the configuration's plans (a new version when one changed).
  // Throws monosl::Error naming the plan file and what is wrong.
  explicit Inspections(Station& station);

  // GET /api/plans: the newest version of each plan (without its picture).
  nlohmann::json PlansJson();
  // GET /api/plans/{name}: the newest version, picture included. RequestError 404.
  nlohmann::json PlanJson(const std::string& name);
  // POST /api/plans: a plan in YAML or JSON, checked against the station's
  // modules and stored as the plan's newest version. RequestError 400.
  nlohmann::json UploadPlan(const std::string& text);
  // GET /api/plans/{name}/picture: the picture's bytes and content type; RequestError 404.
  std::pair<std::string, std::string> Picture(const std::string& name);

  // POST /api/inspections {plan, part_id, operator}. RequestError 400, 404.
  nlohmann::json Start(const nlohmann::json& body);
  // GET /api/inspections/{id}: the inspection with each feature's state,
  // current entry and superseded entries. RequestError 404.
  nlohmann::json Get(int64_t id);
  // GET /api/inspections: the newest first.
  nlohmann::json List(const InspectionQuery& query);
  // POST /api/inspections/{id}/measure {feature}: measures the named feature
  // (again, if it was measured: the old entry is kept, superseded), or the
  // next one to do. RequestError 404, 409 (nothing left to measure), 503.
  nlohmann::json Measure(int64_t id, const std::string& feature);
  // POST /api/inspections/{id}/skip {feature, reason}: RequestError 400, 404, 409.
  nlohmann::json Skip(int64_t id, const std::string& feature, const std::string& reason);

  // GET /api/inspections/{id}/report.html: the inspection's report. RequestError 404.
  std::string ReportHtml(int64_t id);
  // GET /api/inspections.dfq?plan=&since=: the plan's inspections started
  // since then, oldest first, as one DFQ file handed to `write` a part at a
  // time (false from `write` stops it). RequestError 404 before any is written.
  void Dfq(const std::string& plan, int64_t since_ms, const std::function<bool(const std::string&)>& write);
  // GET /api/plans/{name}/spc?parts=: each feature's control charts over the
  // newest `parts` inspections of the plan. RequestError 404.
  nlohmann::json Spc(const std::string& plan, int parts);

  // RequestError 404 for an inspection this station does not have.
  LoadedInspection Load(int64_t id);
  // The plan of a stored version (parsed once). Throws monosl::Error.
  std::shared_ptr<const InspectionPlan> PlanVersion(int64_t plan_id);
  // The newest version of a plan: its id and the plan. RequestError 404.
  std::pair<int64_t, std::shared_ptr<const InspectionPlan>> LatestPlan(const std::string& name);

  // The inspection as GET /api/inspections/{id} gives it.
  nlohmann::json InspectionJson(const LoadedInspection& inspection) const;

 private:
  // Stores `plan` as a new version unless its newest version from `origin` is the same.
  int64_t Keep(const InspectionPlan& plan, const std::string& origin);
  FeatureGauge& GaugeOf(int64_t plan_id, const PlanFeature& feature, StationModule& module);
  // Stores the entry (and its result) and announces it; the inspection's
  // completion follows from its other features.
  nlohmann::json Record(LoadedInspection& inspection, const PlanFeature& feature, StationModule* module, ModuleResult* result,
                        FeatureEntry entry);
  // The plan's newest `limit` inspections started since then, oldest first.
  std::vector<InspectionRecord> Recent(const std::string& plan, int64_t since_ms, int limit);
  // The current entries of records[from, to), by inspection, oldest first.
  std::vector<FeatureEntry> CurrentEntriesOf(const std::vector<InspectionRecord>& records, size_t from, size_t to);
  // Announces the SPC rules the feature's newest value breaks (event "spc").
  void CheckControlRules(const std::string& plan, const PlanFeature& feature);

  Station& station_;
  std::mutex cache_;  // plans_ and gauges_
  std::map<int64_t, std::shared_ptr<const InspectionPlan>> plans_;
  std::map<std::pair<int64_t, std::string>, std::unique_ptr<FeatureGauge>> gauges_;
  std::mutex recording_;  // one feature step at a time, so that completion is judged on what is stored
};

}  // namespace monosl::station
