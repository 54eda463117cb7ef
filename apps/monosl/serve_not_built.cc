// `monosl serve` in a build without the station (MONOSL_WITH_STATION off):
// whatever it is given, it says in one line that this monosl has none.
#include <string>

#include "cli_util.h"
#include "monosl/core/build_parts.h"

namespace monosl::cli {

void AddServeCommand(CLI::App& app) {
  const build::Part& station = build::PartNamed("station");
  CLI::App* command = app.add_subcommand("serve", std::string("Run a measurement station (not in this build: ") + station.why_not + ")");
  command->prefix_command();  // its options are the station's, which this build cannot take
  command->callback([] { build::RequirePart("station"); });
}

}  // namespace monosl::cli
