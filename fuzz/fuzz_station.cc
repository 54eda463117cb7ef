// What the station reads from outside: its configuration file, the
// tolerances of a PUT request, the header of an uploaded image, and an
// inspection plan (a file, or the body of POST /api/plans). Each
// gives a value or one monosl::Error. The first byte picks the reader.
#include <string>

#include "monosl/core/error.h"
#include "monosl/core/json_parsing.h"
#include "monosl/station/access.h"
#include "monosl/station/inspection_plan.h"
#include "monosl/station/station_config.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  if (size == 0) return 0;
  const std::string text(reinterpret_cast<const char*>(data) + 1, size - 1);
  try {
    // The upper half of the first byte's values picks the plan reader, so the lower half keeps its readers.
    switch (data[0] >= 0x80 ? 3 : data[0] % 3) {
      case 0:
        monosl::station::ParseStationConfig(text, "station.yaml", "/srv/monosl");
        break;
      case 1:
        monosl::station::ParseTolerances(monosl::ParseJsonText(text, "the request body"), "tolerances");
        break;
      case 2:
        monosl::station::CheckImageUpload(text);
        break;
      default:
        monosl::station::ParsePlan(text, "the plan", "");
        break;
    }
  } catch (const monosl::Error&) {
  }
  return 0;
}
