#pragma once

// The keyword tables of monosl's option structs (options.h).
#include <vector>

#include "monosl/circles/ccda.h"
#include "monosl/gapflush/gapflush_types.h"
#include "monosl/surface/surface_measurement.h"
#include "monosl/track/tracker.h"
#include "options.h"

namespace monosl::python {

const std::vector<Field<stripe::StripeOptions>>& StripeFields();
const std::vector<Field<gapflush::GapFlushOptions>>& GapFlushFields();
const std::vector<Field<surface::HeightGridOptions>>& GridFields();
const std::vector<Field<surface::LandingOptions>>& LandingFields();
const std::vector<Field<circles::CircleOptions>>& CircleFields();
const std::vector<Field<track::TrackerOptions>>& TrackerFields();

// 'across' / 'down' (None when `optional`), and a laser colour name or None.
std::optional<StripeDirection> DirectionFrom(const py::handle& value, bool optional);
std::optional<LaserColour> LaserColourOrNone(const py::handle& value);

// The stripe options from a dict (None: the defaults).
stripe::StripeOptions StripeOptionsFrom(const py::handle& stripes, const std::string& what);

}  // namespace monosl::python
