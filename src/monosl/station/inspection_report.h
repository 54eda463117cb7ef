#pragma once

#include <chrono>
#include <filesystem>
#include <map>
#include <string>

#include "monosl/station/inspections.h"

namespace monosl::station {

// What a report shows beside the inspection itself.
struct ReportContext {
  std::string station, software_version;
  std::map<int64_t, ResultRecord> results;    // the current entries' results, by id
  std::map<int64_t, std::string> thumbnails;  // their overlays as data: URLs, by result id
};

// The inspection's report: one self-contained HTML page (its images inline),
// laid out for printing on A4.
std::string InspectionReportHtml(const LoadedInspection& inspection, const ReportContext& context);

// The page printed to PDF by headless Chromium, working in `folder`. Throws
// monosl::Error when Chromium is missing, fails or takes longer than `limit`.
std::string PrintToPdf(const std::string& html, const std::filesystem::path& folder, std::chrono::seconds limit);

// Text made safe inside HTML.
std::string HtmlEscaped(const std::string& text);

}  // namespace monosl::station
