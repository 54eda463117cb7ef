#pragma once

#include <nlohmann/json.hpp>
#include <string>

#include "monosl/sim/scene.h"

namespace monosl::sim {

// Reads a scene description (YAML or JSON, docs/formats.md "Scene files").
// Throws monosl::Error naming the file, the entry and the problem.
Scene LoadSceneFile(const std::string& path, nlohmann::json* truth = nullptr);
Scene SceneFromJson(const nlohmann::json& description, const std::string& where);

// A YAML document as JSON (numbers, strings, booleans, lists, maps).
nlohmann::json LoadYamlOrJson(const std::string& path);

}  // namespace monosl::sim
