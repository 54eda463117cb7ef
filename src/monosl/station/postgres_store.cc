// The results store on a PostgreSQL server (libpqxx), for many stations
// writing to one plant database: the same tables as the SQLite store.
#include <pqxx/pqxx>

#include <cstdint>
#include <mutex>

#include "monosl/core/error.h"
#include "monosl/io/status_names.h"
#include "monosl/station/results_store.h"

namespace monosl::station {
namespace {

constexpr const char* kColumns =
    "id, station, module, time_ms, status, verdict, result::text, sensor_hash, software_version, frame_name, frame_file, overlay_file";
constexpr const char* kPlanColumns = "id, name, hash, origin, plan::text, time_ms";
constexpr const char* kInspectionColumns = "id, plan_id, plan, part_id, operator, started_ms, completed_ms";
constexpr const char* kEntryColumns =
    "id, inspection_id, feature, kind, result_id, status, verdict, feature_values::text, reason, time_ms, superseded_by";
constexpr int kMigrationLock = 7263451, kStationLock = 7263452;  // pg_advisory_lock keys

ResultRecord ReadRecord(const pqxx::row& row) {
  ResultRecord r;
  r.id = row[0].as<int64_t>();
  r.station = row[1].as<std::string>();
  r.module = row[2].as<std::string>();
  r.time_ms = row[3].as<int64_t>();
  r.status = row[4].as<std::string>();
  r.verdict = io::VerdictFromString(row[5].as<std::string>());
  ReadStoredResult(nlohmann::json::parse(row[6].as<std::string>()), &r);
  r.sensor_hash = row[7].as<std::string>();
  r.software_version = row[8].as<std::string>();
  r.frame_name = row[9].as<std::string>();
  r.frame_file = row[10].as<std::string>();
  r.overlay_file = row[11].as<std::string>();
  return r;
}

StoredPlan ReadPlan(const pqxx::row& row) {
  return StoredPlan{row[0].as<int64_t>(), row[1].as<std::string>(), row[2].as<std::string>(), row[3].as<std::string>(),
                    nlohmann::json::parse(row[4].as<std::string>()), row[5].as<int64_t>()};
}

InspectionRecord ReadInspection(const pqxx::row& row) {
  return InspectionRecord{row[0].as<int64_t>(), row[1].as<int64_t>(), row[2].as<std::string>(), row[3].as<std::string>(),
                          row[4].as<std::string>(), row[5].as<int64_t>(), row[6].as<int64_t>()};
}

FeatureEntry ReadEntry(const pqxx::row& row) {
  FeatureEntry e;
  e.id = row[0].as<int64_t>();
  e.inspection_id = row[1].as<int64_t>();
  e.feature = row[2].as<std::string>();
  e.kind = row[3].as<std::string>();
  e.result_id = row[4].as<int64_t>();
  e.status = row[5].as<std::string>();
  e.verdict = io::VerdictFromString(row[6].as<std::string>());
  e.values = nlohmann::json::parse(row[7].as<std::string>());
  e.reason = row[8].as<std::string>();
  e.time_ms = row[9].as<int64_t>();
  e.superseded_by = row[10].as<int64_t>();
  return e;
}

// The URI without its password, for messages.
std::string Redacted(const std::string& uri) {
  const size_t at = uri.find('@'), scheme = uri.find("://");
  if (at == std::string::npos || scheme == std::string::npos) return uri;
  const size_t colon = uri.find(':', scheme + 3);
  if (colon == std::string::npos || colon > at) return uri;
  return uri.substr(0, colon) + ":…" + uri.substr(at);
}

class PostgresStore : public ResultsStore {
  std::string where_, uri_, station_;
  std::unique_ptr<pqxx::connection> connection_;
  std::mutex mutex_;

  static std::string FirstLine(const std::string& text) { return text.substr(0, text.find('\n')); }

