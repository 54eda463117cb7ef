#pragma once

#include <cstdint>
#include <memory>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

namespace monosl::station {

// One stored result (docs/station.md "The results store").
struct ResultRecord {
  int64_t id = 0;                // given by the store
  std::string module;
  int64_t time_ms = 0;           // when it was measured, ms since 1970 (UTC)
  std::string status;            // the result's status: ok or why not
  std::string verdict;           // pass, fail or none (no tolerances, or not ok)
  nlohmann::json result;         // the whole result object
  std::string sensor_hash;       // SHA-256 of the sensor file measured with
  std::string software_version;  // monosl's version
  std::string frame_name;        // what it was measured from ("sim:gapflush#3", "upload:part.png")
  std::string frame_file;        // the kept frame, relative to the data folder; empty when not kept
  std::string overlay_file;      // the overlay's file in its module's overlay folder; empty when none was kept
};

struct ResultQuery {
  std::string module;    // empty: every module
  int64_t since_ms = 0;  // only results measured at or after this time
  int64_t after_id = 0;  // only results with a larger id
  int limit = 100;       // the newest this many, 1…10000
};

// Where results are kept: one transaction per result, so a result the store
// has acknowledged survives the process being killed.
class ResultsStore {
 public:
  virtual ~ResultsStore() = default;
  // Stores the record (its id is ignored) and returns the id it was given.
  virtual int64_t Insert(const ResultRecord& record) = 0;
  virtual std::optional<ResultRecord> Get(int64_t id) = 0;
  // Newest first.
  virtual std::vector<ResultRecord> Query(const ResultQuery& query) = 0;
  virtual int64_t Count() = 0;
  virtual int SchemaVersion() = 0;
  // "ok", or what is wrong with the stored data.
  virtual std::string IntegrityCheck() = 0;
  virtual std::string description() const = 0;
};

// The store named by `db`: a postgresql:// (or postgres://) URI, else an
// SQLite file (made with its folder when missing). Brings the schema up to
// date. Throws monosl::Error naming the store and the problem.
std::unique_ptr<ResultsStore> OpenResultsStore(const std::string& db);
std::unique_ptr<ResultsStore> OpenSqliteStore(const std::string& path);
std::unique_ptr<ResultsStore> OpenPostgresStore(const std::string& uri);

// The schema's steps, oldest first; a store at version N runs steps N+1….
// SQLite and PostgreSQL hold the same tables and columns.
struct SchemaStep {
  int version;
  const char* sqlite;
  const char* postgres;
};
const std::vector<SchemaStep>& SchemaSteps();

}  // namespace monosl::station
