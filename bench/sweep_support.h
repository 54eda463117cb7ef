#pragma once

// What the sweep benchmarks share: seeded draws, a folder cache of rendered
// frames, and running another monosl program to compare with.
#include <algorithm>
#include <cstdint>
#include <nlohmann/json.hpp>
#include <string>

#include "monosl/sim/random.h"

namespace monosl::bench {

// Uniform draws from one seeded stream.
class Draw {
 public:
  Draw(uint64_t seed, uint64_t stream) : random_(seed, stream) {}
  double Uniform(double low, double high) { return low + (high - low) * random_.Uniform(); }
  int Integer(int low, int high) { return std::min(high, low + static_cast<int>(random_.Uniform() * (high - low + 1))); }
  bool Chance(double p) { return random_.Uniform() < p; }

 private:
  sim::Random random_;
};

// A number as a scene parameter ("%.4g").
std::string Number(double v);

std::string Slurp(const std::string& path);

// True when `folder`/truth.json holds a frame of this format version and seed:
// then it need not be rendered again.
bool IsCached(const std::string& folder, int format_version, uint64_t seed);

// Empties `folder` for a new frame (no file of an earlier one may stay behind).
void FreshFolder(const std::string& folder);

// What a shell command prints on stdout (its stderr is dropped).
std::string CommandOutput(const std::string& command);

// The value after the option argv[*i] (and *i moved onto it); throws
// monosl::Error when the command line ends first.
std::string OptionValue(int argc, char** argv, int* i);

// A JSON value as a number, NaN when missing or not a number.
double Value(const nlohmann::json& j, const char* key);

}  // namespace monosl::bench
