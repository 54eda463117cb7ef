#include "monosl/station/inspections.h"

#include <algorithm>
#include <chrono>
#include <fstream>
#include <iterator>

#include "monosl/core/version.h"
#include "monosl/io/status_names.h"
#include "monosl/station/base64.h"
#include "monosl/station/control_chart.h"
#include "monosl/station/inspection_report.h"
#include "monosl/station/iso_time.h"
#include "monosl/station/qdas_export.h"
#include "monosl/station/station.h"

namespace monosl::station {
namespace {

using nlohmann::json;

constexpr size_t kMaxPartId = 64, kMaxOperator = 64, kMaxReason = 200;
constexpr int kControlWindow = 50;  // parts a feature's control chart is read over after each measurement
constexpr int kPage = 500;          // inspections read from the store at a time

int64_t NowMs() {
  return std::chrono::duration_cast<std::chrono::milliseconds>(std::chrono::system_clock::now().time_since_epoch()).count();
}

// Printable text without control characters, 1…`longest` bytes; RequestError 400.
std::string CheckedText(const json& body, const char* key, size_t longest, bool required) {
  if (!body.contains(key)) {
    if (required) throw RequestError(400, std::string("missing '") + key + "'");
    return "";
  }
  if (!body[key].is_string()) throw RequestError(400, std::string(key) + " must be text");
  const std::string text = body[key].get<std::string>();
  if ((required && text.empty()) || text.size() > longest) {
    throw RequestError(400, std::string(key) + " must be 1…" + std::to_string(longest) + " characters");
  }
  for (unsigned char c : text) {
    if (c < 0x20 || c == 0x7f) throw RequestError(400, std::string(key) + " must not hold control characters");
  }
  return text;
}

json EntryJson(const FeatureEntry& e) {
  json out = {{"id", e.id},         {"kind", e.kind}, {"status", e.status},         {"verdict", io::ToString(e.verdict)},
              {"values", e.values}, {"reason", e.reason}, {"time", IsoTime(e.time_ms)}, {"superseded_by", e.superseded_by ? json(e.superseded_by) : json()}};
  if (e.result_id) {
    out["result_id"] = e.result_id;
    out["overlay"] = "/api/results/" + std::to_string(e.result_id) + "/overlay.jpg";
  }
  return out;
}

json TolerancesOf(const PlanFeature& f) {
  json out = json::object();
  for (const ToleranceBand& band : f.tolerances) out[band.value] = {{"nominal", band.nominal}, {"tolerance", band.tolerance}};
  return out;
}

// A simulated joint's frames are rendered with the module's sensor unless the plan names one.
std::string FeatureSource(const PlanFeature& f, const ModuleConfig& module) {
  if (f.source.rfind("sim:", 0) != 0 || f.source.find("sensor=") != std::string::npos) return f.source;
  return f.source + (f.source.find('?') == std::string::npos ? "?" : "&") + "sensor=" + module.sensor;
}

// A feature's value over the entries (oldest first): ok measurements only.
std::vector<double> ValuesOf(const std::vector<FeatureEntry>& entries, const std::string& feature, const std::string& value) {
  std::vector<double> values;
  for (const FeatureEntry& e : entries) {
    if (e.feature == feature && e.kind == "measured" && e.status == "ok" && e.values.contains(value) && e.values[value].is_number()) {
      values.push_back(e.values[value].get<double>());
    }
  }
  return values;
}

json Optional(const std::optional<double>& v) { return v ? json(*v) : json(); }

json ChartJson(const ControlChart& c, const ToleranceBand& band) {
  json breaks = json::array();
  for (const RuleBreak& b : c.breaks) breaks.push_back({{"rule", ToString(b.rule)}, {"index", b.index}, {"side", b.side}});
  return {{"values", c.values},
          {"centre", c.centre},
          {"sigma", Optional(c.sigma)},
          {"lcl", Optional(c.lower_limit)},
          {"ucl", Optional(c.upper_limit)},
          {"nominal", band.nominal},
          {"lsl", band.nominal - band.tolerance},
          {"usl", band.nominal + band.tolerance},
          {"cp", Optional(c.capability.cp)},
          {"cpk", Optional(c.capability.cpk)},
          {"breaks", breaks}};
}


}  // namespace

const char* ToString(FeatureState state) {
  switch (state) {
    case FeatureState::kToDo: return "todo";
    case FeatureState::kPass: return "pass";
    case FeatureState::kFail: return "fail";
    case FeatureState::kNotOk: return "not_ok";
    case FeatureState::kSkipped: return "skipped";
  }
  return "?";
}

FeatureState StateOf(const FeatureEntry* e) {
  if (!e) return FeatureState::kToDo;
  if (e->kind == "skipped") return FeatureState::kSkipped;
  if (e->status != "ok") return FeatureState::kNotOk;
  return e->verdict == gapflush::Verdict::kPass ? FeatureState::kPass : FeatureState::kFail;
}

bool IsDone(FeatureState s) { return s == FeatureState::kPass || s == FeatureState::kFail || s == FeatureState::kSkipped; }

const FeatureEntry* LoadedInspection::CurrentOf(const std::string& feature) const {
  const auto it = current.find(feature);
  return it == current.end() ? nullptr : it->second;
}

const PlanFeature* LoadedInspection::Next() const {
  for (const PlanFeature& f : plan->features) {
    if (!IsDone(StateOf(CurrentOf(f.name)))) return &f;
  }
  return nullptr;
}

Inspections::Inspections(Station& station) : station_(station) {
  for (const std::string& source : station_.config().plans) {
    InspectionPlan plan = LoadPlanSource(source);
    CheckPlanModules(plan, station_.config().modules, source);
    Keep(plan, "file");
  }
}

int64_t Inspections::Keep(const InspectionPlan& plan, const std::string& origin) {
  StoredPlan stored;
  stored.name = plan.name;
  stored.plan = station::PlanJson(plan);
  stored.hash = Sha256Hex(stored.plan.dump());
  stored.origin = origin;
  stored.time_ms = NowMs();
  const std::optional<StoredPlan> latest = station_.store().LatestPlan(plan.name, origin);
  if (latest && latest->hash == stored.hash) return latest->id;
  return station_.store().SavePlan(stored);
}

std::shared_ptr<const InspectionPlan> Inspections::PlanVersion(int64_t plan_id) {
  {
    std::lock_guard<std::mutex> lock(cache_);
    const auto it = plans_.find(plan_id);
    if (it != plans_.end()) return it->second;
  }
  const std::optional<StoredPlan> stored = station_.store().GetPlan(plan_id);
  if (!stored) throw Error("the store has no plan version " + std::to_string(plan_id));
  auto plan = std::make_shared<const InspectionPlan>(ParsePlan(stored->plan.dump(), "stored plan " + stored->name, ""));
  std::lock_guard<std::mutex> lock(cache_);
  return plans_.emplace(plan_id, plan).first->second;
}

std::pair<int64_t, std::shared_ptr<const InspectionPlan>> Inspections::LatestPlan(const std::string& name) {
  const std::optional<StoredPlan> stored = station_.store().LatestPlan(name, "");
  if (!stored) throw RequestError(404, "no plan named '" + name + "'");
  return {stored->id, PlanVersion(stored->id)};
}

json Inspections::PlansJson() {
  json plans = json::array();
  for (StoredPlan& p : station_.store().LatestPlans()) {
    json features = json::array();
    for (const json& f : p.plan["features"]) features.push_back(f.value("name", ""));
    plans.push_back({{"name", p.name}, {"version", p.id}, {"hash", p.hash}, {"origin", p.origin}, {"time", IsoTime(p.time_ms)},
                     {"product", p.plan.value("product", "")}, {"features", features}});
  }
  return {{"plans", plans}};
}

json Inspections::PlanJson(const std::string& name) {
  const auto [id, plan] = LatestPlan(name);
  json out = station::PlanJson(*plan);
  out["version"] = id;
  if (!plan->picture.empty()) out["picture"] = "/api/plans/" + plan->name + "/picture";
  return out;
}

std::pair<std::string, std::string> Inspections::Picture(const std::string& name) {
  const auto [id, plan] = LatestPlan(name);
  if (plan->picture.rfind("data:", 0) != 0) throw RequestError(404, "plan " + name + " has no picture of its own (it is " + plan->picture + ")");
  return PictureBytes(plan->picture);
}

json Inspections::UploadPlan(const std::string& text) {
  InspectionPlan plan;
  try {
    plan = ParsePlan(text, "the plan", "");
    CheckPlanModules(plan, station_.config().modules, "the plan");
  } catch (const Error& e) {
    throw RequestError(400, e.what());
  }
  Keep(plan, "upload");
  return PlanJson(plan.name);
}

json Inspections::Start(const json& body) {
  if (!body.is_object()) throw RequestError(400, "the body must be a JSON object {plan, part_id, operator}");
  for (const auto& [key, unused] : body.items()) {
    if (key != "plan" && key != "part_id" && key != "operator") throw RequestError(400, "unknown key '" + key + "' (plan, part_id, operator)");
  }
  const std::string plan_name = CheckedText(body, "plan", 32, true);
  InspectionRecord r;
  r.part_id = CheckedText(body, "part_id", kMaxPartId, true);
  r.operator_name = CheckedText(body, "operator", kMaxOperator, false);
  const auto [plan_id, plan] = LatestPlan(plan_name);
  r.plan_id = plan_id;
  r.plan = plan->name;
  r.started_ms = NowMs();
  try {
    r.id = station_.store().InsertInspection(r);
  } catch (const Error& e) {
    throw RequestError(503, std::string("the inspection was not started: ") + e.what());
  }
  station_.Announce("inspection", {{"id", r.id}, {"plan", r.plan}, {"part_id", r.part_id}, {"started", true}});
  return Get(r.id);
}

LoadedInspection Inspections::Load(int64_t id) {
  LoadedInspection out;
  const std::optional<InspectionRecord> r = station_.store().GetInspection(id);
  if (!r) throw RequestError(404, "no inspection " + std::to_string(id));
  out.record = *r;
  out.plan = PlanVersion(r->plan_id);
  out.entries = station_.store().FeatureEntries(id);
  for (const FeatureEntry& e : out.entries) {
    if (!e.superseded_by) out.current[e.feature] = &e;
  }
  return out;
}

json Inspections::InspectionJson(const LoadedInspection& in) const {
  std::map<std::string, json> history;
  for (const FeatureEntry& e : in.entries) {
    if (e.superseded_by) history[e.feature].push_back(EntryJson(e));
  }
  json features = json::array(), counts = json::object();
  for (FeatureState s : {FeatureState::kToDo, FeatureState::kPass, FeatureState::kFail, FeatureState::kNotOk, FeatureState::kSkipped}) {
    counts[ToString(s)] = 0;
  }
  for (const PlanFeature& f : in.plan->features) {
    const FeatureEntry* current = in.CurrentOf(f.name);
    const FeatureState state = StateOf(current);
    counts[ToString(state)] = counts[ToString(state)].get<int>() + 1;
    features.push_back({{"name", f.name},
                        {"description", f.description},
                        {"module", f.module},
                        {"marker", {f.marker_x, f.marker_y}},
                        {"tolerances", TolerancesOf(f)},
                        {"state", ToString(state)},
                        {"current", current ? EntryJson(*current) : json()},
                        {"superseded", history.count(f.name) ? history[f.name] : json::array()}});
  }
  const PlanFeature* next = in.Next();
  const InspectionRecord& r = in.record;
  return {{"id", r.id},
          {"plan", r.plan},
          {"plan_version", r.plan_id},
          {"product", in.plan->product},
          {"picture", in.plan->picture.empty() ? json() : json(in.plan->picture.rfind("builtin:", 0) == 0 ? in.plan->picture
                                                                                                       : "/api/plans/" + r.plan + "/picture")},
          {"part_id", r.part_id},
          {"operator", r.operator_name},
          {"started", IsoTime(r.started_ms)},
          {"completed", r.completed_ms ? json(IsoTime(r.completed_ms)) : json()},
          {"complete", next == nullptr},
          {"next", next ? json(next->name) : json()},
          {"counts", counts},
          {"report", "/api/inspections/" + std::to_string(r.id) + "/report.html"},
          {"features", features}};
}

json Inspections::Get(int64_t id) { return InspectionJson(Load(id)); }

json Inspections::List(const InspectionQuery& query) {
  const std::vector<InspectionRecord> records = station_.store().QueryInspections(query);
  std::vector<int64_t> ids;
  for (const InspectionRecord& r : records) ids.push_back(r.id);
  std::map<int64_t, std::vector<FeatureEntry>> current;
  for (FeatureEntry& e : station_.store().CurrentEntries(ids)) current[e.inspection_id].push_back(std::move(e));
  json out = json::array();
  for (const InspectionRecord& r : records) {
    json counts = json::object();
    for (const FeatureEntry& e : current[r.id]) {
      const std::string state = ToString(StateOf(&e));
      counts[state] = counts.value(state, 0) + 1;
    }
    out.push_back({{"id", r.id}, {"plan", r.plan}, {"plan_version", r.plan_id}, {"part_id", r.part_id}, {"operator", r.operator_name},
                   {"started", IsoTime(r.started_ms)}, {"completed", r.completed_ms ? json(IsoTime(r.completed_ms)) : json()},
                   {"counts", counts}});
  }
  return {{"inspections", out}};
}

FeatureGauge& Inspections::GaugeOf(int64_t plan_id, const PlanFeature& f, StationModule& module) {
  std::lock_guard<std::mutex> lock(cache_);
  std::unique_ptr<FeatureGauge>& gauge = gauges_[{plan_id, f.name}];
  if (!gauge) {
    ModuleConfig options = module.config();
    options.tolerances = f.tolerances;
    options.reference = f.reference;
    options.edge_radius_mm = f.edge_radius_mm;
    auto made = std::make_unique<FeatureGauge>();
    made->measurer = module.FeatureMeasurer(options);
    made->frames = f.frames;
    made->source_uri = f.source.empty() ? "" : FeatureSource(f, module.config());
    gauge = std::move(made);
  }
  return *gauge;
}

json Inspections::Measure(int64_t id, const std::string& name) {
  std::lock_guard<std::mutex> lock(recording_);
  LoadedInspection in = Load(id);
  const PlanFeature* feature = name.empty() ? in.Next() : in.plan->Find(name);
  if (!feature && name.empty()) throw RequestError(409, "every feature of inspection " + std::to_string(id) + " is done; name a feature to measure it again");
  if (!feature) throw RequestError(404, "plan " + in.record.plan + " has no feature '" + name + "'");
  StationModule* module = station_.FindModule(feature->module);
  if (!module) throw RequestError(503, "the station has no module '" + feature->module + "' any more");
  ModuleResult result;
  try {
    FeatureGauge& gauge = GaugeOf(in.record.plan_id, *feature, *module);
    result = module->MeasureFeature(gauge);
  } catch (const Error& e) {
    station_.metrics().CountSourceError(module->config().name);
    throw RequestError(503, e.what());
  }
  FeatureEntry entry;
  entry.inspection_id = id;
  entry.feature = feature->name;
  return Record(in, *feature, module, &result, entry);
}

json Inspections::Skip(int64_t id, const std::string& name, const std::string& reason) {
  if (reason.empty() || reason.size() > kMaxReason) throw RequestError(400, "a skip needs a reason, 1…200 characters");
  std::lock_guard<std::mutex> lock(recording_);
  LoadedInspection in = Load(id);
  const PlanFeature* feature = name.empty() ? in.Next() : in.plan->Find(name);
  if (!feature && name.empty()) throw RequestError(409, "every feature of inspection " + std::to_string(id) + " is done");
  if (!feature) throw RequestError(404, "plan " + in.record.plan + " has no feature '" + name + "'");
  FeatureEntry entry;
  entry.inspection_id = id;
  entry.feature = feature->name;
  entry.kind = "skipped";
  entry.status = "skipped";
  entry.verdict = gapflush::Verdict::kNone;
  entry.values = json::object();
  entry.reason = reason;
  entry.time_ms = NowMs();
  return Record(in, *feature, nullptr, nullptr, entry);
}

json Inspections::Record(LoadedInspection& in, const PlanFeature& feature, StationModule* module, ModuleResult* result, FeatureEntry entry) {
  // Complete once this entry and the other features' current ones are all done.
  bool complete = true;
  for (const PlanFeature& f : in.plan->features) {
    if (f.name == feature.name) continue;
    complete = complete && IsDone(StateOf(in.CurrentOf(f.name)));
  }
  FeatureEntry stored;
  try {
    if (result) {
      // Its completion depends on the measurement's status, known only once measured.
      const bool ok = result->measurement.result.value("status", "") == "ok";
      const int64_t completed = complete && ok ? (in.record.completed_ms ? in.record.completed_ms : NowMs()) : 0;
      stored = station_.RecordFeature(*module, std::move(*result), feature.tolerances, entry, completed);
    } else {
      const int64_t completed = complete ? (in.record.completed_ms ? in.record.completed_ms : NowMs()) : 0;
      stored = station_.store().RecordFeature(nullptr, entry, completed);
    }
  } catch (const Error& e) {
    throw RequestError(503, std::string("the feature was not recorded: ") + e.what());
  }
  const LoadedInspection now = Load(in.record.id);
  const json out = InspectionJson(now);
  station_.Announce("inspection", {{"id", now.record.id},
                                   {"plan", now.record.plan},
                                   {"part_id", now.record.part_id},
                                   {"feature", feature.name},
                                   {"state", ToString(StateOf(now.CurrentOf(feature.name)))},
                                   {"complete", out["complete"]}});
  if (stored.kind == "measured" && stored.status == "ok") CheckControlRules(now.record.plan, feature);
  return out;
}

std::vector<InspectionRecord> Inspections::Recent(const std::string& plan, int64_t since_ms, int limit) {
  std::vector<InspectionRecord> records;
  InspectionQuery q;
  q.plan = plan;
  q.since_ms = since_ms;
  for (int left = limit; left > 0;) {
    q.limit = std::min(left, kPage);
    const std::vector<InspectionRecord> page = station_.store().QueryInspections(q);
    records.insert(records.end(), page.begin(), page.end());
    left -= static_cast<int>(page.size());
    if (static_cast<int>(page.size()) < q.limit) break;
    q.before_id = page.back().id;
  }
  std::reverse(records.begin(), records.end());  // oldest first
  return records;
}

std::vector<FeatureEntry> Inspections::CurrentEntriesOf(const std::vector<InspectionRecord>& records, size_t from, size_t to) {
  std::vector<FeatureEntry> entries;
  for (size_t at = from; at < to; at += kPage) {
    std::vector<int64_t> ids;
    for (size_t i = at; i < std::min(to, at + kPage); ++i) ids.push_back(records[i].id);
    std::vector<FeatureEntry> page = station_.store().CurrentEntries(ids);
    if (entries.empty()) {
      entries = std::move(page);
    } else {
      entries.insert(entries.end(), std::make_move_iterator(page.begin()), std::make_move_iterator(page.end()));
    }
  }
  return entries;
}


json Inspections::Spc(const std::string& plan_name, int parts) {
  const auto [plan_id, plan] = LatestPlan(plan_name);
  const std::vector<InspectionRecord> records = Recent(plan_name, 0, parts);
  const std::vector<FeatureEntry> entries = CurrentEntriesOf(records, 0, records.size());
  json features = json::array();
  for (const PlanFeature& f : plan->features) {
    json charts = json::object();
    for (const ToleranceBand& band : f.tolerances) {
      charts[band.value] = ChartJson(IndividualsChart(ValuesOf(entries, f.name, band.value), band.nominal, band.tolerance), band);
    }
    features.push_back({{"name", f.name}, {"charts", charts}});
  }
  return {{"plan", plan_name}, {"parts", records.size()}, {"chart", "individuals"}, {"features", features}};
}

void Inspections::CheckControlRules(const std::string& plan, const PlanFeature& feature) {
  const std::vector<InspectionRecord> records = Recent(plan, 0, kControlWindow);
  const std::vector<FeatureEntry> entries = CurrentEntriesOf(records, 0, records.size());
  for (const ToleranceBand& band : feature.tolerances) {
    const std::vector<double> values = ValuesOf(entries, feature.name, band.value);
    const ControlChart chart = IndividualsChart(values, band.nominal, band.tolerance);
    json broken = json::array();
    for (const RuleBreak& b : chart.breaks) {
      if (b.index + 1 == static_cast<int>(values.size())) broken.push_back({{"rule", ToString(b.rule)}, {"side", b.side}});
    }
    if (broken.empty()) continue;
    station_.Announce("spc", {{"plan", plan}, {"feature", feature.name}, {"value", band.value}, {"latest", values.back()},
                              {"centre", chart.centre}, {"rules", broken}, {"parts", values.size()}});
  }
}

void Inspections::Dfq(const std::string& plan_name, int64_t since_ms, const std::function<bool(const std::string&)>& write) {
  const auto [plan_id, plan] = LatestPlan(plan_name);
  const std::vector<InspectionRecord> records = Recent(plan_name, since_ms, INT32_MAX);
  const DfqWriter writer(*plan);
  if (!write(writer.Description())) return;
  // A page of inspections at a time: their entries read, written and let go.
  for (size_t from = 0; from < records.size(); from += kPage) {
    const size_t to = std::min(records.size(), from + kPage);
    const std::vector<FeatureEntry> entries = CurrentEntriesOf(records, from, to);
    std::string text;
    size_t at = 0;
    for (size_t i = from; i < to; ++i) {
      const size_t first = at;
      while (at < entries.size() && entries[at].inspection_id == records[i].id) ++at;
      text += writer.Values(records[i], entries.data() + first, entries.data() + at);
    }
    if (!write(text)) return;
  }
}

std::string Inspections::ReportHtml(int64_t id) {
  const LoadedInspection in = Load(id);
  ReportContext context;
  context.station = station_.config().name;
  context.software_version = kVersion;
  for (const auto& [feature, entry] : in.current) {
    if (!entry->result_id) continue;
    const std::optional<ResultRecord> r = station_.store().Get(entry->result_id);
    if (!r) continue;
    const std::filesystem::path overlay = station_.OverlayFile(*r);
    if (!overlay.empty()) {
      std::ifstream file(overlay, std::ios::binary);
      const std::string bytes((std::istreambuf_iterator<char>(file)), std::istreambuf_iterator<char>());
      context.thumbnails[r->id] = std::string(overlay.extension() == ".png" ? "data:image/png" : "data:image/jpeg") + ";base64," + Base64(bytes);
    }
    context.results[r->id] = *r;
  }
  return InspectionReportHtml(in, context);
}

}  // namespace monosl::station
