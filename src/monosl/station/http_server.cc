#include "monosl/station/http_server.h"

#include <netdb.h>
#include <sys/socket.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstring>
#include <fstream>
#include <iterator>
#include <regex>
#include <strings.h>

#include "monosl/core/image_file.h"
#include "monosl/core/json_parsing.h"
#include "monosl/core/number_parsing.h"
#include "monosl/core/version.h"
#include "monosl/io/status_names.h"
#include "monosl/station/access.h"
#include "monosl/station/inspection_report.h"
#include "monosl/station/inspections.h"
#include "monosl/station/results_csv.h"
#include "monosl/station/station.h"
#include "monosl/station/web_assets.h"

// Last: they bring <resolv.h>, whose _res macro breaks Eigen's headers.
#include <httplib.h>

#include "monosl/station/connection_threads.h"

namespace monosl::station {
namespace {

using httplib::Request;
using httplib::Response;

constexpr int kEventPingS = 5;  // a quiet event stream sends a ping this often
constexpr int kMaxEventStreams = 128;
constexpr size_t kMaxConnections = 512;  // threads; beyond, connections wait for one
constexpr int kCsvPage = 1000;           // results read from the store at a time for a CSV
constexpr uint64_t kReadToRefuse = 4;    // a body up to this many times max_upload_mb is read before its 413

// Every path the server answers and the method it takes: another method is 405.
const std::vector<std::pair<std::string, std::string>> kRoutePatterns = {
    {"/api/station", "GET"},
    {"/api/modules", "GET"},
    {"/api/modules/[^/]+/measure", "POST"},
    {"/api/modules/[^/]+/tolerances", "PUT"},
    {"/api/results", "GET"},
    {"/api/results\\.csv", "GET"},
    {"/api/results/[^/]+", "GET"},
    {"/api/results/[^/]+/(overlay\\.png|overlay\\.jpg|frame\\.png)", "GET"},
    {"/api/plans", "GET, POST"},
    {"/api/plans/[^/]+", "GET"},
    {"/api/plans/[^/]+/(picture|spc)", "GET"},
    {"/api/inspections", "GET, POST"},
    {"/api/inspections\\.dfq", "GET"},
    {"/api/inspections/[^/]+", "GET"},
    {"/api/inspections/[^/]+/(measure|skip)", "POST"},
    {"/api/inspections/[^/]+/report\\.(html|pdf)", "GET"},
    {"/api/events", "GET"},
    {"/metrics", "GET"},
    {"/", "GET"},
    {"/assets/.*", "GET"},
};

const std::vector<std::pair<std::regex, std::string>>& Routes() {
  static const std::vector<std::pair<std::regex, std::string>> routes = [] {
    std::vector<std::pair<std::regex, std::string>> out;
    for (const auto& [path, method] : kRoutePatterns) out.emplace_back(std::regex(path), method);
    return out;
  }();
  return routes;
}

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

// The filters of GET /api/results and /api/results.csv; throws RequestError 400.
ResultQuery QueryOf(const Request& req, Station& station, int default_limit, int max_limit) {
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
  if (req.has_param("after")) q.after_id = IntegerParam(req, "after", 0, 0, INT64_MAX / 2);
  q.status = req.get_param_value("status");
  if (q.status.find_first_not_of("abcdefghijklmnopqrstuvwxyz_-") != std::string::npos) {
    throw RequestError(400, "status must be ok, not-ok or a status such as no_stripes, got '" + q.status + "'");
  }
  const std::string verdict = req.get_param_value("verdict");
  if (!verdict.empty()) {
    try {
      q.verdict = io::VerdictFromString(verdict);
    } catch (const Error& e) {
      throw RequestError(400, e.what());
    }
  }
  q.limit = static_cast<int>(IntegerParam(req, "limit", default_limit, 1, max_limit));
  return q;
}

// The CSV's value columns: each value of each module the query covers, in the configuration's order.
std::vector<CsvColumn> ValueColumns(Station& station, const std::string& module) {
  std::vector<CsvColumn> columns;
  for (const ModuleConfig& c : station.config().modules) {
    if (!module.empty() && c.name != module) continue;
    for (const std::string& n : station.FindModule(c.name)->value_names()) columns.push_back({c.name, n});
  }
  return columns;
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

// Why `address`:`port` cannot be listened on, found by trying to bind it the way the server does.
std::string WhyNotListening(const std::string& address, int port) {
  const std::string where = address + ":" + std::to_string(port);
  addrinfo hints{}, *found = nullptr;
  hints.ai_socktype = SOCK_STREAM;
  hints.ai_flags = AI_PASSIVE;
  if (getaddrinfo(address.c_str(), std::to_string(port).c_str(), &hints, &found) != 0 || !found) {
    return "cannot listen on " + where + ": " + address + " is not an address of this computer";
  }
  const int probe = ::socket(found->ai_family, found->ai_socktype, found->ai_protocol);
  const int yes = 1;
  setsockopt(probe, SOL_SOCKET, SO_REUSEADDR, &yes, sizeof yes);
  const int error = probe >= 0 && ::bind(probe, found->ai_addr, found->ai_addrlen) != 0 ? errno : 0;
  if (probe >= 0) ::close(probe);
  freeaddrinfo(found);
  if (error == EADDRINUSE) return "cannot listen on " + where + ": port " + std::to_string(port) + " is in use (another station or program listens there; choose another with --port)";
  if (error == EADDRNOTAVAIL) return "cannot listen on " + where + ": " + address + " is not an address of this computer";
  if (error == EACCES) return "cannot listen on " + where + ": ports below 1024 need privileges; choose another with --port";
  return "cannot listen on " + where + (error ? std::string(": ") + std::strerror(error) : std::string());
}

}  // namespace

StationServer::StationServer(Station& station, const std::string& listen, const std::string& token)
    : station_(station), listen_(listen), token_(token), server_(std::make_unique<httplib::Server>()) {
  if (token_.empty() && !IsLoopbackAddress(listen_)) {
    throw Error("listening on " + listen_ + " (beyond this computer) needs --token-file: a file whose first line is the token that "
                "measure and configuration requests must carry");
  }
  // A thread per connection: event streams and slow clients hold theirs
  // without starving anyone else (the streams are counted apart, below).
  server_->new_task_queue = [] { return new ConnectionThreads(kMaxConnections); };
  server_->set_payload_max_length(static_cast<size_t>(station_.config().max_upload_mb * 1e6));
  server_->set_tcp_nodelay(true);  // without it a keep-alive client waits on delayed ACKs, 40 ms a request
  // Each client's time is bounded: 5 s of silence while sending a request or
  // between requests ends its connection, as do 10 s without reading what it is sent.
  server_->set_read_timeout(5, 0);
  server_->set_write_timeout(10, 0);
  server_->set_keep_alive_timeout(5);
  server_->set_keep_alive_max_count(1000);
  // Not cpp-httplib's default, which adds SO_REUSEPORT: with it a second
  // station on the same port starts silently and the kernel splits the
  // connections between the two. SO_REUSEADDR alone lets a restarted station
  // take its port back at once.
  server_->set_socket_options([this](int socket) {
    const int yes = 1;
    setsockopt(socket, SOL_SOCKET, SO_REUSEADDR, &yes, sizeof yes);
    listening_socket_ = socket;
  });
  InstallRoutes();
}

StationServer::~StationServer() { Stop(); }

int StationServer::Bind(int port) {
  const int bound = port == 0 ? server_->bind_to_any_port(listen_) : (server_->bind_to_port(listen_, port) ? port : -1);
  if (bound <= 0) throw Error(WhyNotListening(listen_, port));
  // cpp-httplib listens with a backlog of 5: a burst of clients beyond it has
  // its connections dropped and retried a second later. Listening again on a
  // listening socket only sets its backlog (Linux).
  if (listening_socket_ >= 0) ::listen(listening_socket_, kListenBacklog);
  return bound;
}

void StationServer::Listen() { server_->listen_after_bind(); }

void StationServer::Stop() {
  if (server_ && server_->is_running()) server_->stop();
}

void StationServer::InstallRoutes() {
  Station& station = station_;
  // Checked from the request line and headers, before any body is read.
  server_->set_pre_routing_handler([this](const Request& req, Response& res) {
    const std::string refusal = Refusal(req, res);
    if (refusal.empty()) return httplib::Server::HandlerResponse::Unhandled;
    SendError(res, res.status, refusal);
    res.set_header("Connection", "close");  // its body, if any, is not read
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
      const std::string what = res.status == 404   ? "no such page: " + req.path
                               : res.status == 413 ? "the request is larger than max_upload_mb allows"
                                                   : "request refused";
      SendError(res, res.status, what);
    }
  });
  server_->set_logger([&station](const Request&, const Response& res) { station.metrics().CountRequest(res.status); });
  InstallModuleRoutes();
  InstallResultRoutes();
  InstallInspectionRoutes();
  InstallPageRoutes();
}

std::string StationServer::Refusal(const Request& req, Response& res) const {
  const std::string method = req.method == "HEAD" ? "GET" : req.method;
  std::string allowed;
  for (const auto& [path, methods] : Routes()) {
    if (std::regex_match(req.path, path)) allowed = methods;
  }
  if (!allowed.empty() && allowed.find(method) == std::string::npos) {
    res.status = 405;
    res.set_header("Allow", allowed.rfind("GET", 0) == 0 ? allowed + ", HEAD" : allowed);
    return req.method + " is not for " + req.path + ": it takes " + allowed;
  }
  // Changing requests carry the token when one is set (RFC 6750; the scheme's case does not matter).
  if (!token_.empty() && method != "GET") {
    const std::string given = req.get_header_value("Authorization");
    const bool bearer = given.size() > 7 && strncasecmp(given.c_str(), "Bearer ", 7) == 0;
    if (!bearer || !TokensMatch(given.substr(7), token_)) {
      res.status = 401;
      res.set_header("WWW-Authenticate", "Bearer realm=\"monosl\"");
      return "this request changes the station: send the token as 'Authorization: Bearer <token>'";
    }
  }
  if (req.has_header("Content-Length")) {
    const uint64_t length = std::strtoull(req.get_header_value("Content-Length").c_str(), nullptr, 10);
    const uint64_t most = static_cast<uint64_t>(station_.config().max_upload_mb * 1e6);
    // Far too large: refused at once, before any of it is read. Somewhat too
    // large: read and dropped first (cpp-httplib's 413), so that a client
    // that sends its whole body before reading gets the answer too.
    if (length > kReadToRefuse * most) {
      res.status = 413;
      return "the request's body is " + std::to_string(length) + " bytes, more than max_upload_mb allows (" + std::to_string(most) + ")";
    }
    // A body that is not an image (curl --data-binary and many clients say
    // application/x-www-form-urlencoded when told nothing): said here, not
    // taken for a form to parse.
    const std::string type = req.get_header_value("Content-Type");
    // Plans and inspections take JSON (a plan YAML too); a module's measure takes an image.
    const bool text_body = req.path.rfind("/api/plans", 0) == 0 || req.path.rfind("/api/inspections", 0) == 0;
    if (text_body && length > 0 && req.method == "POST" && type.rfind("application/json", 0) != 0 && type.rfind("application/yaml", 0) != 0 &&
        type.rfind("text/yaml", 0) != 0) {
      res.status = 415;
      return "send this request's body as JSON (Content-Type application/json; a plan may be application/yaml), not '" +
             (type.empty() ? std::string("none") : type) + "'";
    }
    if (!text_body && length > 0 && req.method == "POST" && type.rfind("image/", 0) != 0 && type.rfind("multipart/form-data", 0) != 0) {
      res.status = 415;
      return "send the image with Content-Type image/png, image/jpeg or image/tiff, or as the 'image' field of a multipart form "
             "(this request's Content-Type is '" + (type.empty() ? std::string("none") : type) + "'); an empty body measures from the module's source";
    }
  }
  return "";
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
    if (!station.FindModule(req.matches[1])) throw RequestError(404, "no module named '" + std::string(req.matches[1]) + "'");
    std::vector<ToleranceBand> bands;
    try {
      bands = ParseTolerances(ParseJsonText(req.body, "the request body"), "tolerances");
    } catch (const Error& e) {
      throw RequestError(400, e.what());
    }
    try {
      station.SetTolerances(req.matches[1], std::move(bands));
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
    for (const ResultRecord& r : station.store().Query(QueryOf(req, station, 100, 10000))) results.push_back(station.RecordJson(r));
    SendJson(res, {{"results", results}});
  });
  // Every result the filters select (or `limit` of them), read from the store a page at a time.
  server_->Get("/api/results.csv", [&station](const Request& req, Response& res) {
    struct Export {
      ResultQuery query;
      int64_t left;
      bool header_sent = false;
    };
    auto out = std::make_shared<Export>();
    out->query = QueryOf(req, station, kCsvPage, INT32_MAX);
    out->left = req.has_param("limit") ? out->query.limit : INT64_MAX;
    const std::vector<CsvColumn> columns = ValueColumns(station, out->query.module);
    res.set_header("Content-Disposition", "attachment; filename=\"monosl-results.csv\"");
    res.set_chunked_content_provider("text/csv", [&station, out, columns](size_t, httplib::DataSink& sink) {
      std::string text;
      if (!out->header_sent) {
        out->header_sent = true;
        text = ResultsCsvHeader(columns);
      }
      out->query.limit = static_cast<int>(std::min<int64_t>(out->left, kCsvPage));
      std::vector<ResultRecord> page = out->left > 0 ? station.store().Query(out->query) : std::vector<ResultRecord>();
      for (ResultRecord& r : page) station.CompleteValues(&r);
      text += ResultsCsvRows(page, columns);
      if (!text.empty() && !sink.write(text.data(), text.size())) return false;
      out->left -= static_cast<int64_t>(page.size());
      if (page.size() < static_cast<size_t>(out->query.limit) || out->left <= 0) {
        sink.done();
        return true;
      }
      (out->query.after_id ? out->query.after_id : out->query.before_id) = page.back().id;
      return true;
    });
  });
  server_->Get(R"(/api/results/(\d{1,15}))", [&station](const Request& req, Response& res) {
    const std::optional<ResultRecord> r = station.store().Get(std::stoll(req.matches[1]));
    if (!r) throw RequestError(404, "no result " + std::string(req.matches[1]));
    SendJson(res, station.RecordJson(*r));
  });
  server_->Get(R"(/api/results/(\d{1,15})/overlay\.(png|jpg))", [&station](const Request& req, Response& res) {
    const std::optional<ResultRecord> r = station.store().Get(std::stoll(req.matches[1]));
    const std::filesystem::path file = r ? station.OverlayFile(*r) : std::filesystem::path();
    if (file.empty() || file.extension() != "." + std::string(req.matches[2])) {
      throw RequestError(404, "no overlay kept for result " + std::string(req.matches[1]));
    }
    res.set_header("Cache-Control", "max-age=86400, immutable");  // an overlay never changes; it only goes
    res.set_content(FileContents(file), file.extension() == ".jpg" ? "image/jpeg" : "image/png");
  });
  server_->Get(R"(/api/results/(\d{1,15})/frame.png)", [&station](const Request& req, Response& res) {
    const std::optional<ResultRecord> r = station.store().Get(std::stoll(req.matches[1]));
    const std::filesystem::path file = r ? station.FrameFile(*r) : std::filesystem::path();
    if (file.empty()) throw RequestError(404, "no frame kept for result " + std::string(req.matches[1]));
    res.set_content(FileContents(file), "image/png");
  });
  server_->Get("/api/events", [this, &station](const Request& req, Response& res) {
    EventHub& hub = station.events();
    // Streams are counted apart from requests: however many pages are open, requests are answered.
    if (++event_streams_ > kMaxEventStreams) {
      --event_streams_;
      res.set_header("Retry-After", "10");
      throw RequestError(503, "too many open event streams (" + std::to_string(kMaxEventStreams) + "): close other pages of this station");
    }
    // A client of this run resumes where it was; one from an earlier run (or
    // too far behind) is told to load the state afresh, then gets what is new.
    std::optional<uint64_t> resumed;
    if (req.has_header("Last-Event-ID")) resumed = hub.Resume(req.get_header_value("Last-Event-ID"));
    const bool resync = req.has_header("Last-Event-ID") && !resumed;
    auto last = std::make_shared<uint64_t>(resumed.value_or(hub.last_id()));
    auto first = std::make_shared<bool>(true);
    res.set_header("Cache-Control", "no-cache");
    res.set_chunked_content_provider(
        "text/event-stream",
        [&hub, last, first, resync](size_t, httplib::DataSink& sink) {
      std::string text;
      if (*first) {
        *first = false;
        // The epoch comes first, so that a page knows from its first event which run it listens to.
        text = "retry: 2000\n\nevent: hello\ndata: {\"epoch\":" + std::to_string(hub.epoch()) + ",\"interval_s\":" +
               std::to_string(kEventPingS) + "}\n\n";
        if (resync) text += "event: resync\ndata: {\"reason\":\"the station restarted or the page fell behind\"}\n\n";
        return sink.write(text.data(), text.size());
      }
      const std::vector<Event> events = hub.WaitAfter(last.get(), std::chrono::seconds(kEventPingS));
      if (hub.closed()) {
        sink.done();
        return false;
      }
      // A ping is an event, not a comment, so that a page can tell a quiet stream from a broken one.
      if (events.empty()) text = "event: ping\ndata: {}\n\n";
      for (const Event& e : events) text += FormatEvent(e, hub.epoch());
      return sink.write(text.data(), text.size());
        },
        [this](bool) { --event_streams_; });
  });
  server_->Get("/metrics", [&station](const Request&, Response& res) {
    res.set_content(station.metrics().Prometheus(), "text/plain; version=0.0.4");
  });
}

