// monosl camera — the live cameras Aravis sees (GigE Vision, USB3 Vision).
#include <cstdio>
#include <memory>

#include "cli_util.h"
#include "monosl/acquire/aravis_source.h"

namespace monosl::cli {

void AddCameraCommand(CLI::App& app) {
  CLI::App* camera = app.add_subcommand("camera", "Live cameras: list what Aravis sees (measure one with --source aravis:ID)");
  camera->require_subcommand(1);
  auto fake = std::make_shared<bool>(false);
  auto json = std::make_shared<bool>(false);
  CLI::App* list = camera->add_subcommand("list", "List the GigE Vision and USB3 Vision cameras");
  list->add_flag("--fake", *fake, "include Aravis's in-process fake camera (Fake_1)");
  list->add_flag("--json", *json, "print one JSON line per camera");
  list->callback([fake, json] {
    const std::vector<acquire::CameraInfo> cameras = acquire::ListCameras(*fake);
    for (const acquire::CameraInfo& c : cameras) {
      if (*json) {
        PrintJson({{"id", c.id}, {"vendor", c.vendor}, {"model", c.model}, {"serial", c.serial}, {"protocol", c.protocol},
                   {"address", c.address}, {"source", "aravis:" + c.id}});
      } else {
        std::printf("aravis:%-28s %s %s, serial %s, %s %s\n", c.id.c_str(), c.vendor.c_str(), c.model.c_str(), c.serial.c_str(),
                    c.protocol.c_str(), c.address.c_str());
      }
    }
    if (cameras.empty() && !*json) std::printf("no camera found (--fake lists Aravis's fake camera)\n");
  });
}

}  // namespace monosl::cli
