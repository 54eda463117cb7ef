#include "monosl/station/results_store.h"

#include "monosl/core/error.h"
#include "monosl/io/status_names.h"
#include "monosl/station/iso_time.h"

namespace monosl::station {

void CheckStoreStationName(const std::string& station) {
  // The name goes into schema steps and lock keys: only plain names.
  if (station.empty() || station.size() > 32 || station.find_first_not_of("abcdefghijklmnopqrstuvwxyz0123456789_-") != std::string::npos) {
    throw Error("the results store: the station name must be 1…32 of a-z, 0-9, _ and -, got '" + station + "'");
  }
}

std::unique_ptr<ResultsStore> OpenResultsStore(const std::string& db, const std::string& station) {
  if (db.rfind("postgresql://", 0) == 0 || db.rfind("postgres://", 0) == 0) return OpenPostgresStore(db, station);
  return OpenSqliteStore(db, station);
}

nlohmann::json StoredResultJson(const ResultRecord& r) {
  return {{"station", r.station},
          {"module", r.module},
          {"time", IsoTime(r.time_ms)},
          {"time_ms", r.time_ms},
          {"status", r.status},
          {"verdict", io::ToString(r.verdict)},
          {"values", r.values.is_null() ? nlohmann::json::object() : r.values},
          {"tolerances", r.tolerances},
          {"frame_name", r.frame_name},
          {"frame_kept", !r.frame_file.empty()},
          {"sensor_hash", r.sensor_hash},
          {"software_version", r.software_version},
          {"result", r.result}};
}

void ReadStoredResult(nlohmann::json stored, ResultRecord* r) {
  if (!stored.is_object() || !stored.contains("result")) {  // not a judged result: take it as the measurement itself
    r->result = std::move(stored);
    return;
  }
  r->result = std::move(stored["result"]);
  if (stored.contains("values") && stored["values"].is_object()) r->values = std::move(stored["values"]);
  if (stored.contains("tolerances") && stored["tolerances"].is_object()) r->tolerances = std::move(stored["tolerances"]);
}

const std::vector<SchemaStep>& SchemaSteps() {
  static const std::vector<SchemaStep> steps = {
      {1,
       "CREATE TABLE results (id INTEGER PRIMARY KEY AUTOINCREMENT, module TEXT NOT NULL, time_ms INTEGER NOT NULL, "
       "status TEXT NOT NULL, verdict TEXT NOT NULL, result TEXT NOT NULL, sensor_hash TEXT NOT NULL, "
       "software_version TEXT NOT NULL, frame_name TEXT NOT NULL)",
       "CREATE TABLE results (id BIGSERIAL PRIMARY KEY, module TEXT NOT NULL, time_ms BIGINT NOT NULL, "
       "status TEXT NOT NULL, verdict TEXT NOT NULL, result JSONB NOT NULL, sensor_hash TEXT NOT NULL, "
       "software_version TEXT NOT NULL, frame_name TEXT NOT NULL)"},
      {2, "CREATE INDEX results_by_module ON results (module, id)", "CREATE INDEX results_by_module ON results (module, id)"},
      {3, "ALTER TABLE results ADD COLUMN frame_file TEXT NOT NULL DEFAULT ''",
       "ALTER TABLE results ADD COLUMN frame_file TEXT NOT NULL DEFAULT ''"},
      {4, "ALTER TABLE results ADD COLUMN overlay_file TEXT NOT NULL DEFAULT ''",
       "ALTER TABLE results ADD COLUMN overlay_file TEXT NOT NULL DEFAULT ''"},
      // Results stored before stations were told apart belong to the station that upgrades the store.
      {5,
       "ALTER TABLE results ADD COLUMN station TEXT NOT NULL DEFAULT ''; UPDATE results SET station = '{station}'; "
       "CREATE INDEX results_by_station ON results (station, id); CREATE INDEX results_by_station_module ON results (station, module, id)",
       "ALTER TABLE results ADD COLUMN station TEXT NOT NULL DEFAULT ''; UPDATE results SET station = '{station}'; "
       "CREATE INDEX results_by_station ON results (station, id); CREATE INDEX results_by_station_module ON results (station, module, id)"},
      // The result column holds the judged result, with the measurement's own JSON inside it.
      {6,
       "UPDATE results SET result = json_object('station', station, 'module', module, 'time_ms', time_ms, 'status', status, "
       "'verdict', verdict, 'frame_name', frame_name, 'sensor_hash', sensor_hash, 'software_version', software_version, "
       "'result', json(result))",
       "UPDATE results SET result = jsonb_build_object('station', station, 'module', module, 'time_ms', time_ms, 'status', status, "
       "'verdict', verdict, 'frame_name', frame_name, 'sensor_hash', sensor_hash, 'software_version', software_version, "
       "'result', result)"},
      {7,
       "CREATE TABLE tolerances (station TEXT NOT NULL, module TEXT NOT NULL, bands TEXT NOT NULL, configured TEXT NOT NULL, "
       "time_ms INTEGER NOT NULL, PRIMARY KEY (station, module))",
       "CREATE TABLE tolerances (station TEXT NOT NULL, module TEXT NOT NULL, bands JSONB NOT NULL, configured JSONB NOT NULL, "
       "time_ms BIGINT NOT NULL, PRIMARY KEY (station, module))"},
      // Inspection plans (each version a row), inspections, and what was done for each feature.
      {8,
       "CREATE TABLE plans (id INTEGER PRIMARY KEY AUTOINCREMENT, station TEXT NOT NULL, name TEXT NOT NULL, hash TEXT NOT NULL, "
       "origin TEXT NOT NULL, plan TEXT NOT NULL, time_ms INTEGER NOT NULL); CREATE INDEX plans_by_name ON plans (station, name, id)",
       "CREATE TABLE plans (id BIGSERIAL PRIMARY KEY, station TEXT NOT NULL, name TEXT NOT NULL, hash TEXT NOT NULL, "
       "origin TEXT NOT NULL, plan JSONB NOT NULL, time_ms BIGINT NOT NULL); CREATE INDEX plans_by_name ON plans (station, name, id)"},
      {9,
       "CREATE TABLE inspections (id INTEGER PRIMARY KEY AUTOINCREMENT, station TEXT NOT NULL, plan_id INTEGER NOT NULL, "
       "plan TEXT NOT NULL, part_id TEXT NOT NULL, operator TEXT NOT NULL, started_ms INTEGER NOT NULL, "
       "completed_ms INTEGER NOT NULL DEFAULT 0); CREATE INDEX inspections_by_station ON inspections (station, id); "
       "CREATE INDEX inspections_by_plan ON inspections (station, plan, id)",
       "CREATE TABLE inspections (id BIGSERIAL PRIMARY KEY, station TEXT NOT NULL, plan_id BIGINT NOT NULL, "
       "plan TEXT NOT NULL, part_id TEXT NOT NULL, operator TEXT NOT NULL, started_ms BIGINT NOT NULL, "
       "completed_ms BIGINT NOT NULL DEFAULT 0); CREATE INDEX inspections_by_station ON inspections (station, id); "
       "CREATE INDEX inspections_by_plan ON inspections (station, plan, id)"},
      {10,
       "CREATE TABLE inspection_features (id INTEGER PRIMARY KEY AUTOINCREMENT, inspection_id INTEGER NOT NULL, feature TEXT NOT NULL, "
       "kind TEXT NOT NULL, result_id INTEGER NOT NULL, status TEXT NOT NULL, verdict TEXT NOT NULL, feature_values TEXT NOT NULL, "
       "reason TEXT NOT NULL, time_ms INTEGER NOT NULL, superseded_by INTEGER NOT NULL DEFAULT 0); "
       "CREATE INDEX inspection_features_by_inspection ON inspection_features (inspection_id, id)",
       "CREATE TABLE inspection_features (id BIGSERIAL PRIMARY KEY, inspection_id BIGINT NOT NULL, feature TEXT NOT NULL, "
       "kind TEXT NOT NULL, result_id BIGINT NOT NULL, status TEXT NOT NULL, verdict TEXT NOT NULL, feature_values JSONB NOT NULL, "
       "reason TEXT NOT NULL, time_ms BIGINT NOT NULL, superseded_by BIGINT NOT NULL DEFAULT 0); "
       "CREATE INDEX inspection_features_by_inspection ON inspection_features (inspection_id, id)"},
  };
  return steps;
}

const char* const kFeatureColumns = "id, inspection_id, feature, kind, result_id, status, verdict, feature_values, reason, time_ms, superseded_by";

std::string IdList(const std::vector<int64_t>& ids) {
  std::string out = "(";
  for (size_t i = 0; i < ids.size(); ++i) out += (i ? "," : "") + std::to_string(ids[i]);
  return out + (ids.empty() ? "0)" : ")");
}

QuerySqlText InspectionQuerySql(const std::string& columns, char placeholder, const std::string& station, const InspectionQuery& q) {
  QuerySqlText out;
  auto add = [&](const std::string& condition, const std::string& value, bool numeric) {
    out.texts.push_back(value);
    out.numeric.push_back(numeric);
    out.sql += condition + std::string(1, placeholder) + std::to_string(out.texts.size());
  };
  out.sql = "SELECT " + columns + " FROM inspections WHERE ";
  add("station = ", station, false);
  if (!q.plan.empty()) add(" AND plan = ", q.plan, false);
  if (!q.part_id.empty()) add(" AND part_id = ", q.part_id, false);
  if (q.since_ms > 0) add(" AND started_ms >= ", std::to_string(q.since_ms), true);
  if (q.before_id) add(" AND id < ", std::to_string(*q.before_id), true);
  out.sql += " ORDER BY id DESC";
  add(" LIMIT ", std::to_string(q.limit), true);
  return out;
}

std::string StepSql(const char* sql, const std::string& station) {
  std::string text = sql;
  for (size_t at = text.find("{station}"); at != std::string::npos; at = text.find("{station}", at)) text.replace(at, 9, station);
  return text;
}

QuerySqlText QuerySql(const std::string& columns, char placeholder, const std::string& station, const ResultQuery& q) {
  QuerySqlText out;
  auto add = [&](const std::string& condition, const std::string& value, bool numeric) {
    out.texts.push_back(value);
    out.numeric.push_back(numeric);
    out.sql += condition + std::string(1, placeholder) + std::to_string(out.texts.size());
  };
  out.sql = "SELECT " + columns + " FROM results WHERE ";
  add("station = ", station, false);
  if (!q.module.empty()) add(" AND module = ", q.module, false);
  if (q.since_ms > 0) add(" AND time_ms >= ", std::to_string(q.since_ms), true);
  if (q.after_id) add(" AND id > ", std::to_string(*q.after_id), true);
  if (q.before_id) add(" AND id < ", std::to_string(*q.before_id), true);
  if (q.status == "ok") {
    out.sql += " AND status = 'ok'";
  } else if (q.status == "not-ok") {
    out.sql += " AND status <> 'ok'";
  } else if (!q.status.empty()) {
    add(" AND status = ", q.status, false);
  }
  if (q.verdict) add(" AND verdict = ", io::ToString(*q.verdict), false);
  out.sql += std::string(" ORDER BY id ") + (q.after_id ? "ASC" : "DESC");
  add(" LIMIT ", std::to_string(q.limit), true);
  return out;
}

}  // namespace monosl::station