  // One transaction; a lost connection is opened again once (and the station's lock taken again).
  template <typename F>
  auto Run(F&& body) {
    std::lock_guard<std::mutex> lock(mutex_);
    try {
      if (!connection_->is_open()) {
        connection_ = std::make_unique<pqxx::connection>(uri_);
        LockStation();
      }
      pqxx::work w(*connection_);
      auto out = body(w);
      w.commit();
      return out;
    } catch (const pqxx::failure& e) {
      throw Error(where_ + ": " + FirstLine(e.what()));
    }
  }

 public:
  PostgresStore(const std::string& uri, const std::string& station) : where_(Redacted(uri)), uri_(uri), station_(station) {
    CheckStoreStationName(station);
    try {
      connection_ = std::make_unique<pqxx::connection>(uri);
      LockStation();
      Migrate();
    } catch (const pqxx::failure& e) {
      throw Error(where_ + ": cannot open the results store: " + FirstLine(e.what()));
    }
  }

  int64_t Insert(const ResultRecord& r) override {
    return Run([&](pqxx::work& w) { return InsertIn(w, r); });
  }

  int64_t InsertIn(pqxx::work& w, const ResultRecord& r) {
    return w
          .exec_params1("INSERT INTO results (station, module, time_ms, status, verdict, result, sensor_hash, software_version, "
                        "frame_name, frame_file, overlay_file) VALUES ($1, $2, $3, $4, $5, $6::jsonb, $7, $8, $9, $10, $11) RETURNING id",
                        station_, r.module, r.time_ms, r.status, std::string(io::ToString(r.verdict)), StoredResultJson(Own(r)).dump(), r.sensor_hash,
                        r.software_version, r.frame_name, r.frame_file, r.overlay_file)[0]
          .as<int64_t>();
  }

  std::optional<ResultRecord> Get(int64_t id) override {
    return Run([&](pqxx::work& w) -> std::optional<ResultRecord> {
      const pqxx::result rows = w.exec_params(std::string("SELECT ") + kColumns + " FROM results WHERE id = $1 AND station = $2", id, station_);
      if (rows.empty()) return std::nullopt;
      return ReadRecord(rows[0]);
    });
  }

  std::vector<ResultRecord> Query(const ResultQuery& q) override {
    return Run([&](pqxx::work& w) {
      // Numbers go as text too: the server takes each parameter's type from where it stands.
      const QuerySqlText query = QuerySql(kColumns, '$', station_, q);
      const pqxx::result rows = w.exec_params(query.sql, pqxx::prepare::make_dynamic_params(query.texts));
      std::vector<ResultRecord> out;
      for (const pqxx::row& row : rows) out.push_back(ReadRecord(row));
      return out;
    });
  }

  int64_t Count() override {
    return Run([&](pqxx::work& w) { return w.exec_params1("SELECT count(*) FROM results WHERE station = $1", station_)[0].as<int64_t>(); });
  }

  std::optional<StoredTolerances> LoadTolerances(const std::string& module) override {
    return Run([&](pqxx::work& w) -> std::optional<StoredTolerances> {
      const pqxx::result rows =
          w.exec_params("SELECT bands::text, configured::text, time_ms FROM tolerances WHERE station = $1 AND module = $2", station_, module);
      if (rows.empty()) return std::nullopt;
      return StoredTolerances{nlohmann::json::parse(rows[0][0].as<std::string>()), nlohmann::json::parse(rows[0][1].as<std::string>()),
                              rows[0][2].as<int64_t>()};
    });
  }

  void SaveTolerances(const std::string& module, const StoredTolerances& t) override {
    Run([&](pqxx::work& w) {
      w.exec_params("INSERT INTO tolerances (station, module, bands, configured, time_ms) VALUES ($1, $2, $3::jsonb, $4::jsonb, $5) "
                    "ON CONFLICT (station, module) DO UPDATE SET bands = excluded.bands, configured = excluded.configured, "
                    "time_ms = excluded.time_ms",
                    station_, module, t.bands.dump(), t.configured.dump(), t.time_ms);
      return 0;
    });
  }

