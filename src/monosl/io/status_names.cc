#include "monosl/io/status_names.h"

#include "monosl/core/enum_names.h"

namespace monosl::io {

const char* ToString(stripe::StripeStatus status) {
  switch (status) {
    case stripe::StripeStatus::kOk: return "ok";
    case stripe::StripeStatus::kNoStripes: return "no_stripes";
    case stripe::StripeStatus::kAmbiguous: return "ambiguous";
  }
  return "?";
}

const char* ToString(stripe::IdentityBasis basis) {
  switch (basis) {
    case stripe::IdentityBasis::kAllLinesInView: return "all_lines_in_view";
    case stripe::IdentityBasis::kWorkingRange: return "working_range";
    case stripe::IdentityBasis::kGeometry: return "geometry";
    case stripe::IdentityBasis::kUndecided: return "undecided";
  }
  return "?";
}

const char* ToString(gapflush::GapFlushStatus status) {
  using gapflush::GapFlushStatus;
  switch (status) {
    case GapFlushStatus::kOk: return "ok";
    case GapFlushStatus::kNoStripes: return "no_stripes";
    case GapFlushStatus::kNoJoint: return "no_joint";
    case GapFlushStatus::kTooFewStripes: return "too_few_stripes";
    case GapFlushStatus::kInconsistent: return "inconsistent";
    case GapFlushStatus::kOutOfRange: return "out_of_range";
    case GapFlushStatus::kSaturated: return "saturated";
    case GapFlushStatus::kAmbiguous: return "ambiguous";
  }
  return "?";
}

namespace {

constexpr std::initializer_list<EnumName<gapflush::Verdict>> kVerdictNames = {
    {gapflush::Verdict::kPass, "pass"}, {gapflush::Verdict::kFail, "fail"}, {gapflush::Verdict::kNone, "none"}};

}  // namespace

const char* ToString(gapflush::Verdict verdict) { return NameOf(kVerdictNames, verdict); }
gapflush::Verdict VerdictFromString(const std::string& name) { return ValueNamed(kVerdictNames, "verdict", name); }

const char* ToString(surface::PlaneStatus status) {
  switch (status) {
    case surface::PlaneStatus::kOk: return "ok";
    case surface::PlaneStatus::kNoStripes: return "no_stripes";
    case surface::PlaneStatus::kTooFewPoints: return "too_few_points";
    case surface::PlaneStatus::kOneStripe: return "one_stripe";
    case surface::PlaneStatus::kAmbiguous: return "ambiguous";
    case surface::PlaneStatus::kOutOfRange: return "out_of_range";
  }
  return "?";
}

const char* ToString(surface::LandingVerdict verdict) {
  switch (verdict) {
    case surface::LandingVerdict::kUnknown: return "unknown";
    case surface::LandingVerdict::kSafe: return "safe";
    case surface::LandingVerdict::kUnsafe: return "unsafe";
  }
  return "?";
}

const char* ToString(slip::SlipStatus status) {
  switch (status) {
    case slip::SlipStatus::kOk: return "ok";
    case slip::SlipStatus::kNoRectangle: return "no_rectangle";
    case slip::SlipStatus::kNoLaser: return "no_laser";
    case slip::SlipStatus::kLaserMissesRectangle: return "laser_misses_rectangle";
    case slip::SlipStatus::kInconsistent: return "inconsistent";
  }
  return "?";
}

}  // namespace monosl::io
