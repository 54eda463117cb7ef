#pragma once

#include <cstdint>
#include <memory>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "monosl/gapflush/gapflush_types.h"

namespace monosl::station {

// One stored result (docs/station.md "The results store").
struct ResultRecord {
  int64_t id = 0;                // given by the store
  std::string station;           // the station that measured it (several may share one database)
  std::string module;
  int64_t time_ms = 0;           // when it was measured, ms since 1970 (UTC)
  std::string status;            // the result's status: ok or why not
  gapflush::Verdict verdict = gapflush::Verdict::kNone;  // none: no tolerances, or not ok
  nlohmann::json values;         // {value: number} of the module's values; null for a result stored before they were kept
  nlohmann::json tolerances;     // {value: {nominal, tolerance}} that judged it; null when not known
  nlohmann::json result;         // the measurement's own result (as `monosl gapflush --json` prints it)
  std::string sensor_hash;       // SHA-256 of the sensor file measured with
  std::string software_version;  // monosl's version
  std::string frame_name;        // what it was measured from ("sim:gapflush#3", "upload:part.png")
  std::string frame_file;        // the kept frame, relative to the data folder; empty when not kept
  std::string overlay_file;      // the overlay's file in its module's overlay folder; empty when none was kept
};

// The judged result as the store keeps it in its `result` column and the
// API shows it (without the id and links, which the store and the station add).
nlohmann::json StoredResultJson(const ResultRecord& record);
// Takes the values, tolerances and the measurement's result from a stored `result` column.
void ReadStoredResult(nlohmann::json stored, ResultRecord* record);

struct ResultQuery {
  std::string module;                // empty: every module
  int64_t since_ms = 0;              // only results measured at or after this time
  std::optional<int64_t> after_id;   // only larger ids, and then the OLDEST `limit` of them, oldest first (for polling)
  std::optional<int64_t> before_id;  // only smaller ids (for paging back)
  std::string status;                // empty: any; "ok"; "not-ok"; or one status
  std::optional<gapflush::Verdict> verdict;  // none: any
  int limit = 100;                   // 1…10000; without after_id the newest this many, newest first
};

// The tolerances a module was given while running (PUT …/tolerances),
// with the configuration's tolerances at the time: a later edit of the
// configuration file wins over them.
struct StoredTolerances {
  nlohmann::json bands;       // {value: {nominal, tolerance}}
  nlohmann::json configured;  // the configuration's, when they were set
  int64_t time_ms = 0;
};

// An inspection plan as the store keeps it: each version a row of its own,
// so that an inspection always refers to the plan it was made with.
struct StoredPlan {
  int64_t id = 0;        // given by the store
  std::string name;
  std::string hash;      // SHA-256 of its JSON text
  std::string origin;    // "file" (loaded with the station) or "upload" (POST /api/plans)
  nlohmann::json plan;   // the plan as PlanJson writes it
  int64_t time_ms = 0;
};

// One part inspected against a plan.
struct InspectionRecord {
  int64_t id = 0;             // given by the store
  int64_t plan_id = 0;        // the plan's version (StoredPlan::id)
  std::string plan;           // the plan's name
  std::string part_id;        // the VIN or serial number
  std::string operator_name;  // who inspected it
  int64_t started_ms = 0;
  int64_t completed_ms = 0;   // when every feature was done; 0 while it is open
};

struct InspectionQuery {
  std::string plan;                  // empty: every plan
  std::string part_id;               // empty: every part
  int64_t since_ms = 0;              // started at or after this time
  std::optional<int64_t> before_id;  // only smaller ids (for paging back)
  int limit = 100;                   // the newest this many, newest first
};

// What was done for one feature of an inspection: a measurement, or a skip.
struct FeatureEntry {
  int64_t id = 0;             // given by the store
  int64_t inspection_id = 0;
  std::string feature;
  std::string kind;           // "measured" or "skipped"
  int64_t result_id = 0;      // measured: its row in the results
  std::string status;         // measured: the result's status (ok or why not)
  gapflush::Verdict verdict = gapflush::Verdict::kNone;  // measured: pass, fail or none
  nlohmann::json values;      // measured: {gap_mm, flush_mm}
  std::string reason;         // skipped: why; measured and not ok: the result's reason
  int64_t time_ms = 0;
  int64_t superseded_by = 0;  // the later entry of the same feature that replaced it; 0 for the current one
};

// Where one station's results are kept: one transaction per result, so a
// result the store has acknowledged survives the process being killed.
// Several stations may share one database: each sees only its own results.
class ResultsStore {
 public:
  virtual ~ResultsStore() = default;
  // Stores the record (its id is ignored, its station is this store's) and returns the id it was given.
  virtual int64_t Insert(const ResultRecord& record) = 0;
  // The station's result of this id; none for another station's.
  virtual std::optional<ResultRecord> Get(int64_t id) = 0;
  virtual std::vector<ResultRecord> Query(const ResultQuery& query) = 0;
  virtual int64_t Count() = 0;
  virtual std::optional<StoredTolerances> LoadTolerances(const std::string& module) = 0;
  virtual void SaveTolerances(const std::string& module, const StoredTolerances& tolerances) = 0;
  // Plans: each version stored once; the newest version of each name.
  virtual int64_t SavePlan(const StoredPlan& plan) = 0;
  virtual std::vector<StoredPlan> LatestPlans() = 0;
  virtual std::optional<StoredPlan> GetPlan(int64_t id) = 0;
  // The newest version of the plan `name` that came from `origin` ("file", "upload"; empty: any).
  virtual std::optional<StoredPlan> LatestPlan(const std::string& name, const std::string& origin) = 0;

