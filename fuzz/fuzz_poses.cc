// Pose files (CSV) for fused surface scans: poses or one monosl::Error.
#include <cmath>

#include "fuzz_input_file.h"
#include "monosl/core/error.h"
#include "monosl/surface/poses.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string path = monosl::fuzz::WriteInput(data, size, ".csv");
  try {
    for (const monosl::surface::FramePose& p : monosl::surface::ReadPoses(path)) {
      if (!p.world_from_laser.matrix().allFinite()) __builtin_trap();  // a pose that is read is a pose
    }
  } catch (const monosl::Error&) {
  }
  return 0;
}
