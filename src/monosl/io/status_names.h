#pragma once

// The names statuses and verdicts have in results (JSON, summaries, the
// station, Python's to_dict()): docs/formats.md lists them.
#include "monosl/gapflush/gapflush_types.h"
#include "monosl/slip/features.h"
#include "monosl/stripe/stripe_types.h"
#include "monosl/surface/landing.h"
#include "monosl/surface/plane_estimate.h"

namespace monosl::io {

const char* ToString(stripe::StripeStatus status);
const char* ToString(stripe::IdentityBasis basis);
const char* ToString(gapflush::GapFlushStatus status);
const char* ToString(gapflush::Verdict verdict);
// "pass", "fail" or "none"; throws monosl::Error("verdict must be pass, fail or none, got 'x'").
gapflush::Verdict VerdictFromString(const std::string& name);
const char* ToString(surface::PlaneStatus status);
const char* ToString(surface::LandingVerdict verdict);
const char* ToString(slip::SlipStatus status);

}  // namespace monosl::io