namespace {

// A JSON body (or none: {}); RequestError 400.
nlohmann::json BodyJson(const Request& req) {
  if (req.body.empty()) return nlohmann::json::object();
  try {
    return ParseJsonText(req.body, "the request body");
  } catch (const Error& e) {
    throw RequestError(400, e.what());
  }
}

// A text field of a JSON body whose keys are among `keys` ("feature, reason"); RequestError 400.
std::string BodyText(const nlohmann::json& body, const char* key, const std::string& keys) {
  if (!body.is_object()) throw RequestError(400, "the body must be a JSON object {" + keys + "}");
  for (const auto& [name, unused] : body.items()) {
    const size_t at = keys.find(name);
    const bool whole = at != std::string::npos && (at == 0 || keys[at - 1] == ' ') &&
                       (at + name.size() == keys.size() || keys[at + name.size()] == ',');
    if (!whole) throw RequestError(400, "unknown key '" + name + "' (" + keys + ")");
  }
  if (!body.contains(key)) return "";
  if (!body[key].is_string()) throw RequestError(400, std::string(key) + " must be text");
  return body[key].get<std::string>();
}

int64_t SinceParam(const Request& req) {
  if (!req.has_param("since")) return 0;
  try {
    return ParseIsoTime(req.get_param_value("since"));
  } catch (const Error& e) {
    throw RequestError(400, e.what());
  }
}

}  // namespace

