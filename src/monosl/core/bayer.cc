#include "monosl/core/bayer.h"

#include <algorithm>
#include <cctype>

#include "monosl/core/error.h"

namespace monosl {

const char* ToString(BayerPattern pattern) {
  switch (pattern) {
    case BayerPattern::kNone: return "none";
    case BayerPattern::kRGGB: return "RGGB";
    case BayerPattern::kGRBG: return "GRBG";
    case BayerPattern::kGBRG: return "GBRG";
    case BayerPattern::kBGGR: return "BGGR";
  }
  return "?";
}

BayerPattern BayerPatternFromString(const std::string& name) {
  std::string upper = name;
  std::transform(upper.begin(), upper.end(), upper.begin(), [](unsigned char c) { return std::toupper(c); });
  if (upper.rfind("BAYER", 0) == 0 && upper.size() >= 7) upper = upper.substr(5, 2);  // GenICam: BayerRG8 → RG
  if (upper == "NONE") return BayerPattern::kNone;
  if (upper == "RGGB" || upper == "RG") return BayerPattern::kRGGB;
  if (upper == "GRBG" || upper == "GR") return BayerPattern::kGRBG;
  if (upper == "GBRG" || upper == "GB") return BayerPattern::kGBRG;
  if (upper == "BGGR" || upper == "BG") return BayerPattern::kBGGR;
  throw Error("unknown Bayer pattern '" + name + "'; choose RGGB, GRBG, GBRG or BGGR (or none)");
}

Eigen::Vector2i BayerSite(BayerPattern pattern, LaserColour colour) {
  // The cell as read row by row: index 0 (0,0), 1 (1,0), 2 (0,1), 3 (1,1).
  const char* cell = "RGGB";
  switch (pattern) {
    case BayerPattern::kGRBG: cell = "GRBG"; break;
    case BayerPattern::kGBRG: cell = "GBRG"; break;
    case BayerPattern::kBGGR: cell = "BGGR"; break;
    default: break;
  }
  const char wanted = colour == LaserColour::kRed ? 'R' : colour == LaserColour::kBlue ? 'B' : 'G';
  for (int i = 0; i < 4; ++i) {
    if (cell[i] == wanted) return Eigen::Vector2i(i % 2, i / 2);
  }
  return Eigen::Vector2i(0, 0);
}

}  // namespace monosl
