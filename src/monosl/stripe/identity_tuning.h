#pragma once

// The tuning of the laser-line decision, in one place, in the order of its
// steps (docs/line_identity.md). They are ratios and image distances set on
// rendered and photographed stripes; none depends on a sensor's size beyond
// what it says.
#include <cstddef>

namespace monosl::stripe::identity {

// --- Shapes: a chain summed up for the decision.
// Chains shorter than this share of the image's extent along the stripes are no stripes
// (when options.min_chain_length_px is 0).
inline constexpr double kAutoChainShare = 0.03;
// A chain is summed up by one knot (the median of its points) per this much along it (px) …
inline constexpr double kKnotSpacingPx = 12.0;
// … and by at most this many knots.
inline constexpr int kMaxKnots = 32;
// Share of a chain's knots that must meet a plane in front of the camera for the plane to be in reach.
inline constexpr double kPlausibleShare = 0.9;
// A piece's candidate planes: this many of its points are tested against each plane's band …
inline constexpr int kCandidateSamples = 5;
// … and this share of them must lie in it.
inline constexpr double kCandidateShare = 0.75;

// --- Clusters and ranks.
// Chains sharing fewer columns than this (px) do not constrain each other's order …
inline constexpr double kMinOverlapPx = 12.0;
// … nor those sharing less than this share of the shorter one.
inline constexpr double kMinOverlapShare = 0.5;
// Chains fainter than this share of their cluster's median light are reflections.
inline constexpr double kFaintShare = 0.3;
// Where a cluster holds more ranks than there are lines, ranks with less than this share of the
// typical rank's light …
inline constexpr double kCrowdedFaintShare = 0.6;
// … or of its points are glints or patches of wall.
inline constexpr double kWeakRankShare = 0.25;
// A broken stripe's halves meet within this across the stripes (px).
inline constexpr double kSameLinePx = 4.0;

// --- Links between clusters across a joint.
// One rank offset must make the courses meet within this share of the line spacing …
inline constexpr double kLinkMatch = 0.3;
// … and every other offset miss by at least this share.
inline constexpr double kLinkRival = 0.6;
// The dimmer cluster's stripes must have at least this share of the brighter one's light.
inline constexpr double kLinkLightShare = 0.5;
// A cluster is linked to at most this many of the clusters that begin after it, nearest first.
inline constexpr size_t kLinkReach = 4;

// --- The bend test: geometry decides only with a flat best fit and a clear margin to every rival.
// The best alternative is flat when its bend is within this many σ of the knots' noise …
inline constexpr double kFlatNoise = 4.0;
// … or within this (px).
inline constexpr double kFlatFloorPx = 0.12;
// A rival is ruled out when it bends at least this many times as much as the best …
inline constexpr double kBendRatio = 3.0;
// … and at least this many σ of the noise more …
inline constexpr double kBendNoise = 6.0;
// … and at least this much (px).
inline constexpr double kBendFloorPx = 0.15;

}  // namespace monosl::stripe::identity
