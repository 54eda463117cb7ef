#include "option_tables.h"

#include <pybind11/eigen.h>

#include "monosl/core/bayer.h"
#include "monosl/core/laser_colour.h"
#include "monosl/core/laser_fan.h"

namespace monosl::python {
namespace {

using stripe::StripeOptions;

std::optional<gapflush::Tolerance> ToleranceFrom(const py::handle& v) {
  if (v.is_none()) return std::nullopt;
  const auto pair = v.cast<std::pair<double, double>>();
  return gapflush::Tolerance{pair.first, pair.second};
}

}  // namespace

std::optional<StripeDirection> DirectionFrom(const py::handle& v, bool optional) {
  if (optional && v.is_none()) return std::nullopt;
  if (v.is_none()) throw Error("stripe direction must be across or down, got None");
  return StripeDirectionFromString(std::string(py::str(v)));
}

std::optional<LaserColour> LaserColourOrNone(const py::handle& v) {
  return v.is_none() ? std::nullopt : std::optional<LaserColour>(LaserColourFromString(v.cast<std::string>()));
}

const std::vector<Field<StripeOptions>>& StripeFields() {
  static const std::vector<Field<StripeOptions>> fields = {
      {"laser_colour", "the laser's colour in colour and Bayer frames: 'red', 'green', 'blue', 'white'; None = the sensor's or detected",
       [](StripeOptions& o, const py::handle& v) { o.laser_colour = LaserColourOrNone(v); },
       [](const StripeOptions& o) { return o.laser_colour ? py::object(py::str(ToString(*o.laser_colour))) : py::object(py::none()); }},
      {"bayer", "a raw frame's colour filter layout: 'RGGB', 'GRBG', 'GBRG', 'BGGR'; None = not raw",
       [](StripeOptions& o, const py::handle& v) { o.bayer = v.is_none() ? BayerPattern::kNone : BayerPatternFromString(v.cast<std::string>()); },
       [](const StripeOptions& o) { return o.bayer == BayerPattern::kNone ? py::object(py::none()) : py::object(py::str(ToString(o.bayer))); }},
      {"estimator", "centre estimator: 'steger', 'com' (centre of mass) or 'gauss3'",
       [](StripeOptions& o, const py::handle& v) { o.estimator = stripe::EstimatorFromString(v.cast<std::string>()); },
       [](const StripeOptions& o) { return py::object(py::str(ToString(o.estimator))); }},
      {"direction", "'across' or 'down'; None = from the sensor, else detected",
       [](StripeOptions& o, const py::handle& v) { o.direction = DirectionFrom(v, true); },
       [](const StripeOptions& o) { return o.direction ? py::object(py::str(ToString(*o.direction))) : py::object(py::none()); }},
      MONOSL_FIELD(StripeOptions, use_roi, "region of interest by the thesis's moving search window"),
      MONOSL_FIELD(StripeOptions, roi_window_fraction, "initial window as a fraction of the image side, 0.1…1"),
      MONOSL_FIELD(StripeOptions, noise_factor, "threshold at least this many noise σ above the background, 1…50"),
      MONOSL_FIELD(StripeOptions, contrast_fraction, "… and this share of the stripe contrast, 0…0.9"),
      MONOSL_FIELD(StripeOptions, min_region_area_px, "smaller bright regions are noise (thesis eq. 5-3)"),
      MONOSL_FIELD(StripeOptions, stripe_sigma_px, "expected Gaussian σ of the profile; 0 = measured"),
      MONOSL_FIELD(StripeOptions, max_dropout_px, "breaks of at most this many columns are joined, 0…200"),
      MONOSL_FIELD(StripeOptions, max_jump_px, "a centre this far off the stripe's course starts a new piece"),
      MONOSL_FIELD(StripeOptions, min_piece_length_px, "shorter pieces are dropped"),
      MONOSL_FIELD(StripeOptions, polynomial_degree, "smooth each piece by a polynomial of this degree; 0 = off"),
      MONOSL_FIELD(StripeOptions, max_break_px, "pieces of one stripe are chained across breaks this long"),
      MONOSL_FIELD(StripeOptions, min_chain_length_px, "shorter chains are not stripes; 0 = 3 % of the image"),
      MONOSL_FIELD(StripeOptions, range_margin, "line identity: the working range widened by this share"),
      MONOSL_FIELD(StripeOptions, alternative_margin, "line identity: alternatives up to this many range widths beyond"),
  };
  return fields;
}

stripe::StripeOptions StripeOptionsFrom(const py::handle& stripes, const std::string& what) {
  stripe::StripeOptions o;
  if (stripes.is_none()) return o;
  if (!py::isinstance<py::dict>(stripes)) throw Error(what + ": stripes= takes a dict of stripe options");
  ApplyOptions(stripes.cast<py::dict>(), StripeFields(), what + " stripes", &o);
  return o;
}

const std::vector<Field<gapflush::GapFlushOptions>>& GapFlushFields() {
  using O = gapflush::GapFlushOptions;
  static const std::vector<Field<O>> fields = {
      {"reference", "the reference panel: 'left' or 'right' (of the image)",
       [](O& o, const py::handle& v) { o.reference = gapflush::ReferenceSideFromString(v.cast<std::string>()); },
       [](const O& o) { return py::object(py::str(ToString(o.reference))); }},
      {"edge", "edge shape: 'sharp', or 'radius' with edge_radius_mm",
       [](O& o, const py::handle& v) { o.edge = gapflush::EdgeModelFromString(v.cast<std::string>()); },
       [](const O& o) { return py::object(py::str(ToString(o.edge))); }},
      MONOSL_FIELD(O, edge_radius_mm, "rounded edges' radius (mm), > 0 with edge='radius'"),
      MONOSL_FIELD(O, surface_window_mm, "width of each panel's surface window, 1…100 mm"),
      MONOSL_FIELD(O, edge_exclusion_mm, "the edge zone left out of the surface fit, 0…20 mm"),
      MONOSL_FIELD(O, min_panel_length_mm, "a stripe must run this far on a panel to be used"),
      MONOSL_FIELD(O, min_stripes, "fewer usable stripes → too_few_stripes"),
      MONOSL_FIELD(O, outlier_mm, "stripes (or images) agree when this close"),
      MONOSL_FIELD(O, max_spread_mm, "… and the agreeing ones may differ by this"),
      MONOSL_FIELD(O, check_working_range, "outside the sensor's working range → out_of_range"),
      MONOSL_FIELD(O, saturation_limit, "share of saturated stripe points that makes the result saturated"),
      {"gap_tolerance", "(nominal, tolerance) in mm for a pass/fail verdict, or None",
       [](O& o, const py::handle& v) { o.gap_tolerance = ToleranceFrom(v); },
       [](const O& o) { return o.gap_tolerance ? py::object(py::make_tuple(o.gap_tolerance->nominal_mm, o.gap_tolerance->tolerance_mm)) : py::object(py::none()); }},
      {"flush_tolerance", "(nominal, tolerance) in mm, or None",
       [](O& o, const py::handle& v) { o.flush_tolerance = ToleranceFrom(v); },
       [](const O& o) { return o.flush_tolerance ? py::object(py::make_tuple(o.flush_tolerance->nominal_mm, o.flush_tolerance->tolerance_mm)) : py::object(py::none()); }},
      {"stripes", "a dict of stripe options (monosl.stripes.extract)",
       [](O& o, const py::handle& v) { o.stripes = StripeOptionsFrom(v, "gapflush"); },
       [](const O&) { return py::object(py::none()); }},
  };
  return fields;
}

const std::vector<Field<surface::HeightGridOptions>>& GridFields() {
  using O = surface::HeightGridOptions;
  static const std::vector<Field<O>> fields = {
      MONOSL_FIELD(O, cell_mm, "grid spacing (mm)"),
      MONOSL_FIELD(O, stiffness, "τ of thesis eq. 6-9, relative: larger is smoother"),
      MONOSL_FIELD(O, margin_mm, "extra border around the points (mm)"),
      {"smoothing", "'robust' (Huber weights: keeps steps; the default) or 'quadratic' (thesis eq. 6-9)",
       [](O& o, const py::handle& v) { o.smoothing = surface::GridSmoothingFromString(v.cast<std::string>()); },
       [](const O& o) { return py::object(py::str(surface::ToString(o.smoothing))); }},
      MONOSL_FIELD(O, always_factorise, "solve by sparse Cholesky even where conjugate gradients would"),
  };
  return fields;
}

const std::vector<Field<surface::LandingOptions>>& LandingFields() {
  using O = surface::LandingOptions;
  static const std::vector<Field<O>> fields = {
      MONOSL_FIELD(O, footprint_mm, "side of the square footprint (mm)"),
      MONOSL_FIELD(O, centre, "(x, y) of the footprint in the grid's frame; None = the grid's centre"),
      MONOSL_FIELD(O, max_slope_deg, "steeper ground is unsafe"),
      MONOSL_FIELD(O, max_roughness_mm, "RMS of the ground about its plane"),
      MONOSL_FIELD(O, max_step_mm, "largest height difference within step_window_mm"),
      MONOSL_FIELD(O, step_window_mm, "the neighbourhood a step is looked for in"),
      MONOSL_FIELD(O, min_coverage, "share of the footprint's cells that must lie near data"),
      MONOSL_FIELD(O, reach_mm, "how far from measured cells a cell counts as seen"),
      MONOSL_FIELD(O, up, "the direction away from the ground, laser frame"),
  };
  return fields;
}

const std::vector<Field<circles::CircleOptions>>& CircleFields() {
  using O = circles::CircleOptions;
  static const std::vector<Field<O>> fields = {
      MONOSL_FIELD(O, min_radius_px, "smallest radius looked for"),
      MONOSL_FIELD(O, max_radius_px, "largest radius; 0 = half the image's shorter side"),
      MONOSL_FIELD(O, blur_sigma_px, "Gaussian filter before the edges"),
      MONOSL_FIELD(O, canny_low, "Canny's low threshold (8-bit scale)"),
      MONOSL_FIELD(O, canny_high, "Canny's high threshold"),
      MONOSL_FIELD(O, complete_quotient, "isoperimetric quotient above which a contour is a whole circle"),
      MONOSL_FIELD(O, corner_epsilon_px, "Douglas–Peucker tolerance for the high-curvature points"),
      MONOSL_FIELD(O, max_arc_turn_deg, "a sharper turn between two segments ends an arc"),
      MONOSL_FIELD(O, min_arc_points, "shorter contour pieces are noise"),
      MONOSL_FIELD(O, max_arc_rms_px, "an arc farther than this from its circle is not circular"),
      MONOSL_FIELD(O, min_candidate_support, "thesis eq. 3-18 on the edge map, before refinement"),
      MONOSL_FIELD(O, min_score, "share of the rim with a sub-pixel edge"),
      MONOSL_FIELD(O, min_arc_share, "… and its longest unbroken stretch"),
      MONOSL_FIELD(O, min_axis_ratio, "minor over major axis below which it is an ellipse"),
      MONOSL_FIELD(O, refine, "sub-pixel centre and radius from radial edge profiles"),
      MONOSL_FIELD(O, half_size_candidates, "look for candidates in a half-size copy"),
  };
  return fields;
}

const std::vector<Field<track::TrackerOptions>>& TrackerFields() {
  using O = track::TrackerOptions;
  static const std::vector<Field<O>> fields = {
      MONOSL_FIELD(O, use_colour, "the colour estimate (hue back-projection)"),
      MONOSL_FIELD(O, use_shape, "the shape estimate (the ellipse of the rim)"),
      MONOSL_FIELD(O, low_threshold, "T_l: the models are updated while ρ lies in [T_l, T_h]"),
      MONOSL_FIELD(O, high_threshold, "T_h"),
      MONOSL_FIELD(O, min_colour_likeness, "hue likeness below which a region is not the target"),
      MONOSL_FIELD(O, min_rim_support, "share of the rim on the target's ellipse for the shape to agree"),
      MONOSL_FIELD(O, min_axis_ratio, "a flatter outline is not the target seen at a slant"),
      MONOSL_FIELD(O, update_period, "frames between model checks"),
      MONOSL_FIELD(O, update_rate, "how far an update moves the model"),
      MONOSL_FIELD(O, search_scale, "the search region over the target window"),
      MONOSL_FIELD(O, focal_px, "for the pan/tilt correction; 0 = a 60° field of view"),
  };
  return fields;
}

}  // namespace monosl::python
