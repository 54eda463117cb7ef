#include "monosl/station/results_store.h"

namespace monosl::station {

std::unique_ptr<ResultsStore> OpenResultsStore(const std::string& db) {
  if (db.rfind("postgresql://", 0) == 0 || db.rfind("postgres://", 0) == 0) return OpenPostgresStore(db);
  return OpenSqliteStore(db);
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
  };
  return steps;
}

}  // namespace monosl::station
