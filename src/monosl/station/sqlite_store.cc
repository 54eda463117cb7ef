// The results store in an SQLite file: WAL journal, one transaction per result.
#include <sqlite3.h>

#include <cstdint>
#include <filesystem>
#include <mutex>

#include "monosl/core/error.h"
#include "monosl/core/json_parsing.h"
#include "monosl/io/status_names.h"
#include "monosl/station/results_store.h"

namespace monosl::station {
namespace {

// A prepared statement, finalised when it goes.
class Statement {
 public:
  Statement(sqlite3* db, const std::string& sql, const std::string& where) : db_(db), where_(where) {
    if (sqlite3_prepare_v2(db, sql.c_str(), -1, &stmt_, nullptr) != SQLITE_OK) Fail("cannot prepare");
  }
  ~Statement() { sqlite3_finalize(stmt_); }
  Statement(const Statement&) = delete;
  Statement& operator=(const Statement&) = delete;

  void Bind(int i, int64_t v) { sqlite3_bind_int64(stmt_, i, v); }
  void Bind(int i, const std::string& v) { sqlite3_bind_text(stmt_, i, v.c_str(), static_cast<int>(v.size()), SQLITE_TRANSIENT); }
  // True while there is a row to read.
  bool Step() {
    const int rc = sqlite3_step(stmt_);
    if (rc == SQLITE_ROW) return true;
    if (rc != SQLITE_DONE) Fail("failed");
    return false;
  }
  int64_t Integer(int column) const { return sqlite3_column_int64(stmt_, column); }
  std::string Text(int column) const {
    const unsigned char* text = sqlite3_column_text(stmt_, column);
    return text ? std::string(reinterpret_cast<const char*>(text), sqlite3_column_bytes(stmt_, column)) : std::string();
  }

 private:
  [[noreturn]] void Fail(const std::string& what) const { throw Error(where_ + ": " + what + ": " + sqlite3_errmsg(db_)); }
  sqlite3* db_;
  sqlite3_stmt* stmt_ = nullptr;
  std::string where_;
};

constexpr const char* kColumns =
    "id, station, module, time_ms, status, verdict, result, sensor_hash, software_version, frame_name, frame_file, overlay_file";

constexpr const char* kPlanColumns = "id, name, hash, origin, plan, time_ms";
constexpr const char* kInspectionColumns = "id, plan_id, plan, part_id, operator, started_ms, completed_ms";

ResultRecord ReadRecord(const Statement& s, const std::string& where) {
  ResultRecord r;
  r.id = s.Integer(0);
  r.station = s.Text(1);
  r.module = s.Text(2);
  r.time_ms = s.Integer(3);
  r.status = s.Text(4);
  r.verdict = io::VerdictFromString(s.Text(5));
  ReadStoredResult(ParseJsonText(s.Text(6), where + " result " + std::to_string(r.id)), &r);
  r.sensor_hash = s.Text(7);
  r.software_version = s.Text(8);
  r.frame_name = s.Text(9);
  r.frame_file = s.Text(10);
  r.overlay_file = s.Text(11);
  return r;
}

class SqliteStore : public ResultsStore {
 public:
  SqliteStore(const std::string& path, const std::string& station) : where_(path), station_(station) {
    CheckStoreStationName(station);
    const std::filesystem::path folder = std::filesystem::path(path).parent_path();
    std::error_code ec;
    if (!folder.empty()) std::filesystem::create_directories(folder, ec);
    if (sqlite3_open_v2(path.c_str(), &db_, SQLITE_OPEN_READWRITE | SQLITE_OPEN_CREATE | SQLITE_OPEN_FULLMUTEX, nullptr) != SQLITE_OK) {
      const std::string message = db_ ? sqlite3_errmsg(db_) : "out of memory";
      sqlite3_close(db_);
      throw Error(path + ": cannot open the results store: " + message);
    }
    sqlite3_busy_timeout(db_, 5000);
    try {
      Exec("PRAGMA journal_mode=WAL");
      Exec("PRAGMA synchronous=FULL");  // a committed result survives a power cut too, not only a killed process
      Migrate();
    } catch (...) {  // a store refused (a newer schema, a damaged file) is closed: the destructor will not run
      sqlite3_close(db_);
      throw;
    }
  }
  ~SqliteStore() override { sqlite3_close(db_); }

  int64_t Insert(const ResultRecord& r) override {
    std::lock_guard<std::mutex> lock(mutex_);
    return InsertLocked(r);  // one statement outside a transaction is its own transaction
  }

