#pragma once

#include <Eigen/Core>
#include <string>

#include "monosl/core/laser_colour.h"

namespace monosl {

// The colour filter layout of a raw (Bayer) sensor, named by its top-left
// 2×2 cell read row by row (GenICam's BayerRG is RGGB, BayerGR is GRBG …).
enum class BayerPattern { kNone, kRGGB, kGRBG, kGBRG, kBGGR };

const char* ToString(BayerPattern pattern);
// "none", "RGGB", "GRBG", "GBRG", "BGGR" (any case; GenICam's "BayerRG" … too);
// throws monosl::Error("Bayer pattern must be RGGB, GRBG, GBRG, BGGR or none, got 'x'").
BayerPattern BayerPatternFromString(const std::string& name);

// Where the sites of a colour lie in the 2×2 cell: (column, row) of the
// first site; green has a second site, diagonally across the cell.
Eigen::Vector2i BayerSite(BayerPattern pattern, LaserColour colour);

}  // namespace monosl
