#pragma once

#include <nlohmann/json.hpp>
#include <string>

#include "monosl/sim/scene.h"

namespace monosl::sim {

// Reads a scene description (YAML or JSON told by the content, docs/formats.md
// "Scene files"). Throws monosl::Error naming the file, the entry and the
// problem; a key the format does not have is an error too.
Scene LoadSceneFile(const std::string& path, nlohmann::json* truth = nullptr);
Scene SceneFromJson(const nlohmann::json& description, const std::string& where);

}  // namespace monosl::sim