  std::optional<ResultRecord> Get(int64_t id) override {
    std::lock_guard<std::mutex> lock(mutex_);
    Statement s(db_, std::string("SELECT ") + kColumns + " FROM results WHERE id = ? AND station = ?", where_);
    s.Bind(1, id);
    s.Bind(2, station_);
    if (!s.Step()) return std::nullopt;
    return ReadRecord(s, where_);
  }

  std::vector<ResultRecord> Query(const ResultQuery& q) override {
    std::lock_guard<std::mutex> lock(mutex_);
    const QuerySqlText query = QuerySql(kColumns, '?', station_, q);
    Statement s(db_, query.sql, where_);
    BindAll(s, query);
    std::vector<ResultRecord> out;
    while (s.Step()) out.push_back(ReadRecord(s, where_));
    return out;
  }

  int64_t Count() override {
    std::lock_guard<std::mutex> lock(mutex_);
    Statement s(db_, "SELECT count(*) FROM results WHERE station = ?", where_);
    s.Bind(1, station_);
    s.Step();
    return s.Integer(0);
  }

  std::optional<StoredTolerances> LoadTolerances(const std::string& module) override {
    std::lock_guard<std::mutex> lock(mutex_);
    Statement s(db_, "SELECT bands, configured, time_ms FROM tolerances WHERE station = ? AND module = ?", where_);
    s.Bind(1, station_);
    s.Bind(2, module);
    if (!s.Step()) return std::nullopt;
    return StoredTolerances{ParseJsonText(s.Text(0), where_ + " tolerances of " + module),
                            ParseJsonText(s.Text(1), where_ + " tolerances of " + module), s.Integer(2)};
  }

  void SaveTolerances(const std::string& module, const StoredTolerances& t) override {
    std::lock_guard<std::mutex> lock(mutex_);
    Statement s(db_,
                "INSERT INTO tolerances (station, module, bands, configured, time_ms) VALUES (?, ?, ?, ?, ?) "
                "ON CONFLICT (station, module) DO UPDATE SET bands = excluded.bands, configured = excluded.configured, "
                "time_ms = excluded.time_ms",
                where_);
    s.Bind(1, station_);
    s.Bind(2, module);
    s.Bind(3, t.bands.dump());
    s.Bind(4, t.configured.dump());
    s.Bind(5, t.time_ms);
    s.Step();
  }

  int64_t SavePlan(const StoredPlan& p) override {
    std::lock_guard<std::mutex> lock(mutex_);
    Statement s(db_, "INSERT INTO plans (station, name, hash, origin, plan, time_ms) VALUES (?, ?, ?, ?, ?, ?)", where_);
    s.Bind(1, station_);
    s.Bind(2, p.name);
    s.Bind(3, p.hash);
    s.Bind(4, p.origin);
    s.Bind(5, p.plan.dump());
    s.Bind(6, p.time_ms);
    s.Step();
    return sqlite3_last_insert_rowid(db_);
  }

  std::vector<StoredPlan> LatestPlans() override {
    std::lock_guard<std::mutex> lock(mutex_);
    Statement s(db_,
                std::string("SELECT ") + kPlanColumns +
                    " FROM plans WHERE id IN (SELECT max(id) FROM plans WHERE station = ? GROUP BY name) ORDER BY name",
                where_);
    s.Bind(1, station_);
    std::vector<StoredPlan> out;
    while (s.Step()) out.push_back(ReadPlan(s));
    return out;
  }

  std::optional<StoredPlan> GetPlan(int64_t id) override {
    std::lock_guard<std::mutex> lock(mutex_);
    Statement s(db_, std::string("SELECT ") + kPlanColumns + " FROM plans WHERE id = ? AND station = ?", where_);
    s.Bind(1, id);
    s.Bind(2, station_);
    if (!s.Step()) return std::nullopt;
    return ReadPlan(s);
  }

  std::optional<StoredPlan> LatestPlan(const std::string& name, const std::string& origin) override {
    std::lock_guard<std::mutex> lock(mutex_);
    Statement s(db_,
                std::string("SELECT ") + kPlanColumns + " FROM plans WHERE station = ? AND name = ? AND (? = '' OR origin = ?) ORDER BY id DESC LIMIT 1",
                where_);
    s.Bind(1, station_);
    s.Bind(2, name);
    s.Bind(3, origin);
    s.Bind(4, origin);
    if (!s.Step()) return std::nullopt;
    return ReadPlan(s);
  }

