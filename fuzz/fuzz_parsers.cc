// The strict number parsers, JSON text (truth files, JSON scenes) and the
// frame-source URIs: a value or one
// monosl::Error. URIs are only parsed (and dir: and sim: sources opened
// where the text names one); no camera is opened.
#include <cmath>
#include <string>

#include "monosl/acquire/uri.h"
#include "monosl/core/error.h"
#include "monosl/core/json_parsing.h"
#include "monosl/core/number_parsing.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  try {
    const double v = monosl::ParseNumber(text, "fuzz");
    if (!std::isfinite(v)) __builtin_trap();  // the strict parser never returns inf or NaN
  } catch (const monosl::Error&) {
  }
  try {
    for (double v : monosl::ParseNumberList(text, "fuzz")) {
      if (!std::isfinite(v)) __builtin_trap();
    }
  } catch (const monosl::Error&) {
  }
  try {
    monosl::ParseInteger(text, "fuzz");
  } catch (const monosl::Error&) {
  }
  try {
    monosl::ParseJsonText(text, "fuzz.json");
  } catch (const monosl::Error&) {
  }
  try {
    const monosl::acquire::SourceUri uri = monosl::acquire::ParseSourceUri("fuzz", text);
    for (const auto& [key, value] : uri.settings) {
      if (key.empty()) __builtin_trap();  // every setting has a name
    }
  } catch (const monosl::Error&) {
  }
  return 0;
}
