#pragma once

#include <cstdint>
#include <string>

namespace monosl::station {

// Milliseconds since 1970 as ISO 8601 UTC ("2026-12-16T10:02:03.125Z"), and back (throws monosl::Error).
std::string IsoTime(int64_t time_ms);
int64_t ParseIsoTime(const std::string& text);

}  // namespace monosl::station
