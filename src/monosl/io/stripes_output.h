#pragma once

#include <nlohmann/json.hpp>
#include <opencv2/core.hpp>

#include "monosl/stripe/stripe_types.h"

namespace monosl::io {

// The stripe result as JSON (docs/formats.md "monosl stripes").
nlohmann::json StripesToJson(const stripe::StripeResult& result, bool with_points = true);

// Draws the pieces, coloured by laser plane, their ends and plane numbers.
void DrawStripes(cv::Mat* canvas, const stripe::StripeResult& result);

// A colour per laser plane (BGR), grey for unassigned.
cv::Scalar PlaneColour(int plane);

}  // namespace monosl::io