  int64_t SavePlan(const StoredPlan& p) override {
    return Run([&](pqxx::work& w) {
      return w
          .exec_params1("INSERT INTO plans (station, name, hash, origin, plan, time_ms) VALUES ($1, $2, $3, $4, $5::jsonb, $6) RETURNING id",
                        station_, p.name, p.hash, p.origin, p.plan.dump(), p.time_ms)[0]
          .as<int64_t>();
    });
  }

  std::vector<StoredPlan> LatestPlans() override {
    return Run([&](pqxx::work& w) {
      std::vector<StoredPlan> out;
      for (const pqxx::row& row : w.exec_params(std::string("SELECT ") + kPlanColumns +
                                                    " FROM plans WHERE id IN (SELECT max(id) FROM plans WHERE station = $1 GROUP BY name) "
                                                    "ORDER BY name",
                                                station_)) {
        out.push_back(ReadPlan(row));
      }
      return out;
    });
  }

  std::optional<StoredPlan> GetPlan(int64_t id) override {
    return Run([&](pqxx::work& w) -> std::optional<StoredPlan> {
      const pqxx::result rows = w.exec_params(std::string("SELECT ") + kPlanColumns + " FROM plans WHERE id = $1 AND station = $2", id, station_);
      if (rows.empty()) return std::nullopt;
      return ReadPlan(rows[0]);
    });
  }

  std::optional<StoredPlan> LatestPlan(const std::string& name, const std::string& origin) override {
    return Run([&](pqxx::work& w) -> std::optional<StoredPlan> {
      const pqxx::result rows = w.exec_params(std::string("SELECT ") + kPlanColumns +
                                                  " FROM plans WHERE station = $1 AND name = $2 AND ($3 = '' OR origin = $3) ORDER BY id DESC LIMIT 1",
                                              station_, name, origin);
      if (rows.empty()) return std::nullopt;
      return ReadPlan(rows[0]);
    });
  }

  int64_t InsertInspection(const InspectionRecord& i) override {
    return Run([&](pqxx::work& w) {
      return w
          .exec_params1("INSERT INTO inspections (station, plan_id, plan, part_id, operator, started_ms, completed_ms) VALUES "
                        "($1, $2, $3, $4, $5, $6, $7) RETURNING id",
                        station_, i.plan_id, i.plan, i.part_id, i.operator_name, i.started_ms, i.completed_ms)[0]
          .as<int64_t>();
    });
  }

  std::optional<InspectionRecord> GetInspection(int64_t id) override {
    return Run([&](pqxx::work& w) -> std::optional<InspectionRecord> {
      const pqxx::result rows =
          w.exec_params(std::string("SELECT ") + kInspectionColumns + " FROM inspections WHERE id = $1 AND station = $2", id, station_);
      if (rows.empty()) return std::nullopt;
      return ReadInspection(rows[0]);
    });
  }

  std::vector<InspectionRecord> QueryInspections(const InspectionQuery& q) override {
    return Run([&](pqxx::work& w) {
      const QuerySqlText query = InspectionQuerySql(kInspectionColumns, '$', station_, q);
      std::vector<InspectionRecord> out;
      for (const pqxx::row& row : w.exec_params(query.sql, pqxx::prepare::make_dynamic_params(query.texts))) out.push_back(ReadInspection(row));
      return out;
    });
  }

  FeatureEntry RecordFeature(const ResultRecord* result, FeatureEntry e, int64_t completed_ms) override {
    return Run([&](pqxx::work& w) {
      if (result) e.result_id = InsertIn(w, *result);
      e.id = w.exec_params1("INSERT INTO inspection_features (inspection_id, feature, kind, result_id, status, verdict, feature_values, "
                            "reason, time_ms) VALUES ($1, $2, $3, $4, $5, $6, $7::jsonb, $8, $9) RETURNING id",
                            e.inspection_id, e.feature, e.kind, e.result_id, e.status, std::string(io::ToString(e.verdict)),
                            (e.values.is_null() ? nlohmann::json::object() : e.values).dump(), e.reason, e.time_ms)[0]
                 .as<int64_t>();
      w.exec_params("UPDATE inspection_features SET superseded_by = $1 WHERE inspection_id = $2 AND feature = $3 AND superseded_by = 0 "
                    "AND id <> $1",
                    e.id, e.inspection_id, e.feature);
      w.exec_params("UPDATE inspections SET completed_ms = $1 WHERE id = $2 AND station = $3", completed_ms, e.inspection_id, station_);
      return e;
    });
  }

