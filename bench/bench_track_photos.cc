// Tracking on the second image model (testing/photo_composite): a yellow
// ball moving over a real photograph with coloured clutter and still balls
// of other colours, four full occlusions of 6–12 frames by a grey board
// sweeping across it, and by kind: dimming to 35 % under a blue cast for 50
// frames; a flat disc turning away (axis ratio 1 → 0.55 → 1); a lookalike
// (the target's hue turned by 10–20°) passing through where the target is
// hidden during an occlusion, and another crossing its path; all together.
// 150 frames each, moving objects motion-blurred. Hits: the centre within
// 5 px in frames with at least half the rim in view. The worst outcome is a
// frame reported on another object as the target; frames reported more
// than three target radii off are counted too.
//   build/bench/bench_track_photos [--sequences N=4] [--first SEED=1] [--photos DIR] [--kind TEXT] [--fusion] [--explain]
//                                  [--cli PROGRAM] [--write DIR=build/track_photos]
// --fusion runs monosl's fusion alone; --kind only the kinds whose name holds TEXT; --explain lists
// the frames it reports off the target;
// --cli also runs another monosl program's `track --json` on the same frames
// (written to DIR for it).
#include <opencv2/core/utility.hpp>
#include <opencv2/imgcodecs.hpp>
#include <cstdio>
#include <filesystem>
#include <string>
#include <vector>

#include "monosl/core/error.h"
#include "monosl/testing/photo_composite.h"
#include "photo_backgrounds.h"
#include "sweep_support.h"
#include "track_scoring.h"

using namespace monosl;
using json = nlohmann::json;

namespace {

struct Arguments {
  int sequences = 4;
  uint64_t first = 1;
  std::string photos = testing::OpenCvSamplePhotoFolder();
  std::string kind, cli, write;
  bool fusion_only = false;
};

Arguments Parse(int argc, char** argv) {
  Arguments a;
  for (int i = 1; i < argc; ++i) {
    const std::string arg = argv[i];
    auto value = [&] { return bench::OptionValue(argc, argv, &i); };
    if (arg == "--sequences") {
      a.sequences = std::stoi(value());
    } else if (arg == "--first") {
      a.first = std::stoull(value());
    } else if (arg == "--photos") {
      a.photos = value();
    } else if (arg == "--kind") {
      a.kind = value();
    } else if (arg == "--fusion") {
      a.fusion_only = true;
    } else if (arg == "--explain") {
      bench::explain = true;
    } else if (arg == "--cli") {
      a.cli = value();
    } else if (arg == "--write") {
      a.write = value();
    } else {
      throw Error("unknown argument " + arg + " (see the comment at the top of bench/bench_track_photos.cc)");
    }
  }
  if (a.sequences < 1) throw Error("--sequences must be at least 1");
  if (!a.cli.empty() && a.write.empty()) a.write = "build/track_photos";
  return a;
}

struct Kind {
  const char* name;
  testing::CompositeSequenceOptions options;
};

std::vector<Kind> Kinds() {
  std::vector<Kind> kinds;
  testing::CompositeSequenceOptions o;
  kinds.push_back({"occlusions and clutter", o});
  o.dimming = true;
  kinds.push_back({"dimmed to 35 %, blue cast", o});
  o = {};
  o.slant = true;
  kinds.push_back({"disc turning away to 0.55", o});
  o = {};
  o.takeover = true;
  o.lookalikes = 1;
  kinds.push_back({"lookalike where it is hidden", o});
  o.dimming = o.slant = true;
  kinds.push_back({"all of them", o});
  return kinds;
}

// Another monosl program's `track --init x,y,r --json` on frames written to a folder.
std::vector<bench::Position> OtherProgram(const std::string& program, const std::string& folder, const testing::CompositeSequence& s) {
  bench::FreshFolder(folder);
  std::string files;
  for (size_t k = 0; k < s.frames.size(); ++k) {
    char name[32];
    std::snprintf(name, sizeof name, "/frame_%04zu.png", k);
    cv::imwrite(folder + name, s.frames[k]);
    files += " '" + folder + name + "'";
  }
  const json& f0 = s.truth["frames"][0];
  char init[96];
  std::snprintf(init, sizeof init, "%.3f,%.3f,%.3f", f0["x"].get<double>(), f0["y"].get<double>(), f0["r"].get<double>());
  const std::string text = bench::CommandOutput(program + " track --json --init " + init + files);
  std::vector<bench::Position> positions;
  size_t at = 0;
  while (at < text.size()) {
    const size_t end = std::min(text.find('\n', at), text.size());
    const json j = json::parse(text.substr(at, end - at), nullptr, false);
    at = end + 1;
    if (!j.is_object()) continue;
    if (j.value("frame", -1) == 0) continue;  // the tracker was given frame 0
    const bool found = j.value("found", false);
    positions.push_back({found, found ? Eigen::Vector2d(j["x"].get<double>(), j["y"].get<double>()) : Eigen::Vector2d(0, 0)});
  }
  return positions;
}

void Print(const char* kind, const std::string& method, bench::Outcome o, bool timed) {
  std::string re;
  for (int r : o.reacquire) re += (re.empty() ? "" : ",") + (r < 0 ? std::string("never") : std::to_string(r));
  if (re.size() > 34) re = re.substr(0, 31) + "…";
  std::printf("%-30s %-36s | %5.1f %% (%4d/%4d) | %4d (%3d)      | %4d      | %-34s | ", kind, method.c_str(), 100.0 * o.hits / std::max(1, o.visible),
              o.hits, o.visible, o.on_other, o.longest_other, o.far, re.c_str());
  if (timed) {
    std::printf("%6.3f\n", o.MsPerFrame());
  } else {
    std::printf("     –\n");
  }
  std::fflush(stdout);
}

}  // namespace