void StationServer::InstallInspectionRoutes() {
  Station& station = station_;
  Inspections& inspections = station.inspections();
  server_->Get("/api/plans", [&inspections](const Request&, Response& res) { SendJson(res, inspections.PlansJson()); });
  server_->Post("/api/plans", [&inspections](const Request& req, Response& res) { SendJson(res, inspections.UploadPlan(req.body), 201); });
  server_->Get(R"(/api/plans/([a-z0-9_-]{1,32}))", [&inspections](const Request& req, Response& res) {
    SendJson(res, inspections.PlanJson(req.matches[1]));
  });
  server_->Get(R"(/api/plans/([a-z0-9_-]{1,32})/picture)", [&inspections](const Request& req, Response& res) {
    const auto [bytes, type] = inspections.Picture(req.matches[1]);
    res.set_content(bytes, type);
  });
  server_->Get(R"(/api/plans/([a-z0-9_-]{1,32})/spc)", [&inspections](const Request& req, Response& res) {
    SendJson(res, inspections.Spc(req.matches[1], static_cast<int>(IntegerParam(req, "parts", 25, 2, 1000))));
  });
  server_->Post("/api/inspections", [&inspections](const Request& req, Response& res) { SendJson(res, inspections.Start(BodyJson(req)), 201); });
  server_->Get("/api/inspections", [&inspections](const Request& req, Response& res) {
    InspectionQuery q;
    q.plan = req.get_param_value("plan");
    q.part_id = req.get_param_value("part_id");
    q.since_ms = SinceParam(req);
    if (req.has_param("before")) q.before_id = IntegerParam(req, "before", 0, 0, INT64_MAX / 2);
    q.limit = static_cast<int>(IntegerParam(req, "limit", 100, 1, 1000));
    SendJson(res, inspections.List(q));
  });
  server_->Get("/api/inspections.dfq", [&inspections](const Request& req, Response& res) {
    const std::string plan = req.get_param_value("plan");
    if (plan.empty()) throw RequestError(400, "name the plan: /api/inspections.dfq?plan=<name>[&since=<ISO time>]");
    const int64_t since = SinceParam(req);
    inspections.LatestPlan(plan);  // a 404 before the answer starts
    res.set_header("Content-Disposition", "attachment; filename=\"" + plan + ".dfq\"");
    res.set_chunked_content_provider("text/plain; charset=iso-8859-1", [&inspections, plan, since](size_t, httplib::DataSink& sink) {
      inspections.Dfq(plan, since, [&sink](const std::string& text) { return text.empty() || sink.write(text.data(), text.size()); });
      sink.done();
      return true;
    });
  });
  server_->Get(R"(/api/inspections/(\d{1,15}))", [&inspections](const Request& req, Response& res) {
    SendJson(res, inspections.Get(std::stoll(req.matches[1])));
  });
  server_->Post(R"(/api/inspections/(\d{1,15})/measure)", [&inspections](const Request& req, Response& res) {
    const std::string feature = BodyText(BodyJson(req), "feature", "feature");
    SendJson(res, inspections.Measure(std::stoll(req.matches[1]), feature), 201);
  });
  server_->Post(R"(/api/inspections/(\d{1,15})/skip)", [&inspections](const Request& req, Response& res) {
    const nlohmann::json body = BodyJson(req);
    SendJson(res, inspections.Skip(std::stoll(req.matches[1]), BodyText(body, "feature", "feature, reason"), BodyText(body, "reason", "feature, reason")), 201);
  });
  server_->Get(R"(/api/inspections/(\d{1,15})/report\.html)", [&inspections](const Request& req, Response& res) {
    res.set_content(inspections.ReportHtml(std::stoll(req.matches[1])), "text/html; charset=utf-8");
  });
  server_->Get(R"(/api/inspections/(\d{1,15})/report\.pdf)", [this, &inspections](const Request& req, Response& res) {
    const std::string html = inspections.ReportHtml(std::stoll(req.matches[1]));
    const std::filesystem::path folder = std::filesystem::path(station_.config().data_dir) / "reports" / std::to_string(++reports_printed_);
    std::string pdf;
    try {
      pdf = PrintToPdf(html, folder, std::chrono::seconds(120));
    } catch (const Error& e) {
      std::error_code ec;
      std::filesystem::remove_all(folder, ec);
      throw RequestError(503, e.what());
    }
    std::error_code ec;
    std::filesystem::remove_all(folder, ec);
    res.set_header("Content-Disposition", "inline; filename=\"inspection-" + std::string(req.matches[1]) + ".pdf\"");
    res.set_content(pdf, "application/pdf");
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
