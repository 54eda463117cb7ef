#include "cli_util.h"

#include <filesystem>
#include <fstream>
#include <iostream>
#include <sstream>

#include "monosl/core/error.h"
#include "monosl/core/json_parsing.h"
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
  const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  return ParseJsonText(text, path);
}

namespace {

const nlohmann::json& TruthValue(const nlohmann::json& object, const std::string& key, const std::string& where) {
  if (!object.is_object() || !object.contains(key)) throw Error(where + ": the truth has no " + key);
  return object[key];
}

}  // namespace

double TruthNumber(const nlohmann::json& object, const std::string& key, const std::string& where) {
  const nlohmann::json& value = TruthValue(object, key, where);
  if (!value.is_number()) throw Error(where + ": " + key + " must be a number, got " + value.dump());
  return value.get<double>();
}

bool TruthFlag(const nlohmann::json& object, const std::string& key, const std::string& where) {
  const nlohmann::json& value = TruthValue(object, key, where);
  if (!value.is_boolean()) throw Error(where + ": " + key + " must be true or false, got " + value.dump());
  return value.get<bool>();
}

}  // namespace monosl::cli
