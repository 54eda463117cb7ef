// Circular object tracking on simulated 640×480 sequences (thesis 3.3): a
// yellow disc moving over clutter and circles of other colours, with full
// occlusions, a drastic illumination change and a viewpoint change that
// flattens it to an ellipse; then lookalikes (discs of the target's colour
// family and size) crossing its path, the target turned to an ellipse of
// 0.5 among them, dimmed to 0.3 under a colour cast, and moving up to 40 px
// a frame with motion blur. Fusion of colour and shape against colour only
// (OpenCV's CamShift, as in its demo) and shape only, same frames. Besides
// the hits: the longest run of frames in which a tracker reports a position
// on another object (a distractor or lookalike) as the target, and those
// reported more than three target radii away.
//   build/bench/bench_track [frames=300] [--fusion] [--kind TEXT]
// --fusion runs monosl's fusion alone; --kind only the sequences whose name holds TEXT.
#include <opencv2/core/utility.hpp>
#include <cstdio>
#include <cstdlib>
#include <map>
#include <string>

#include "monosl/sim/flat_scenes.h"
#include "track_scoring.h"

using namespace monosl;

using bench::CamShift;
using bench::Method;
using bench::Ours;
using bench::Outcome;

int main(int argc, char** argv) {
  int frames = 300;
  bool fusion_only = false;
  std::string kind;
  for (int i = 1; i < argc; ++i) {
    const std::string arg = argv[i];
    if (arg == "--fusion") {
      fusion_only = true;
    } else if (arg == "--kind" && i + 1 < argc) {
      kind = argv[++i];
    } else if (std::atoi(arg.c_str()) > 0) {
      frames = std::atoi(arg.c_str());
    } else {
      std::fprintf(stderr, "bench_track: unknown argument %s (see the comment at the top of bench/bench_track.cc)\n", arg.c_str());
      return 2;
    }
  }
  cv::setNumThreads(1);
  struct Sequence {
    const char* name;
    std::map<std::string, std::string> parameters;
  };
  const std::vector<Sequence> sequences = {
      {"occlusions and clutter", {{"illumination", ""}, {"viewpoint", ""}}},
      {"drastic illumination change", {{"occlusions", ""}, {"viewpoint", ""}}},
      {"viewpoint change (ellipse 0.45)", {{"occlusions", ""}, {"illumination", ""}}},
      {"all of them", {}},
      {"lookalikes crossing", {{"occlusions", ""}, {"illumination", ""}, {"viewpoint", ""}, {"lookalikes", "3"}}},
      {"ellipse 0.5 among lookalikes", {{"occlusions", ""}, {"illumination", ""}, {"viewpoint", "90:120:0.5"}, {"lookalikes", "2"}}},
      {"dimmed to 0.3, colour cast", {{"occlusions", ""}, {"viewpoint", ""}, {"illumination", "90:120:0.3"}}},
      {"40 px a frame, motion blur", {{"occlusions", ""}, {"illumination", ""}, {"viewpoint", ""}, {"speed", "8"}, {"motion_blur", "0.5"}}},
      {"lookalikes, occlusions, dimming", {{"viewpoint", ""}, {"lookalikes", "2"}, {"illumination", "110:45:0.3"}}},
  };
  std::printf("%d-frame 640×480 sequences (ball_sequence, seeds 21–23 of each kind), one thread; hits: centre within %.0f px in frames "
              "with ≥ half the rim in view\n\n", frames, bench::kHitPx);
  std::printf("%-32s %-36s | hits              | on another (longest) | > 3 r off | re-acquired after occlusion (frames) | ms/frame\n",
              "sequence", "method");
  double fusion_ms = 0;
  int fusion_frames = 0;
  const std::vector<uint64_t> seeds = {21, 22, 23};
  for (const Sequence& q : sequences) {
    if (!kind.empty() && std::string(q.name).find(kind) == std::string::npos) continue;
    std::map<std::string, std::string> p = q.parameters;
    p["frames"] = std::to_string(frames);
    std::vector<int> ends;
    const std::string occlusions = p.count("occlusions") ? p["occlusions"] : "60:15,200:12";
    for (size_t at = 0; at < occlusions.size();) {
      const size_t comma = std::min(occlusions.find(',', at), occlusions.size());
      const std::string item = occlusions.substr(at, comma - at);
      const size_t colon = item.find(':');
      if (colon != std::string::npos) {
        const int end = std::stoi(item.substr(0, colon)) + std::stoi(item.substr(colon + 1));
        if (end < frames) ends.push_back(end);
      }
      at = comma + 1;
    }
    std::vector<Method> methods = {Ours("fusion (monosl)", true, true), CamShift(), Ours("shape only (monosl CCDA)", false, true),
                                   Ours("colour only (monosl, with recovery)", true, false)};
    if (fusion_only) methods.resize(1);
    std::vector<Outcome> totals(methods.size());
    for (uint64_t seed : seeds) {
      const sim::FlatSimulation s = sim::BuildFlatScene("ball_sequence", p, seed);
      for (size_t m = 0; m < methods.size(); ++m) totals[m].Add(bench::Run(methods[m], s.images, s.truth, ends));
    }
    for (size_t m = 0; m < methods.size(); ++m) {
      Outcome& o = totals[m];
      std::string re;
      for (int r : o.reacquire) re += (re.empty() ? "" : ", ") + (r < 0 ? std::string("never") : std::to_string(r));
      if (re.empty()) re = "–";
      std::printf("%-32s %-36s | %5.1f %% (%3d/%3d) | %4d (%4d)          | %4d      | %-36s | %6.3f\n", q.name, methods[m].name,
                  100.0 * o.hits / std::max(1, o.visible), o.hits, o.visible, o.on_other, o.longest_other, o.far, re.c_str(), o.MsPerFrame());
      std::fflush(stdout);
      if (m == 0) {
        fusion_ms += o.total_ms;
        fusion_frames += o.frames;
      }
    }
    std::printf("\n");
  }
  std::printf("fusion speed over all sequences: %.3f ms/frame = %.0f frames/s (target ≥ 500)\n", fusion_ms / fusion_frames,
              1000.0 * fusion_frames / fusion_ms);
  std::printf("targets: hits ≥ 95 %% in every kind; no frame reported on another object\n");
  return 0;
}
