#include "cli_util.h"

#include <filesystem>
#include <fstream>
#include <iostream>
#include <sstream>

#include "monosl/core/error.h"
#include "monosl/core/sensor_design.h"
#include "monosl/core/file_checks.h"
#include "monosl/core/sensor_file.h"

namespace monosl::cli {

Sensor LoadSensorArgument(const std::string& path_or_name) {
  if (!std::filesystem::is_regular_file(path_or_name) && IsBuiltinSensor(path_or_name)) return BuiltinSensor(path_or_name);
  std::vector<std::string> warnings;
  Sensor sensor = LoadSensor(path_or_name, &warnings);
  PrintWarnings(warnings);
  return sensor;
}

void PrintWarnings(const std::vector<std::string>& warnings) {
  for (const std::string& w : warnings) std::cerr << "monosl: warning: " << w << "\n";
}

void PrintJson(const nlohmann::json& value) { std::cout << value.dump() << std::endl; }

nlohmann::json ReadTruthFile(const std::string& path) {
  RequireInputFile(path, "truth file", kMaxStructuredBytes);
  std::ifstream in(path);
  if (!in) throw Error(path + ": cannot read the truth file");
  try {
    return nlohmann::json::parse(in);
  } catch (const std::exception& e) {
    throw Error(path + ": not a JSON truth file (" + std::string(e.what()) + ")");
  }
}


}  // namespace monosl::cli
