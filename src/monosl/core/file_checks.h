#pragma once

#include <cstdint>
#include <string>
#include <vector>

namespace monosl {

// Largest files read: images and videos, and the structured files (YAML,
// JSON, CSV) that are parsed whole.
inline constexpr uintmax_t kMaxImageBytes = uintmax_t{1} << 30;
inline constexpr uintmax_t kMaxStructuredBytes = uintmax_t{16} << 20;
// The largest frame monosl's buffers are made for: 2^28 pixels (a 16384 × 16384 sensor).
inline constexpr long long kMaxImagePixels = 1LL << 28;

// Checks that `path` names a regular file of at most `max_bytes` — not a
// folder, a FIFO or a device, which would block a read or mean nothing.
// Throws monosl::Error naming the path, `what` it should be, and the problem.
void RequireInputFile(const std::string& path, const std::string& what, uintmax_t max_bytes);

// Checks a structured file's text before it is parsed: nesting at most 64
// deep, in brackets or by indentation. Throws monosl::Error naming `where`.
void RequireShallowText(const std::string& text, const std::string& where);

// Checks that an output file is none of the inputs (which it would
// overwrite) and that its folder exists. `option` names it in the message.
void RequireOutputPath(const std::string& output, const std::vector<std::string>& inputs, const std::string& option);

// Makes an output folder (and its parents) unless it exists; throws
// monosl::Error naming `option` when it is a file or cannot be made.
void PrepareOutputFolder(const std::string& folder, const std::string& option);

}  // namespace monosl
