// Live cameras in a build without Aravis (MONOSL_WITH_ARAVIS off): listing
// or opening one says in one line that this monosl cannot.
#include "monosl/acquire/aravis_source.h"
#include "monosl/core/build_parts.h"

namespace monosl::acquire {

std::vector<CameraInfo> ListCameras(bool) {
  build::RequirePart("aravis");
  return {};
}

std::unique_ptr<FrameSource> OpenAravisCamera(const std::string&) {
  build::RequirePart("aravis");
  return nullptr;
}

}  // namespace monosl::acquire
