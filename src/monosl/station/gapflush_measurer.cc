// A gap & flush module: the gauge of gapflush/, frame by frame or combined.
#include <map>

#include "monosl/gapflush/gauge.h"
#include "monosl/io/gapflush_output.h"
#include "monosl/io/overlay.h"
#include "monosl/station/measurer.h"

namespace monosl::station {
namespace {

class GapFlushMeasurer : public Measurer {
 public:
  GapFlushMeasurer(const ModuleConfig& config, const Sensor& sensor) : sensor_(sensor) {
    options_.reference = config.reference == "right" ? gapflush::ReferenceSide::kRight : gapflush::ReferenceSide::kLeft;
    if (config.edge_radius_mm > 0) {
      options_.edge = gapflush::EdgeModel::kRadius;
      options_.edge_radius_mm = config.edge_radius_mm;
    }
    GaugeFor(BayerPattern::kNone);  // checks the options now, not at the first frame
  }

  Measurement Measure(const acquire::Frame& frame) override {
    const gapflush::GapFlushResult r = GaugeFor(frame.bayer).Measure(frame.image, frame.background);
    Measurement m{io::GapFlushToJson(r), InRange(r), io::OverlayCanvas(frame.image), r};
    io::DrawGapFlush(&m.overlay, r);
    return m;
  }

  Measurement Combine(const std::vector<acquire::Frame>& /*frames*/, const std::vector<Measurement>& parts) override {
    std::vector<gapflush::GapFlushResult> results;
    for (const Measurement& part : parts) results.push_back(std::any_cast<gapflush::GapFlushResult>(part.raw));
    const gapflush::GapFlushResult r = GaugeFor(BayerPattern::kNone).Combine(results);
    return Measurement{io::GapFlushToJson(r), InRange(r), parts.back().overlay.clone(), r};
  }

  std::vector<std::string> ValueNames() const override { return {"gap_mm", "flush_mm"}; }

 private:
  static bool InRange(const gapflush::GapFlushResult& r) {
    using S = gapflush::GapFlushStatus;
    return r.status != S::kNoStripes && r.status != S::kNoJoint && r.status != S::kOutOfRange;
  }

  // A gauge per Bayer layout: a camera's raw frames carry theirs.
  const gapflush::GapFlushGauge& GaugeFor(BayerPattern bayer) {
    std::unique_ptr<gapflush::GapFlushGauge>& gauge = gauges_[bayer];
    if (!gauge) {
      gapflush::GapFlushOptions options = options_;
      if (bayer != BayerPattern::kNone) options.stripes.bayer = bayer;
      gauge = std::make_unique<gapflush::GapFlushGauge>(sensor_, options);
    }
    return *gauge;
  }

  Sensor sensor_;  // the gauges hold a reference to it
  gapflush::GapFlushOptions options_;
  std::map<BayerPattern, std::unique_ptr<gapflush::GapFlushGauge>> gauges_;
};

}  // namespace

std::unique_ptr<Measurer> MakeGapFlushMeasurer(const ModuleConfig& config, const Sensor& sensor) {
  return std::make_unique<GapFlushMeasurer>(config, sensor);
}

}  // namespace monosl::station
