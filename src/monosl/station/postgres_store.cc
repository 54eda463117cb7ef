// The results store on a PostgreSQL server (libpqxx), for many stations
// writing to one plant database: the same tables as the SQLite store.
#include <pqxx/pqxx>

#include <cstdint>
#include <mutex>

#include "monosl/core/error.h"
#include "monosl/station/results_store.h"

namespace monosl::station {
namespace {

constexpr const char* kColumns =
    "id, station, module, time_ms, status, verdict, result::text, sensor_hash, software_version, frame_name, frame_file, overlay_file";
constexpr int kMigrationLock = 7263451, kStationLock = 7263452;  // pg_advisory_lock keys

ResultRecord ReadRecord(const pqxx::row& row) {
  ResultRecord r;
  r.id = row[0].as<int64_t>();
  r.station = row[1].as<std::string>();
  r.module = row[2].as<std::string>();
  r.time_ms = row[3].as<int64_t>();
  r.status = row[4].as<std::string>();
  r.verdict = row[5].as<std::string>();
  ReadStoredResult(nlohmann::json::parse(row[6].as<std::string>()), &r);
  r.sensor_hash = row[7].as<std::string>();
  r.software_version = row[8].as<std::string>();
  r.frame_name = row[9].as<std::string>();
  r.frame_file = row[10].as<std::string>();
  r.overlay_file = row[11].as<std::string>();
  return r;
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
    return Run([&](pqxx::work& w) {
      return w
          .exec_params1("INSERT INTO results (station, module, time_ms, status, verdict, result, sensor_hash, software_version, "
                        "frame_name, frame_file, overlay_file) VALUES ($1, $2, $3, $4, $5, $6::jsonb, $7, $8, $9, $10, $11) RETURNING id",
                        station_, r.module, r.time_ms, r.status, r.verdict, StoredResultJson(Own(r)).dump(), r.sensor_hash,
                        r.software_version, r.frame_name, r.frame_file, r.overlay_file)[0]
          .as<int64_t>();
    });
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