  // Inspections of this station.
  virtual int64_t InsertInspection(const InspectionRecord& inspection) = 0;
  virtual std::optional<InspectionRecord> GetInspection(int64_t id) = 0;
  virtual std::vector<InspectionRecord> QueryInspections(const InspectionQuery& query) = 0;
  // Stores the result (when there is one: its id becomes the entry's
  // result_id) and the entry in one transaction, marks the feature's earlier
  // entries superseded by it and sets the inspection's completed_ms. Returns
  // the entry as stored.
  virtual FeatureEntry RecordFeature(const ResultRecord* result, FeatureEntry entry, int64_t completed_ms) = 0;
  // Every entry of an inspection, oldest first.
  virtual std::vector<FeatureEntry> FeatureEntries(int64_t inspection_id) = 0;
  // The current (not superseded) entries of these inspections, by inspection then oldest first.
  virtual std::vector<FeatureEntry> CurrentEntries(const std::vector<int64_t>& inspection_ids) = 0;

  virtual int SchemaVersion() = 0;
  // "ok", or what is wrong with the stored data.
  virtual std::string IntegrityCheck() = 0;
  virtual std::string description() const = 0;
};

// The store named by `db` for the station `station`: a postgresql:// (or
// postgres://) URI, else an SQLite file (made with its folder when missing).
// Brings the schema up to date. Throws monosl::Error naming the store and
// the problem (PostgreSQL: also when a station of that name already runs on it).
std::unique_ptr<ResultsStore> OpenResultsStore(const std::string& db, const std::string& station = "station");
std::unique_ptr<ResultsStore> OpenSqliteStore(const std::string& path, const std::string& station = "station");
std::unique_ptr<ResultsStore> OpenPostgresStore(const std::string& uri, const std::string& station = "station");

// The schema's steps, oldest first; a store at version N runs steps N+1….
// SQLite and PostgreSQL hold the same tables and columns. "{station}" in a
// step stands for the name of the station that runs it (a-z 0-9 _ -).
struct SchemaStep {
  int version;
  const char* sqlite;
  const char* postgres;
};
const std::vector<SchemaStep>& SchemaSteps();
// Throws monosl::Error unless `station` is 1…32 of a-z 0-9 _ -.
void CheckStoreStationName(const std::string& station);
// The step's statements for `station`.
std::string StepSql(const char* sql, const std::string& station);

// The SELECT of a query for `station`, shared by both stores: only the
// conditions the query sets, so that the indexes (station, id) and
// (station, module, id) serve its order without a sort. `placeholder` is
// '?' (SQLite) or '$' (PostgreSQL); the parameters are in `texts` (each as
// text; `numeric` says which are numbers).
struct QuerySqlText {
  std::string sql;
  std::vector<std::string> texts;
  std::vector<bool> numeric;
};
QuerySqlText QuerySql(const std::string& columns, char placeholder, const std::string& station, const ResultQuery& query);
// The same for inspections: the newest first, by the index (station, plan, id) or (station, id).
QuerySqlText InspectionQuerySql(const std::string& columns, char placeholder, const std::string& station, const InspectionQuery& query);
// "(3,5,8)": the ids of an IN list (numbers only, so no parameters are needed).
std::string IdList(const std::vector<int64_t>& ids);
// The columns of inspection_features, in the order the stores read them.
extern const char* const kFeatureColumns;

}  // namespace monosl::station
