#pragma once

#include <memory>
#include <string>
#include <vector>

#include "monosl/acquire/frame_source.h"

namespace monosl::acquire {

// A camera Aravis can open.
struct CameraInfo {
  std::string id;  // what aravis:<id> takes
  std::string vendor, model, serial, protocol, address;
};

// The cameras on every interface (GigE Vision, USB3 Vision); with
// `include_fake`, Aravis's in-process fake camera too.
std::vector<CameraInfo> ListCameras(bool include_fake);

// Opens `device[?setting=value&…]` (the part of an aravis: URI after the
// colon) and starts acquisition. Settings (docs/formats.md "Frame sources"):
// exposure (µs), gain, fps, roi=x,y,w,h, format (Mono8, Mono10, Mono12,
// Mono16, BayerRG8 … BayerGB16, RGB8), buffers (the pool, 2…256), timeout
// (s without a frame before the stream is declared dead); for the fake
// camera, fill=FOLDER plays that folder's images in a loop instead of its
// test pattern. Frames view the camera's buffers without a copy (RGB8 is
// turned into OpenCV's BGR order, one copy); no frame is allocated in the
// stream.
std::unique_ptr<FrameSource> OpenAravisCamera(const std::string& device_and_settings);

}  // namespace monosl::acquire
