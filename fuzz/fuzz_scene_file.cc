// Scene files (YAML or JSON) for the simulator: a scene or one monosl::Error.
#include "fuzz_input_file.h"
#include "monosl/core/error.h"
#include "monosl/sim/scene_file.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const bool json = size > 0 && data[0] == '{';
  const std::string path = monosl::fuzz::WriteInput(data, size, json ? ".json" : ".yaml");
  try {
    nlohmann::json truth;
    monosl::sim::LoadSceneFile(path, &truth);
  } catch (const monosl::Error&) {
  }
  return 0;
}
