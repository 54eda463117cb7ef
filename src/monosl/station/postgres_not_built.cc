// The PostgreSQL store in a build without it (MONOSL_WITH_POSTGRES off): a
// postgresql:// store is refused in one line that says so.
#include "monosl/core/build_parts.h"
#include "monosl/station/results_store.h"

namespace monosl::station {

std::unique_ptr<ResultsStore> OpenPostgresStore(const std::string&) {
  build::RequirePart("postgres");
  return nullptr;
}

}  // namespace monosl::station
