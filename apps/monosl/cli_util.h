#pragma once

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "monosl/core/error.h"
#include "monosl/core/number_parsing.h"
#include "monosl/core/sensor.h"

namespace monosl::cli {

// Loads a sensor file, or a built-in sensor by name ("thesis", "slip") when
// no file of that name exists. Warnings go to stderr.
Sensor LoadSensorArgument(const std::string& path_or_name);

void PrintWarnings(const std::vector<std::string>& warnings);
// One JSON object on a line of its own on stdout.
void PrintJson(const nlohmann::json& value);

// A simulator truth.json; throws monosl::Error naming the file when it
// cannot be read or is not JSON.
nlohmann::json ReadTruthFile(const std::string& path);
// A truth value, or monosl::Error naming `where` (the file and the entry), the key and what it holds instead.
double TruthNumber(const nlohmann::json& object, const std::string& key, const std::string& where);
bool TruthFlag(const nlohmann::json& object, const std::string& key, const std::string& where);

// Registers a subcommand: each cmd_*.cc file provides one of these.
void AddSensorCommand(CLI::App& app);
void AddCameraCommand(CLI::App& app);
void AddServeCommand(CLI::App& app);
void AddTriangulateCommand(CLI::App& app);
void AddSimulateCommand(CLI::App& app);
void AddStripesCommand(CLI::App& app);
void AddGapFlushCommand(CLI::App& app);
void AddSurfaceCommand(CLI::App& app);
void AddCalibrateCommand(CLI::App& app);
void AddSlipCommand(CLI::App& app);
void AddCirclesCommand(CLI::App& app);
void AddTrackCommand(CLI::App& app);

}  // namespace monosl::cli
