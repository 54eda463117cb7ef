// The results store on a PostgreSQL server (libpqxx), for many stations
// writing to one plant database: the same tables as the SQLite store.
#include <pqxx/pqxx>

#include <mutex>

#include "monosl/core/error.h"
#include "monosl/station/results_store.h"

namespace monosl::station {
namespace {

constexpr const char* kColumns = "id, module, time_ms, status, verdict, result::text, sensor_hash, software_version, frame_name, frame_file, overlay_file";

ResultRecord ReadRecord(const pqxx::row& row) {
  ResultRecord r;
  r.id = row[0].as<int64_t>();
  r.module = row[1].as<std::string>();
  r.time_ms = row[2].as<int64_t>();
  r.status = row[3].as<std::string>();
  r.verdict = row[4].as<std::string>();
  r.result = nlohmann::json::parse(row[5].as<std::string>());
  r.sensor_hash = row[6].as<std::string>();
  r.software_version = row[7].as<std::string>();
  r.frame_name = row[8].as<std::string>();
  r.frame_file = row[9].as<std::string>();
  r.overlay_file = row[10].as<std::string>();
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
  std::string where_, uri_;
  std::unique_ptr<pqxx::connection> connection_;
  std::mutex mutex_;

  static std::string FirstLine(const std::string& text) { return text.substr(0, text.find('\n')); }

  // One transaction; a lost connection is opened again once.
  template <typename F>
  auto Run(F&& body) {
    std::lock_guard<std::mutex> lock(mutex_);
    try {
      if (!connection_->is_open()) connection_ = std::make_unique<pqxx::connection>(uri_);
      pqxx::work w(*connection_);
      auto out = body(w);
      w.commit();
      return out;
    } catch (const pqxx::failure& e) {
      throw Error(where_ + ": " + FirstLine(e.what()));
    }
  }

 public:
  explicit PostgresStore(const std::string& uri) : where_(Redacted(uri)), uri_(uri) {
    try {
      connection_ = std::make_unique<pqxx::connection>(uri);
      Migrate();
    } catch (const pqxx::failure& e) {
      throw Error(where_ + ": cannot open the results store: " + FirstLine(e.what()));
    }
  }

  int64_t Insert(const ResultRecord& r) override {
    return Run([&](pqxx::work& w) {
      return w
          .exec_params1("INSERT INTO results (module, time_ms, status, verdict, result, sensor_hash, software_version, frame_name, frame_file, "
                        "overlay_file) VALUES ($1, $2, $3, $4, $5::jsonb, $6, $7, $8, $9, $10) RETURNING id",
                        r.module, r.time_ms, r.status, r.verdict, r.result.dump(), r.sensor_hash, r.software_version, r.frame_name,
                        r.frame_file, r.overlay_file)[0]
          .as<int64_t>();
    });
  }

  std::optional<ResultRecord> Get(int64_t id) override {
    return Run([&](pqxx::work& w) -> std::optional<ResultRecord> {
      const pqxx::result rows = w.exec_params(std::string("SELECT ") + kColumns + " FROM results WHERE id = $1", id);
      if (rows.empty()) return std::nullopt;
      return ReadRecord(rows[0]);
    });
  }

  std::vector<ResultRecord> Query(const ResultQuery& q) override {
    return Run([&](pqxx::work& w) {
      const pqxx::result rows =
          w.exec_params(std::string("SELECT ") + kColumns +
                            " FROM results WHERE ($1 = '' OR module = $1) AND time_ms >= $2 AND id > $3 ORDER BY id DESC LIMIT $4",
                        q.module, q.since_ms, q.after_id, q.limit);
      std::vector<ResultRecord> out;
      for (const pqxx::row& row : rows) out.push_back(ReadRecord(row));
      return out;
    });
  }

  int64_t Count() override {
    return Run([](pqxx::work& w) { return w.exec1("SELECT count(*) FROM results")[0].as<int64_t>(); });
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
  // The steps under an advisory lock, so stations starting together on one
  // server do not both run a step.
  void Migrate() {
    pqxx::work w(*connection_);
    w.exec("SELECT pg_advisory_xact_lock(7263451)");
    w.exec("CREATE TABLE IF NOT EXISTS schema_version (version INTEGER NOT NULL)");
    const int current = w.exec1("SELECT coalesce(max(version), 0) FROM schema_version")[0].as<int>();
    const int newest = SchemaSteps().back().version;
    if (current > newest) {
      throw Error(where_ + ": the results store has schema version " + std::to_string(current) + ", newer than this monosl's " +
                  std::to_string(newest) + "; use a newer monosl");
    }
    for (const SchemaStep& step : SchemaSteps()) {
      if (step.version <= current) continue;
      w.exec(step.postgres);
      w.exec_params("INSERT INTO schema_version (version) VALUES ($1)", step.version);
    }
    w.commit();
  }
};

}  // namespace

std::unique_ptr<ResultsStore> OpenPostgresStore(const std::string& uri) { return std::make_unique<PostgresStore>(uri); }

}  // namespace monosl::station