  std::vector<FeatureEntry> FeatureEntries(int64_t inspection_id) override {
    return Run([&](pqxx::work& w) {
      std::vector<FeatureEntry> out;
      for (const pqxx::row& row :
           w.exec_params(std::string("SELECT ") + kEntryColumns + " FROM inspection_features WHERE inspection_id = $1 ORDER BY id", inspection_id)) {
        out.push_back(ReadEntry(row));
      }
      return out;
    });
  }

  std::vector<FeatureEntry> CurrentEntries(const std::vector<int64_t>& ids) override {
    return Run([&](pqxx::work& w) {
      std::vector<FeatureEntry> out;
      for (const pqxx::row& row : w.exec(std::string("SELECT ") + kEntryColumns + " FROM inspection_features WHERE inspection_id IN " +
                                         IdList(ids) + " AND superseded_by = 0 ORDER BY inspection_id, id")) {
        out.push_back(ReadEntry(row));
      }
      return out;
    });
  }

  int SchemaVersion() override {
    return Run([](pqxx::work& w) { return w.exec1("SELECT coalesce(max(version), 0) FROM schema_version")[0].as<int>(); });
  }

  // The server keeps its own pages consistent; what is checked here is the
  // data: ids unique and every row's result an object with a status.
  std::string IntegrityCheck() override {
    return Run([](pqxx::work& w) -> std::string {
      const int64_t bad = w.exec1("SELECT count(*) FROM results WHERE jsonb_typeof(result) <> 'object' OR NOT result ? 'status'")[0].as<int64_t>();
      const int64_t repeated = w.exec1("SELECT count(*) - count(DISTINCT id) FROM results")[0].as<int64_t>();
      if (bad == 0 && repeated == 0) return "ok";
      return std::to_string(bad) + " results without a status object, " + std::to_string(repeated) + " repeated ids";
    });
  }

  std::string description() const override { return "PostgreSQL " + where_; }

 private:
  ResultRecord Own(const ResultRecord& r) const {
    ResultRecord own = r;
    own.station = station_;
    return own;
  }

  // A session lock on the station's name: two processes that both call
  // themselves line3 would mix their results, so the second is refused.
  void LockStation() {
    pqxx::nontransaction n(*connection_);
    if (!n.exec_params1("SELECT pg_try_advisory_lock($1, hashtext($2))", kStationLock, station_)[0].as<bool>()) {
      throw Error(where_ + ": a station named '" + station_ + "' already runs on this database; give each station its own name");
    }
  }

  // The steps under an advisory lock, so stations starting together on one
  // server do not both run a step.
  void Migrate() {
    pqxx::work w(*connection_);
    w.exec_params("SELECT pg_advisory_xact_lock($1)", kMigrationLock);
    w.exec("CREATE TABLE IF NOT EXISTS schema_version (version INTEGER NOT NULL)");
    const int current = w.exec1("SELECT coalesce(max(version), 0) FROM schema_version")[0].as<int>();
    const int newest = SchemaSteps().back().version;
    if (current > newest) {
      throw Error(where_ + ": the results store has schema version " + std::to_string(current) + ", newer than this monosl's " +
                  std::to_string(newest) + "; use a newer monosl");
    }
    for (const SchemaStep& step : SchemaSteps()) {
      if (step.version <= current) continue;
      w.exec(StepSql(step.postgres, station_));
      w.exec_params("INSERT INTO schema_version (version) VALUES ($1)", step.version);
    }
    w.commit();
  }
};

}  // namespace

std::unique_ptr<ResultsStore> OpenPostgresStore(const std::string& uri, const std::string& station) {
  return std::make_unique<PostgresStore>(uri, station);
}

}  // namespace monosl::station
