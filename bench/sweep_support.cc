#include "sweep_support.h"

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <memory>

#include "monosl/core/error.h"

namespace monosl::bench {

std::string Number(double v) {
  char text[32];
  std::snprintf(text, sizeof text, "%.4g", v);
  return text;
}

std::string Slurp(const std::string& path) {
  std::ifstream in(path);
  return std::string(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
}

bool IsCached(const std::string& folder, int format_version, uint64_t seed) {
  const std::string path = folder + "/truth.json";
  if (!std::filesystem::exists(path)) return false;
  const nlohmann::json cached = nlohmann::json::parse(Slurp(path), nullptr, false);
  return !cached.is_discarded() && cached.value("format_version", 0) == format_version && cached.value("frame_seed", uint64_t{0}) == seed;
}

void FreshFolder(const std::string& folder) {
  std::filesystem::remove_all(folder);
  std::filesystem::create_directories(folder);
}

std::string CommandOutput(const std::string& command) {
  const std::string quiet = command + " 2>/dev/null";
  std::unique_ptr<FILE, int (*)(FILE*)> pipe(popen(quiet.c_str(), "r"), pclose);
  std::string text;
  char buffer[4096];
  while (pipe && fgets(buffer, sizeof buffer, pipe.get())) text += buffer;
  return text;
}

double Value(const nlohmann::json& j, const char* key) {
  return j.contains(key) && j[key].is_number() ? j[key].get<double>() : NAN;
}

std::string OptionValue(int argc, char** argv, int* i) {
  if (*i + 1 >= argc) throw Error(std::string(argv[*i]) + " needs a value");
  return argv[++*i];
}

}  // namespace monosl::bench
