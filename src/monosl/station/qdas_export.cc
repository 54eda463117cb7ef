#include "monosl/station/qdas_export.h"

#include <cstdio>
#include <ctime>

namespace monosl::station {
namespace {

constexpr const char* kEnd = "\r\n";
constexpr size_t kNumberLength = 20, kTextLength = 80;  // K2001 and K1002/K2002 field lengths

// A number as AQDEF writes it: '.' as the decimal sign, no exponent.
std::string Number(double v, int decimals = 4) {
  char text[64];
  std::snprintf(text, sizeof text, "%.*f", decimals, v);
  return text;
}

// K0004: DD.MM.YYYY/HH:MM:SS (UTC).
std::string DateTime(int64_t time_ms) {
  const std::time_t seconds = static_cast<std::time_t>(time_ms / 1000);
  std::tm t{};
  gmtime_r(&seconds, &t);
  char text[32];
  std::strftime(text, sizeof text, "%d.%m.%Y/%H:%M:%S", &t);
  return text;
}

std::string Field(const char* key, size_t index, const std::string& value) {
  return std::string(key) + "/" + std::to_string(index) + " " + value + kEnd;
}

std::string Clipped(const std::string& text, size_t length) { return Latin1(text).substr(0, length); }

}  // namespace

std::string Latin1(const std::string& utf8) {
  std::string out;
  for (size_t i = 0; i < utf8.size(); ++i) {
    const unsigned char c = static_cast<unsigned char>(utf8[i]);
    if (c < 0x80) {
      out += c < 0x20 ? ' ' : static_cast<char>(c);
      continue;
    }
    int extra = c >= 0xF0 ? 3 : c >= 0xE0 ? 2 : c >= 0xC0 ? 1 : 0;
    uint32_t code = extra == 3 ? c & 0x07 : extra == 2 ? c & 0x0F : c & 0x1F;
    for (; extra > 0 && i + 1 < utf8.size(); --extra) code = (code << 6) | (static_cast<unsigned char>(utf8[++i]) & 0x3F);
    out += code >= 0xA0 && code <= 0xFF ? static_cast<char>(code) : '?';
  }
  return out;
}

DfqWriter::DfqWriter(const InspectionPlan& plan) : plan_(plan) {
  for (size_t index = 0; index < plan.features.size(); ++index) {
    const PlanFeature& f = plan.features[index];
    feature_index_[f.name] = index;
    for (const ToleranceBand& band : f.tolerances) {
      const std::string what = band.value == "gap_mm" ? "gap" : "flush";
      const std::string label = f.description.empty() ? f.name : f.description;
      characteristics_.push_back({f.name, band.value, index, Clipped(f.name + "." + what, kNumberLength), Clipped(label + ", " + what, kTextLength),
                                  band.nominal, band.nominal - band.tolerance, band.nominal + band.tolerance});
    }
  }
}

std::string DfqWriter::Description() const {
  std::string out = "K0100 " + std::to_string(characteristics_.size()) + kEnd;
  out += Field("K1001", 1, Clipped(plan_.name, kNumberLength + 10));
  out += Field("K1002", 1, Clipped(plan_.product.empty() ? plan_.name : plan_.product, kTextLength));
  for (size_t i = 0; i < characteristics_.size(); ++i) {
    const Characteristic& c = characteristics_[i];
    const size_t k = i + 1;
    out += Field("K2001", k, c.number);
    out += Field("K2002", k, c.description);
    out += Field("K2004", k, "0");  // a variable (measured) characteristic
    out += Field("K2022", k, "3");  // decimal places shown
    out += Field("K2101", k, Number(c.nominal));
    out += Field("K2110", k, Number(c.lower));
    out += Field("K2111", k, Number(c.upper));
    out += Field("K2142", k, "mm");
  }
  return out;
}

std::string DfqWriter::Values(const InspectionRecord& inspection, const FeatureEntry* begin, const FeatureEntry* end) const {
  // Each feature's ok measurement, by plan position.
  std::vector<const FeatureEntry*> measured(plan_.features.size(), nullptr);
  for (const FeatureEntry* e = begin; e != end; ++e) {
    if (e->kind != "measured" || e->status != "ok" || e->superseded_by) continue;
    const auto at = feature_index_.find(e->feature);
    if (at != feature_index_.end()) measured[at->second] = e;
  }
  const std::string part = Clipped(inspection.part_id, 40), person = Clipped(inspection.operator_name, 40);
  std::string out;
  for (size_t i = 0; i < characteristics_.size(); ++i) {
    const Characteristic& c = characteristics_[i];
    const FeatureEntry* e = measured[c.feature_index];
    if (!e) continue;
    const auto value = e->values.find(c.value);
    if (value == e->values.end() || !value->is_number()) continue;
    const size_t k = i + 1;
    out += Field("K0001", k, Number(value->get<double>()));
    out += Field("K0004", k, DateTime(e->time_ms));
    out += Field("K0014", k, part);
    if (!person.empty()) out += Field("K0008", k, person);
  }
  return out;
}

}  // namespace monosl::station
