// A gap & flush module: the gauge of gapflush/, frame by frame or combined.
#include "monosl/gapflush/gauge.h"
#include "monosl/io/gapflush_output.h"
#include "monosl/io/overlay.h"
#include "monosl/station/measurer.h"

namespace monosl::station {
namespace {

class GapFlushMeasurer : public Measurer {
 public:
  GapFlushMeasurer(const ModuleConfig& config, const Sensor& sensor, bool judge) : sensor_(sensor), gauges_(sensor_, OptionsOf(config, judge)) {}

  Measurement Measure(const acquire::Frame& frame) override {
    const gapflush::GapFlushResult r = gauges_.For(frame.bayer).Measure(frame.image, frame.background);
    Measurement m{io::GapFlushToJson(r), gapflush::TargetInRange(r), io::OverlayCanvas(frame.image), r};
    io::DrawGapFlush(&m.overlay, r);
    return m;
  }

  Measurement Combine(const std::vector<acquire::Frame>& /*frames*/, const std::vector<Measurement>& parts) override {
    std::vector<gapflush::GapFlushResult> results;
    for (const Measurement& part : parts) results.push_back(std::any_cast<gapflush::GapFlushResult>(part.raw));
    const gapflush::GapFlushResult r = gauges_.For(BayerPattern::kNone).Combine(results);
    return Measurement{io::GapFlushToJson(r), gapflush::TargetInRange(r), parts.back().overlay.clone(), r};
  }

  std::vector<std::string> ValueNames() const override { return {"gap_mm", "flush_mm"}; }

 private:
  static gapflush::GapFlushOptions OptionsOf(const ModuleConfig& config, bool judge) {
    gapflush::GapFlushOptions options;
    for (const ToleranceBand& band : judge ? config.tolerances : std::vector<ToleranceBand>()) {
      const gapflush::Tolerance tolerance{band.nominal, band.tolerance};
      if (band.value == "gap_mm") options.gap_tolerance = tolerance;
      if (band.value == "flush_mm") options.flush_tolerance = tolerance;
    }
    options.reference = config.reference;
    if (config.edge_radius_mm > 0) {
      options.edge = gapflush::EdgeModel::kRadius;
      options.edge_radius_mm = config.edge_radius_mm;
    }
    return options;
  }

  Sensor sensor_;  // the gauges hold a reference to it
  gapflush::GaugesByBayer gauges_;
};

}  // namespace

std::unique_ptr<Measurer> MakeGapFlushMeasurer(const ModuleConfig& config, const Sensor& sensor, bool judge) {
  return std::make_unique<GapFlushMeasurer>(config, sensor, judge);
}

}  // namespace monosl::station