  int64_t InsertInspection(const InspectionRecord& i) override {
    std::lock_guard<std::mutex> lock(mutex_);
    Statement s(db_, "INSERT INTO inspections (station, plan_id, plan, part_id, operator, started_ms, completed_ms) VALUES (?, ?, ?, ?, ?, ?, ?)",
                where_);
    s.Bind(1, station_);
    s.Bind(2, i.plan_id);
    s.Bind(3, i.plan);
    s.Bind(4, i.part_id);
    s.Bind(5, i.operator_name);
    s.Bind(6, i.started_ms);
    s.Bind(7, i.completed_ms);
    s.Step();
    return sqlite3_last_insert_rowid(db_);
  }

  std::optional<InspectionRecord> GetInspection(int64_t id) override {
    std::lock_guard<std::mutex> lock(mutex_);
    Statement s(db_, std::string("SELECT ") + kInspectionColumns + " FROM inspections WHERE id = ? AND station = ?", where_);
    s.Bind(1, id);
    s.Bind(2, station_);
    if (!s.Step()) return std::nullopt;
    return ReadInspection(s);
  }

  std::vector<InspectionRecord> QueryInspections(const InspectionQuery& q) override {
    std::lock_guard<std::mutex> lock(mutex_);
    const QuerySqlText query = InspectionQuerySql(kInspectionColumns, '?', station_, q);
    Statement s(db_, query.sql, where_);
    BindAll(s, query);
    std::vector<InspectionRecord> out;
    while (s.Step()) out.push_back(ReadInspection(s));
    return out;
  }

  FeatureEntry RecordFeature(const ResultRecord* result, FeatureEntry e, int64_t completed_ms) override {
    std::lock_guard<std::mutex> lock(mutex_);
    Exec("BEGIN IMMEDIATE");
    try {
      if (result) e.result_id = InsertLocked(*result);
      Statement s(db_,
                  "INSERT INTO inspection_features (inspection_id, feature, kind, result_id, status, verdict, feature_values, reason, "
                  "time_ms) VALUES (?, ?, ?, ?, ?, ?, ?, ?, ?)",
                  where_);
      s.Bind(1, e.inspection_id);
      s.Bind(2, e.feature);
      s.Bind(3, e.kind);
      s.Bind(4, e.result_id);
      s.Bind(5, e.status);
      s.Bind(6, std::string(io::ToString(e.verdict)));
      s.Bind(7, (e.values.is_null() ? nlohmann::json::object() : e.values).dump());
      s.Bind(8, e.reason);
      s.Bind(9, e.time_ms);
      s.Step();
      e.id = sqlite3_last_insert_rowid(db_);
      Statement superseded(db_,
                           "UPDATE inspection_features SET superseded_by = ? WHERE inspection_id = ? AND feature = ? AND superseded_by = 0 "
                           "AND id <> ?",
                           where_);
      superseded.Bind(1, e.id);
      superseded.Bind(2, e.inspection_id);
      superseded.Bind(3, e.feature);
      superseded.Bind(4, e.id);
      superseded.Step();
      Statement completed(db_, "UPDATE inspections SET completed_ms = ? WHERE id = ? AND station = ?", where_);
      completed.Bind(1, completed_ms);
      completed.Bind(2, e.inspection_id);
      completed.Bind(3, station_);
      completed.Step();
      Exec("COMMIT");  // the measurement is safe from here on
    } catch (...) {
      sqlite3_exec(db_, "ROLLBACK", nullptr, nullptr, nullptr);
      throw;
    }
    return e;
  }

  std::vector<FeatureEntry> FeatureEntries(int64_t inspection_id) override {
    std::lock_guard<std::mutex> lock(mutex_);
    Statement s(db_, std::string("SELECT ") + kFeatureColumns + " FROM inspection_features WHERE inspection_id = ? ORDER BY id", where_);
    s.Bind(1, inspection_id);
    std::vector<FeatureEntry> out;
    while (s.Step()) out.push_back(ReadEntry(s));
    return out;
  }

  std::vector<FeatureEntry> CurrentEntries(const std::vector<int64_t>& ids) override {
    std::lock_guard<std::mutex> lock(mutex_);
    Statement s(db_,
                std::string("SELECT ") + kFeatureColumns + " FROM inspection_features WHERE inspection_id IN " + IdList(ids) +
                    " AND superseded_by = 0 ORDER BY inspection_id, id",
                where_);
    std::vector<FeatureEntry> out;
    while (s.Step()) out.push_back(ReadEntry(s));
    return out;
  }

  int SchemaVersion() override {
    std::lock_guard<std::mutex> lock(mutex_);
    return CurrentVersion();
  }

  std::string IntegrityCheck() override {
    std::lock_guard<std::mutex> lock(mutex_);
    Statement s(db_, "PRAGMA integrity_check", where_);
    std::string report;
    while (s.Step()) report += (report.empty() ? "" : "; ") + s.Text(0);
    return report;
  }

  std::string description() const override { return "SQLite " + where_; }