int main(int argc, char** argv) {
  try {
    const Arguments a = Parse(argc, argv);
    cv::setNumThreads(1);
    const std::vector<cv::Mat> photos = bench::LoadBackgroundPhotos(a.photos);
    std::printf("150-frame 640×480 sequences composited onto %zu real photographs, %d of each kind (seeds %llu–%llu), one thread; "
                "hits: centre within %.0f px in frames with ≥ half the rim in view\n\n",
                photos.size(), a.sequences, static_cast<unsigned long long>(a.first),
                static_cast<unsigned long long>(a.first + a.sequences - 1), bench::kHitPx);
    std::printf("%-30s %-36s | hits               | on another (run) | > 3 r off | re-acquired after occlusion (frames) | ms/frame\n",
                "sequence", "method");
    bench::Outcome fusion_all;
    for (const Kind& kind : Kinds()) {
      if (!a.kind.empty() && std::string(kind.name).find(a.kind) == std::string::npos) continue;
      std::vector<bench::Method> methods = {bench::Ours("fusion (monosl)", true, true), bench::CamShift()};
      if (a.fusion_only) methods.resize(1);
      std::vector<bench::Outcome> totals(methods.size() + 1);
      for (int q = 0; q < a.sequences; ++q) {
        const uint64_t seed = a.first + q;
        const testing::CompositeSequence s = testing::ComposeSequence(photos[(seed * 7) % photos.size()], kind.options, seed);
        std::vector<int> ends;
        for (const json& span : s.truth["occlusions"]) ends.push_back(span[1].get<int>() + 1);
        for (size_t m = 0; m < methods.size(); ++m) totals[m].Add(bench::Run(methods[m], s.frames, s.truth, ends));
        if (!a.cli.empty()) totals.back().Add(bench::Score(OtherProgram(a.cli, a.write, s), s.truth, ends));
      }
      for (size_t m = 0; m < methods.size(); ++m) Print(kind.name, methods[m].name, totals[m], true);
      if (!a.cli.empty()) Print(kind.name, a.cli, totals.back(), false);
      fusion_all.Add(totals[0]);
      std::printf("\n");
    }
    std::printf("fusion over all sequences: %.1f %% hits, %d frames on another object, %d more than 3 r off; %.3f ms/frame = %.0f frames/s\n",
                100.0 * fusion_all.hits / std::max(1, fusion_all.visible), fusion_all.on_other, fusion_all.far, fusion_all.MsPerFrame(),
                1000.0 / fusion_all.MsPerFrame());
    std::printf("targets: hits ≥ 95 %% in every kind, no frame on another object, ≥ 500 frames/s\n");
  } catch (const std::exception& e) {
    std::fprintf(stderr, "bench_track_photos: %s\n", e.what());
    return 2;
  }
  return 0;
}
