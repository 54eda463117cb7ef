#include "monosl/station/inspection_report.h"

#include <signal.h>
#include <fcntl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdio>
#include <fstream>
#include <iterator>
#include <set>
#include <thread>

#include "monosl/core/error.h"
#include "monosl/station/iso_time.h"

namespace monosl::station {
namespace {

constexpr const char* kChromium = "/usr/bin/chromium";

std::string Millimetres(const nlohmann::json& values, const std::string& key) {
  if (!values.is_object() || !values.contains(key) || !values[key].is_number()) return "–";
  char text[32];
  std::snprintf(text, sizeof text, "%.3f", values[key].get<double>());
  return text;
}

std::string Band(const PlanFeature& f, const std::string& value) {
  for (const ToleranceBand& b : f.tolerances) {
    if (b.value == value) {
      char text[64];
      std::snprintf(text, sizeof text, "%.3f ± %.3f", b.nominal, b.tolerance);
      return text;
    }
  }
  return "–";
}

constexpr const char* kStyle = R"(
body { font-family: sans-serif; font-size: 11pt; margin: 1.5cm; color: #111; }
h1 { font-size: 16pt; margin: 0 0 0.3em; }
table { border-collapse: collapse; width: 100%; }
th, td { border: 1px solid #999; padding: 3px 5px; text-align: left; vertical-align: top; }
td.number { text-align: right; font-variant-numeric: tabular-nums; }
dl { display: grid; grid-template-columns: max-content auto; gap: 2px 12px; margin: 0 0 1em; }
dt { font-weight: bold; }
dd { margin: 0; }
img.overlay { width: 160px; }
tr.pass td.verdict { background: #c8efc8; }
tr.fail td.verdict { background: #f5b5b5; }
tr.not_ok td.verdict { background: #ffe0a0; }
tr.skipped td.verdict, tr.todo td.verdict { background: #e4e4e4; }
.summary { font-size: 14pt; font-weight: bold; margin: 0.5em 0; }
code { font-size: 8pt; }
@page { size: A4; margin: 1cm; }
tr { page-break-inside: avoid; }
)";

}  // namespace

std::string HtmlEscaped(const std::string& text) {
  std::string out;
  for (char c : text) {
    switch (c) {
      case '<': out += "&lt;"; break;
      case '>': out += "&gt;"; break;
      case '&': out += "&amp;"; break;
      case '"': out += "&quot;"; break;
      case '\'': out += "&#39;"; break;
      default: out += c;
    }
  }
  return out;
}

std::string InspectionReportHtml(const LoadedInspection& in, const ReportContext& context) {
  const InspectionRecord& r = in.record;
  std::set<std::string> hashes;
  std::map<std::string, int> counts;
  for (const PlanFeature& f : in.plan->features) ++counts[ToString(StateOf(in.CurrentOf(f.name)))];
  for (const auto& [id, result] : context.results) hashes.insert(result.sensor_hash);
  const bool complete = in.Next() == nullptr;
  const std::string overall = !complete ? "open" : counts["fail"] > 0 ? "fail" : "pass";
  std::string html = "<!DOCTYPE html>\n<html lang=\"en\"><head><meta charset=\"utf-8\"><title>Inspection " + std::to_string(r.id) + " — " +
                     HtmlEscaped(r.part_id) + "</title><style>" + kStyle + "</style></head><body>\n";
  html += "<h1>Inspection report: " + HtmlEscaped(r.part_id) + "</h1>\n";
  html += "<p class=\"summary\" id=\"overall\" data-overall=\"" + overall + "\">" +
          (overall == "open" ? std::string("Open: not every feature is done") : overall == "fail" ? "FAIL" : "PASS") + " — " +
          std::to_string(counts["pass"]) + " pass, " + std::to_string(counts["fail"]) + " fail, " + std::to_string(counts["skipped"]) +
          " skipped, " + std::to_string(counts["not_ok"] + counts["todo"]) + " not measured</p>\n<dl>\n";
  auto item = [&html](const std::string& key, const std::string& value) {
    html += "<dt>" + key + "</dt><dd>" + value + "</dd>\n";
  };
  item("Part", HtmlEscaped(r.part_id));
  item("Plan", HtmlEscaped(r.plan) + " (version " + std::to_string(r.plan_id) + ")" +
                   (in.plan->product.empty() ? "" : ", " + HtmlEscaped(in.plan->product)));
  item("Started", IsoTime(r.started_ms));
  item("Completed", r.completed_ms ? IsoTime(r.completed_ms) : "not yet");
  item("Operator", r.operator_name.empty() ? "–" : HtmlEscaped(r.operator_name));
  item("Station", HtmlEscaped(context.station));
  item("Software", "monosl " + HtmlEscaped(context.software_version));
  std::string sensor_list;
  for (const std::string& h : hashes) sensor_list += "<code>" + HtmlEscaped(h) + "</code><br>";
  item("Sensors (SHA-256)", sensor_list.empty() ? "–" : sensor_list);
  html += "</dl>\n<table id=\"features\"><thead><tr><th>#</th><th>Feature</th><th>Gap mm</th><th>Gap nominal ± tol.</th><th>Flush mm</th>"
          "<th>Flush nominal ± tol.</th><th>Verdict</th><th>Reason</th><th>Overlay</th></tr></thead><tbody>\n";
  int number = 0;
  for (const PlanFeature& f : in.plan->features) {
    const FeatureEntry* e = in.CurrentOf(f.name);
    const std::string state = ToString(StateOf(e));
    const nlohmann::json values = e ? e->values : nlohmann::json::object();
    std::string image;
    if (e && e->result_id && context.thumbnails.count(e->result_id)) {
      image = "<img class=\"overlay\" alt=\"overlay of " + HtmlEscaped(f.name) + "\" src=\"" + context.thumbnails.at(e->result_id) + "\">";
    }
    std::string reason = e ? e->reason : "";
    if (e && e->kind == "measured" && e->status != "ok") reason = e->status + (reason.empty() ? "" : ": " + reason);
    html += "<tr class=\"" + state + "\" data-feature=\"" + HtmlEscaped(f.name) + "\"><td>" + std::to_string(++number) + "</td><td>" +
            HtmlEscaped(f.name) + (f.description.empty() ? "" : "<br><small>" + HtmlEscaped(f.description) + "</small>") + "</td>" +
            "<td class=\"number\">" + Millimetres(values, "gap_mm") + "</td><td class=\"number\">" + Band(f, "gap_mm") + "</td>" +
            "<td class=\"number\">" + Millimetres(values, "flush_mm") + "</td><td class=\"number\">" + Band(f, "flush_mm") + "</td>" +
            "<td class=\"verdict\">" + state + "</td><td>" + HtmlEscaped(reason) + "</td><td>" + image + "</td></tr>\n";
  }
  html += "</tbody></table>\n</body></html>\n";
  return html;
}

std::string PrintToPdf(const std::string& html, const std::filesystem::path& folder, std::chrono::seconds limit) {
  if (access(kChromium, X_OK) != 0) throw Error("printing a report needs Chromium (" + std::string(kChromium) + "; scripts/install-deps installs it)");
  std::error_code ec;
  std::filesystem::create_directories(folder, ec);
  const std::filesystem::path page = folder / "report.html", pdf = folder / "report.pdf";
  std::ofstream(page, std::ios::binary) << html;
  std::filesystem::remove(pdf, ec);
  const std::string out_arg = "--print-to-pdf=" + pdf.string(), profile_arg = "--user-data-dir=" + (folder / "chromium").string();
  const std::string url = "file://" + page.string();
  const pid_t pid = fork();
  if (pid < 0) throw Error("cannot start Chromium to print the report");
  if (pid == 0) {
    const int null = ::open("/dev/null", O_RDWR);
    if (null >= 0) {
      dup2(null, 0);
      dup2(null, 1);
      dup2(null, 2);
    }
    execl(kChromium, kChromium, "--headless", "--no-sandbox", "--disable-gpu", "--disable-dev-shm-usage", "--no-pdf-header-footer",
          profile_arg.c_str(), out_arg.c_str(), url.c_str(), static_cast<char*>(nullptr));
    _exit(127);
  }
  const auto deadline = std::chrono::steady_clock::now() + limit;
  int status = 0;
  // Chromium gives no event to wait on but its exit; it is polled, and killed at the limit.
  while (waitpid(pid, &status, WNOHANG) == 0) {
    if (std::chrono::steady_clock::now() > deadline) {
      kill(pid, SIGKILL);
      waitpid(pid, &status, 0);
      throw Error("Chromium took longer than " + std::to_string(limit.count()) + " s to print the report");
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
  }
  std::ifstream in(pdf, std::ios::binary);
  const std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  if (bytes.rfind("%PDF", 0) != 0) throw Error("Chromium did not print the report (exit status " + std::to_string(WEXITSTATUS(status)) + ")");
  return bytes;
}

}  // namespace monosl::station
