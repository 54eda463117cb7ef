#include "monosl/station/http_server.h"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <iterator>

#include "monosl/core/image_file.h"
#include "monosl/core/number_parsing.h"
#include "monosl/core/json_parsing.h"
#include "monosl/core/version.h"
#include "monosl/station/access.h"
#include "monosl/station/results_csv.h"
#include "monosl/station/station.h"
#include "monosl/station/web_assets.h"

// Last: it brings <resolv.h>, whose _res macro breaks Eigen's headers.
#include <httplib.h>

namespace monosl::station {
namespace {

using httplib::Request;
using httplib::Response;

void SendJson(Response& res, const nlohmann::json& body, int status = 200) {
  res.status = status;
  res.set_content(body.dump(), "application/json");
}

void SendError(Response& res, int status, const std::string& message) { SendJson(res, {{"error", message}}, status); }

std::string FileContents(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  return std::string((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
}

// An integer query parameter within lo…hi; throws RequestError 400.
int64_t IntegerParam(const Request& req, const char* name, int64_t fallback, int64_t lo, int64_t hi) {
  if (!req.has_param(name)) return fallback;
  const std::string text = req.get_param_value(name);
  const std::optional<double> v = TryParseNumber(text);
  if (!v || *v != std::floor(*v) || *v < lo || *v > hi) {
    throw RequestError(400, std::string(name) + " must be a whole number " + std::to_string(lo) + "…" + std::to_string(hi) + ", got '" + text + "'");
  }
  return static_cast<int64_t>(*v);
}

ResultQuery QueryOf(const Request& req, Station& station, int default_limit) {
  ResultQuery q;
  q.module = req.get_param_value("module");
  if (!q.module.empty() && !station.FindModule(q.module)) throw RequestError(400, "module: no module named '" + q.module + "'");
  if (req.has_param("since")) {
    try {
      q.since_ms = ParseIsoTime(req.get_param_value("since"));
    } catch (const Error& e) {
      throw RequestError(400, e.what());
    }
  }
  q.after_id = IntegerParam(req, "after", 0, 0, INT64_MAX / 2);
  q.limit = static_cast<int>(IntegerParam(req, "limit", default_limit, 1, 10000));
  return q;
}

// Every value name of every module, in the configuration's order, once each.
std::vector<std::string> AllValueNames(Station& station) {
  std::vector<std::string> names;
  for (const ModuleConfig& c : station.config().modules) {
    for (const std::string& n : station.FindModule(c.name)->value_names()) {
      if (std::find(names.begin(), names.end(), n) == names.end()) names.push_back(n);
    }
  }
  return names;
}

// An uploaded image: the raw body (image/png, image/jpeg, image/tiff) or a
// multipart form's "image" field; empty when the request has none.
cv::Mat UploadedImage(const Request& req, std::string* name) {
  std::string bytes;
  if (req.is_multipart_form_data()) {
    if (!req.has_file("image")) throw RequestError(400, "the form has no 'image' field");
    const httplib::MultipartFormData file = req.get_file_value("image");
    bytes = file.content;
    *name = file.filename.empty() ? "image" : file.filename;
  } else if (req.get_header_value("Content-Type").rfind("image/", 0) == 0) {
    bytes = req.body;
    *name = req.has_param("name") ? req.get_param_value("name") : "image";
  } else if (req.body.empty()) {
    return cv::Mat();  // measure from the module's source
  } else {
    throw RequestError(415, "send the image with Content-Type image/png, image/jpeg or image/tiff, or as the 'image' field of a "
                            "multipart form; an empty body measures from the module's source");
  }
  try {
    CheckImageUpload(bytes);
  } catch (const Error& e) {
    throw RequestError(415, e.what());
  }
  try {
    return DecodeImage(std::vector<uint8_t>(bytes.begin(), bytes.end()), "the uploaded image");
  } catch (const Error& e) {
    throw RequestError(415, e.what());
  }
}

}  // namespace

StationServer::StationServer(Station& station, const std::string& listen, const std::string& token)
    : station_(station), listen_(listen), token_(token), server_(std::make_unique<httplib::Server>()) {
  if (token_.empty() && !IsLoopbackAddress(listen_)) {
    throw Error("listening on " + listen_ + " (beyond this computer) needs --token-file: a file whose first line is the token that "
                "measure and configuration requests must carry");
  }
  // Event-stream clients each hold a thread for as long as they listen.
  server_->new_task_queue = [] { return new httplib::ThreadPool(64); };
  server_->set_payload_max_length(static_cast<size_t>(station_.config().max_upload_mb * 1e6));
  server_->set_tcp_nodelay(true);  // without it a keep-alive client waits on delayed ACKs, 40 ms a request
  server_->set_read_timeout(10, 0);
  server_->set_write_timeout(10, 0);
  InstallRoutes();
}

StationServer::~StationServer() { Stop(); }

int StationServer::Bind(int port) {
  const int bound = port == 0 ? server_->bind_to_any_port(listen_) : (server_->bind_to_port(listen_, port) ? port : -1);
  if (bound <= 0) throw Error("cannot listen on " + listen_ + ":" + std::to_string(port) + " (in use, or not an address of this computer)");
  return bound;
}

void StationServer::Listen() { server_->listen_after_bind(); }

void StationServer::Stop() {
  if (server_ && server_->is_running()) server_->stop();
}

void StationServer::InstallRoutes() {
  Station& station = station_;
  // Changing requests carry the token (Authorization: Bearer …) when one is set.
  server_->set_pre_routing_handler([this](const Request& req, Response& res) {
    if (token_.empty() || req.method == "GET" || req.method == "HEAD") return httplib::Server::HandlerResponse::Unhandled;
    std::string given = req.get_header_value("Authorization");
    if (given.rfind("Bearer ", 0) == 0) given = given.substr(7);
    if (TokensMatch(given, token_)) return httplib::Server::HandlerResponse::Unhandled;
    SendError(res, 401, "this request changes the station: send the token as 'Authorization: Bearer <token>'");
    return httplib::Server::HandlerResponse::Handled;
  });
  server_->set_exception_handler([](const Request&, Response& res, std::exception_ptr ep) {
    try {
      std::rethrow_exception(ep);
    } catch (const RequestError& e) {
      SendError(res, e.status(), e.what());
    } catch (const std::exception& e) {
      SendError(res, 500, e.what());
    }
  });
  server_->set_error_handler([](const Request& req, Response& res) {
    if (res.body.empty()) {
      const std::string what = res.status == 404 ? "no such page: " + req.path : res.status == 413 ? "the request is too large" : "request refused";
      SendError(res, res.status, what);
    }
  });
  server_->set_logger([&station](const Request&, const Response& res) { station.metrics().CountRequest(res.status); });
  InstallModuleRoutes();
  InstallResultRoutes();
  InstallPageRoutes();
}

void StationServer::InstallModuleRoutes() {
  Station& station = station_;
  server_->Get("/api/modules", [&station](const Request&, Response& res) { SendJson(res, station.ModulesJson()); });
  server_->Get("/api/station", [&station](const Request&, Response& res) {
    SendJson(res, {{"station", station.config().name}, {"version", kVersion}, {"store", station.store().description()},
                   {"schema_version", station.store().SchemaVersion()}, {"results", station.store().Count()}});
  });
  server_->Post(R"(/api/modules/([a-z0-9_-]{1,32})/measure)", [&station](const Request& req, Response& res) {
    std::string name;
    const cv::Mat image = UploadedImage(req, &name);
    SendJson(res, station.RecordJson(station.Measure(req.matches[1], image, name)), 201);
  });
  server_->Put(R"(/api/modules/([a-z0-9_-]{1,32})/tolerances)", [&station](const Request& req, Response& res) {
    StationModule* module = station.FindModule(req.matches[1]);
    if (!module) throw RequestError(404, "no module named '" + std::string(req.matches[1]) + "'");
    try {
      module->SetTolerances(ParseTolerances(ParseJsonText(req.body, "the request body"), "tolerances"));
    } catch (const RequestError&) {
      throw;
    } catch (const Error& e) {
      throw RequestError(400, e.what());
    }
    SendJson(res, station.ModulesJson());
  });
}

void StationServer::InstallResultRoutes() {
  Station& station = station_;
  server_->Get("/api/results", [&station](const Request& req, Response& res) {
    nlohmann::json results = nlohmann::json::array();
    for (const ResultRecord& r : station.store().Query(QueryOf(req, station, 100))) results.push_back(station.RecordJson(r));
    SendJson(res, {{"results", results}});
  });
  server_->Get("/api/results.csv", [&station](const Request& req, Response& res) {
    res.set_header("Content-Disposition", "attachment; filename=\"monosl-results.csv\"");
    res.set_content(ResultsCsv(station.store().Query(QueryOf(req, station, 10000)), AllValueNames(station)), "text/csv");
  });
  server_->Get(R"(/api/results/(\d{1,15}))", [&station](const Request& req, Response& res) {
    const std::optional<ResultRecord> r = station.store().Get(std::stoll(req.matches[1]));
    if (!r) throw RequestError(404, "no result " + std::string(req.matches[1]));
    SendJson(res, station.RecordJson(*r));
  });
  server_->Get(R"(/api/results/(\d{1,15})/overlay.png)", [&station](const Request& req, Response& res) {
    const std::optional<ResultRecord> r = station.store().Get(std::stoll(req.matches[1]));
    const std::filesystem::path file = r ? station.OverlayFile(*r) : std::filesystem::path();
    if (file.empty()) throw RequestError(404, "no overlay kept for result " + std::string(req.matches[1]));
    res.set_content(FileContents(file), "image/png");
  });
  server_->Get(R"(/api/results/(\d{1,15})/frame.png)", [&station](const Request& req, Response& res) {
    const std::optional<ResultRecord> r = station.store().Get(std::stoll(req.matches[1]));
    const std::filesystem::path file = r ? station.FrameFile(*r) : std::filesystem::path();
    if (file.empty()) throw RequestError(404, "no frame kept for result " + std::string(req.matches[1]));
    res.set_content(FileContents(file), "image/png");
  });
  server_->Get("/api/events", [&station](const Request& req, Response& res) {
    auto last = std::make_shared<uint64_t>(station.events().last_id());
    if (req.has_header("Last-Event-ID")) *last = std::strtoull(req.get_header_value("Last-Event-ID").c_str(), nullptr, 10);
    res.set_header("Cache-Control", "no-cache");
    res.set_chunked_content_provider("text/event-stream", [&station, last](size_t, httplib::DataSink& sink) {
      const std::vector<Event> events = station.events().WaitAfter(last.get(), std::chrono::seconds(10));
      if (station.events().closed()) {
        sink.done();
        return false;
      }
      std::string text = events.empty() ? ": keep-alive\n\n" : "";
      for (const Event& e : events) text += FormatEvent(e);
      return sink.write(text.data(), text.size());
    });
  });
  server_->Get("/metrics", [&station](const Request&, Response& res) {
    res.set_content(station.metrics().Prometheus(), "text/plain; version=0.0.4");
  });
}

void StationServer::InstallPageRoutes() {
  auto serve = [](const std::string& name, Response& res) {
    const WebAsset* asset = FindWebAsset(name);
    if (!asset) throw RequestError(404, "no such page: " + name);
    res.set_content(std::string(asset->content), std::string(asset->content_type));
  };
  server_->Get("/", [serve](const Request&, Response& res) { serve("index.html", res); });
  server_->Get(R"(/assets/([A-Za-z0-9_.-]{1,64}))", [serve](const Request& req, Response& res) { serve(req.matches[1], res); });
}

}  // namespace monosl::station