 private:
  static void BindAll(Statement& s, const QuerySqlText& query) {
    for (size_t i = 0; i < query.texts.size(); ++i) {
      if (query.numeric[i]) {
        s.Bind(static_cast<int>(i + 1), static_cast<int64_t>(std::stoll(query.texts[i])));
      } else {
        s.Bind(static_cast<int>(i + 1), query.texts[i]);
      }
    }
  }

  int64_t InsertLocked(const ResultRecord& r) {
    Statement s(db_,
                "INSERT INTO results (station, module, time_ms, status, verdict, result, sensor_hash, software_version, frame_name, "
                "frame_file, overlay_file) VALUES (?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?)",
                where_);
    ResultRecord own = r;
    own.station = station_;
    s.Bind(1, station_);
    s.Bind(2, r.module);
    s.Bind(3, r.time_ms);
    s.Bind(4, r.status);
    s.Bind(5, std::string(io::ToString(r.verdict)));
    s.Bind(6, StoredResultJson(own).dump());
    s.Bind(7, r.sensor_hash);
    s.Bind(8, r.software_version);
    s.Bind(9, r.frame_name);
    s.Bind(10, r.frame_file);
    s.Bind(11, r.overlay_file);
    s.Step();
    return sqlite3_last_insert_rowid(db_);
  }

  StoredPlan ReadPlan(const Statement& s) const {
    StoredPlan p;
    p.id = s.Integer(0);
    p.name = s.Text(1);
    p.hash = s.Text(2);
    p.origin = s.Text(3);
    p.plan = ParseJsonText(s.Text(4), where_ + " plan " + std::to_string(p.id));
    p.time_ms = s.Integer(5);
    return p;
  }

  static InspectionRecord ReadInspection(const Statement& s) {
    InspectionRecord i;
    i.id = s.Integer(0);
    i.plan_id = s.Integer(1);
    i.plan = s.Text(2);
    i.part_id = s.Text(3);
    i.operator_name = s.Text(4);
    i.started_ms = s.Integer(5);
    i.completed_ms = s.Integer(6);
    return i;
  }

  FeatureEntry ReadEntry(const Statement& s) const {
    FeatureEntry e;
    e.id = s.Integer(0);
    e.inspection_id = s.Integer(1);
    e.feature = s.Text(2);
    e.kind = s.Text(3);
    e.result_id = s.Integer(4);
    e.status = s.Text(5);
    e.verdict = io::VerdictFromString(s.Text(6));
    e.values = ParseJsonText(s.Text(7), where_ + " feature entry " + std::to_string(e.id));
    e.reason = s.Text(8);
    e.time_ms = s.Integer(9);
    e.superseded_by = s.Integer(10);
    return e;
  }

  void Exec(const std::string& sql) {
    char* message = nullptr;
    if (sqlite3_exec(db_, sql.c_str(), nullptr, nullptr, &message) != SQLITE_OK) {
      const std::string text = message ? message : "unknown error";
      sqlite3_free(message);
      throw Error(where_ + ": " + text + " (in: " + sql.substr(0, 60) + ")");
    }
  }

  int CurrentVersion() {
    Statement s(db_, "SELECT coalesce(max(version), 0) FROM schema_version", where_);
    s.Step();
    return static_cast<int>(s.Integer(0));
  }

  // Each step and its version number in one transaction; IMMEDIATE, so two
  // processes opening one new file do not both run a step.
  void Migrate() {
    Exec("CREATE TABLE IF NOT EXISTS schema_version (version INTEGER NOT NULL)");
    for (const SchemaStep& step : SchemaSteps()) {
      Exec("BEGIN IMMEDIATE");
      try {
        if (CurrentVersion() < step.version) {
          Exec(StepSql(step.sqlite, station_));
          Exec("INSERT INTO schema_version (version) VALUES (" + std::to_string(step.version) + ")");
        }
        Exec("COMMIT");
      } catch (...) {
        sqlite3_exec(db_, "ROLLBACK", nullptr, nullptr, nullptr);
        throw;
      }
    }
    const int newest = SchemaSteps().back().version;
    if (CurrentVersion() > newest) {
      throw Error(where_ + ": the results store has schema version " + std::to_string(CurrentVersion()) + ", newer than this monosl's " +
                  std::to_string(newest) + "; use a newer monosl");
    }
  }

  std::string where_, station_;
  sqlite3* db_ = nullptr;
  std::mutex mutex_;
};

}  // namespace

std::unique_ptr<ResultsStore> OpenSqliteStore(const std::string& path, const std::string& station) {
  return std::make_unique<SqliteStore>(path, station);
}

}  // namespace monosl::station
