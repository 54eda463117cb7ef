#include "monosl/core/bayer.h"

#include <algorithm>
#include <cctype>

#include "monosl/core/enum_names.h"

namespace monosl {

namespace {

constexpr std::initializer_list<EnumName<BayerPattern>> kNames = {
    {BayerPattern::kRGGB, "RGGB"}, {BayerPattern::kGRBG, "GRBG"}, {BayerPattern::kGBRG, "GBRG"},
    {BayerPattern::kBGGR, "BGGR"}, {BayerPattern::kNone, "none"}};

}  // namespace

const char* ToString(BayerPattern pattern) { return NameOf(kNames, pattern); }

BayerPattern BayerPatternFromString(const std::string& name) {
  std::string upper = name;
  std::transform(upper.begin(), upper.end(), upper.begin(), [](unsigned char c) { return std::toupper(c); });
  if (upper.rfind("BAYER", 0) == 0 && upper.size() >= 7) upper = upper.substr(5, 2);  // GenICam: BayerRG8 → RG
  const std::optional<BayerPattern> pattern =
      FindValue(kNames, upper,
                {{BayerPattern::kNone, "NONE"}, {BayerPattern::kRGGB, "RG"}, {BayerPattern::kGRBG, "GR"},
                 {BayerPattern::kGBRG, "GB"}, {BayerPattern::kBGGR, "BG"}});
  if (!pattern) ThrowNotOneOf("Bayer pattern", NamesOf(kNames), name);
  return *pattern;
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
