#pragma once

#include <atomic>
#include <memory>
#include <string>
#include <vector>

#include "monosl/acquire/frame.h"

namespace monosl::acquire {

// Frames one by one, from files, a video or a camera. Every command that
// reads a stream of frames reads it through this interface.
class FrameSource {
 public:
  virtual ~FrameSource() = default;
  // The next frame; false at the end of the stream. Throws monosl::Error for
  // a frame that cannot be read or a camera that stops delivering.
  virtual bool Next(Frame* frame) = 0;
  virtual SourceCounts counts() const { return counts_; }
  // A camera delivers frames whether or not they are taken: a stream that
  // falls behind drops frames rather than waiting.
  virtual bool live() const { return false; }
  virtual double frame_rate() const { return 30.0; }  // frames per second the source delivers (files: 30)
  virtual BayerPattern bayer() const { return BayerPattern::kNone; }
  // Switches the laser off for one frame in `n` (through a camera's digital
  // output line) and hands that frame on as the background of the frames
  // after it. Throws monosl::Error for a source that cannot.
  virtual void SwitchLaserEvery(int n);
  virtual std::string description() const = 0;

 protected:
  SourceCounts counts_;
};

// Set (from a signal handler, e.g. Ctrl-C) to end every stream: a source
// waiting for frames (a watched folder) gives up, the stream loops stop.
std::atomic<bool>& StopRequested();

// True for the file extensions read as a video rather than an image.
bool IsVideo(const std::string& path);

// A source named by a URI (docs/formats.md "Frame sources"):
//   dir:FOLDER[?watch=1] the folder's images in name order; watched: then
//                        each new image as it appears, until stopped
//   video:FILE, FILE     a video file (.avi, .mp4, .mkv, .mov, .webm, .mjpeg)
//   sim:SCENE[?…]        the virtual sensor rendering a built-in scene, moving
//   aravis:DEVICE[?…]    a GigE Vision or USB3 Vision camera through Aravis
//                        (aravis:Fake_1 is Aravis's in-process fake camera)
// Throws monosl::Error naming what is wrong with the URI.
std::unique_ptr<FrameSource> OpenSource(const std::string& uri);
// The same URI checked without opening anything (a camera may not be up yet):
// a known kind of source and settings in the form key=value. Throws monosl::Error.
void CheckSourceUri(const std::string& uri);

// Image files in the order given, or one video. With `decode_later` image
// files come as their bytes (Frame::encoded) for a measuring thread to decode.
std::unique_ptr<FrameSource> OpenFiles(const std::vector<std::string>& inputs, bool decode_later = false);

}  // namespace monosl::acquire
