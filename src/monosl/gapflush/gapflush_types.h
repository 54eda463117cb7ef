#pragma once

#include <Eigen/Core>
#include <limits>
#include <optional>
#include <string>
#include <vector>

#include "monosl/core/plane.h"
#include "monosl/stripe/stripe_types.h"

namespace monosl::gapflush {

// Which panel is the reference: the one on the left of the image (smaller
// laser X) or on the right. The other is the measured panel.
enum class ReferenceSide { kLeft, kRight };

// How the panels' edges are shaped (docs/gapflush.md "Edge points").
enum class EdgeModel {
  kSharp,   // the edge is where the surface profile ends (thesis Fig. 5-8, points M and N)
  kRadius,  // a rounded edge of known radius, tangent to the panel surface (thesis Fig. 5-9)
};

struct Tolerance {
  double nominal_mm = 0.0;
  double tolerance_mm = 0.0;  // pass when |value − nominal| ≤ tolerance
};

struct GapFlushOptions {
  ReferenceSide reference = ReferenceSide::kLeft;
  EdgeModel edge = EdgeModel::kSharp;
  double edge_radius_mm = 0.0;       // kRadius: the edges' radius, > 0
  double surface_window_mm = 12.0;   // width of each panel's surface window, 1…100 mm
  double edge_exclusion_mm = 0.4;    // the edge zone left out of the surface fit (beyond the radius), 0…20 mm
  double min_panel_length_mm = 2.0;  // a stripe must run this far on a panel to be used, 0.1…100 mm
  int min_stripes = 2;               // fewer usable stripes → too_few_stripes, 1…99 (a one-line sensor needs one)
  // Stripes (or images) agree when their gaps and flushes lie this close, or
  // within what a pixel spans at the edges where that is more, > 0 …
  double outlier_mm = 0.03;
  double max_spread_mm = 0.12;       // … and the agreeing ones may differ by this, or four pixels' span, > 0
  bool check_working_range = true;   // outside the sensor's working range → out_of_range
  double saturation_limit = 0.3;     // share of saturated stripe points that makes the result saturated
  std::optional<Tolerance> gap_tolerance, flush_tolerance;
  stripe::StripeOptions stripes;

  void Check() const;  // throws monosl::Error naming the field and its range
};

// The measurement on one laser stripe.
struct StripeGapFlush {
  int plane = 0;
  double gap_mm = std::numeric_limits<double>::quiet_NaN();
  double flush_mm = std::numeric_limits<double>::quiet_NaN();
  bool used = false;
  std::string note;                             // why it is not used
  Eigen::Vector3d reference_edge{0, 0, 0};      // laser frame (mm)
  Eigen::Vector3d measured_edge{0, 0, 0};
  Eigen::Vector2d reference_edge_px{0, 0};      // where they are in the image
  Eigen::Vector2d measured_edge_px{0, 0};
};

// Whether a gap & flush measurement can be trusted, and if not, why (docs/gapflush.md).
enum class GapFlushStatus {
  kOk,
  kNoStripes,      // no laser light with a known line
  kNoJoint,        // the stripes do not break between two panels
  kTooFewStripes,  // fewer stripes agree on the joint than required
  kInconsistent,   // the stripes (or the images) disagree
  kOutOfRange,     // the joint lies outside the sensor's working range
  kSaturated,      // too many stripe points saturated
  kAmbiguous,      // more than one assignment of laser lines fits
};
enum class Verdict { kNone, kPass, kFail };  // none: no tolerances given, or no trusted value

struct GapFlushResult {
  GapFlushStatus status = GapFlushStatus::kOk;
  std::string reason;
  double gap_mm = std::numeric_limits<double>::quiet_NaN();    // thesis eq. 5-10, over the used stripes
  double flush_mm = std::numeric_limits<double>::quiet_NaN();  // thesis eq. 5-11
  double gap_spread_mm = 0.0;    // standard deviation of the used stripes' values
  double flush_spread_mm = 0.0;
  Verdict verdict = Verdict::kNone;
  std::vector<StripeGapFlush> stripes;
  double distance_mm = std::numeric_limits<double>::quiet_NaN();  // the joint along laser Z
  Plane reference_surface, measured_surface;                       // laser frame, normals towards the sensor
  Eigen::Vector3d joint_direction{0, 1, 0};                        // laser frame, unit
  Eigen::Vector3d across_joint{1, 0, 0};                           // t̂: in the reference surface, ⟂ joint, reference → measured
  bool joint_direction_assumed = false;  // one stripe: the joint is taken to run square to it (the sensor held square to the joint)
  stripe::StripeResult stripe_result;
  int images_total = 1, images_used = 1;
  double milliseconds = 0.0;
};

// "left" or "right"; throws monosl::Error("reference side must be left or right, got 'x'").
const char* ToString(ReferenceSide side);
ReferenceSide ReferenceSideFromString(const std::string& name);
// "sharp" or "radius"; throws monosl::Error("edge model must be sharp or radius, got 'x'").
const char* ToString(EdgeModel edge);
EdgeModel EdgeModelFromString(const std::string& name);

// Whether a joint was in front of the sensor at all: a frame without
// stripes, without a joint or outside the working range is not a
// measurement of it, however it went (for triggers that wait for the target).
bool TargetInRange(const GapFlushResult& result);

}  // namespace monosl::gapflush
