#pragma once

#include <string>
#include <unordered_map>
#include <vector>

#include "monosl/station/inspection_plan.h"
#include "monosl/station/results_store.h"

namespace monosl::station {

// Inspections in the Q-DAS ASCII transfer format (AQDEF), as one DFQ file:
// the description part (K0100, K1001/K1002 the part, K2xxx/i each
// characteristic) and then the value part, a K0001/i value with its
// K0004/i date and time, K0014/i part ident and K0008/i operator for each
// measured characteristic of each part (docs/station.md "Q-DAS export").
// Each feature gives one characteristic per toleranced value (gap, flush).
// Lines end with CR LF; text is ISO 8859-1.
class DfqWriter {
 public:
  explicit DfqWriter(const InspectionPlan& plan);
  // K0100 and the part and characteristic fields.
  std::string Description() const;
  // The values of one inspection from its current entries (any order): ok
  // measurements only; a skipped or not-ok feature has no value.
  std::string Values(const InspectionRecord& inspection, const FeatureEntry* begin, const FeatureEntry* end) const;
  std::string Values(const InspectionRecord& inspection, const std::vector<FeatureEntry>& current) const {
    return Values(inspection, current.data(), current.data() + current.size());
  }

 private:
  struct Characteristic {
    std::string feature, value;  // feature name, gap_mm or flush_mm
    size_t feature_index;        // in the plan
    std::string number, description;
    double nominal, lower, upper;
  };
  const InspectionPlan& plan_;
  std::vector<Characteristic> characteristics_;
  std::unordered_map<std::string, size_t> feature_index_;  // plan position by name
};

// UTF-8 text as ISO 8859-1: characters beyond it become '?', line breaks spaces.
std::string Latin1(const std::string& utf8);

}  // namespace monosl::station
