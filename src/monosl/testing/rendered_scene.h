#pragma once

// Rendered scenes with their stripe truth, and
// the comparison of extracted pieces with it.
#include <map>
#include <string>

#include "monosl/sim/builtin_scenes.h"
#include "monosl/sim/renderer.h"
#include "monosl/sim/stripe_truth.h"
#include "monosl/testing/test_sensors.h"
#include "monosl/stripe/stripe_types.h"

namespace monosl::testing {

struct RenderedScene {
  sim::SimulationCase simulation;
  sim::RenderedFrame frame;
  std::vector<sim::TruthPiece> truth;
};

inline RenderedScene RenderScene(const Sensor& sensor, const std::string& name,
                                 const std::map<std::string, std::string>& parameters,
                                 const sim::RenderOptions& options = sim::RenderOptions(), uint64_t seed = 1) {
  RenderedScene r;
  r.simulation = sim::BuildBuiltinScene(name, sensor, parameters);
  r.frame = sim::Renderer(sensor, r.simulation.views[0].scene, options).Render(seed, true);
  r.truth = sim::TraceStripes(sensor, r.simulation.views[0].scene);
  return r;
}

// The truth piece an extracted piece lies on (same plane, same place), or null.
inline const sim::TruthPiece* TruthFor(const stripe::StripePiece& piece, const std::vector<sim::TruthPiece>& truth, int plane) {
  const Eigen::Vector2d mid = piece.points[piece.points.size() / 2].pixel;
  for (const sim::TruthPiece& t : truth) {
    if (t.plane != plane) continue;
    for (size_t i = 1; i < t.points.size(); ++i) {
      const Eigen::Vector2d a = t.points[i - 1].pixel, b = t.points[i].pixel;
      if (mid.x() >= std::min(a.x(), b.x()) && mid.x() <= std::max(a.x(), b.x())) {
        const double y = a.y() + (mid.x() - a.x()) / (b.x() - a.x() + 1e-300) * (b.y() - a.y());
        if (std::abs(y - mid.y()) < 2.0) return &t;
      }
    }
  }
  return nullptr;
}

// Row of a truth piece at column x (NaN outside it).
inline double TruthRowAt(const sim::TruthPiece& t, double x) {
  for (size_t i = 1; i < t.points.size(); ++i) {
    const Eigen::Vector2d a = t.points[i - 1].pixel, b = t.points[i].pixel;
    if (x >= std::min(a.x(), b.x()) && x <= std::max(a.x(), b.x()) && b.x() != a.x()) {
      return a.y() + (x - a.x()) / (b.x() - a.x()) * (b.y() - a.y());
    }
  }
  return NAN;
}

}  // namespace monosl::testing
