#pragma once

#include <atomic>
#include <memory>
#include <string>

namespace httplib {
class Server;
struct Request;
struct Response;
}

namespace monosl::station {

class Station;

// The station's HTTP side (docs/station.md "HTTP API"): the API, the event
// stream, the metrics and the web page. Listens on localhost unless told
// otherwise; beyond localhost every request that changes anything needs
// the token.
class StationServer {
 public:
  // `token` empty: none asked for (allowed only on a loopback address).
  // Throws monosl::Error for a token missing beyond localhost.
  StationServer(Station& station, const std::string& listen, const std::string& token);
  ~StationServer();

  // Binds the address (`port` 0: any free port) and returns the port. Throws monosl::Error.
  int Bind(int port);
  // Serves until Stop (from another thread or a signal's watcher).
  void Listen();
  void Stop();

 private:
  void InstallRoutes();
  void InstallResultRoutes();
  void InstallModuleRoutes();
  void InstallPageRoutes();
  // Why the request is refused before its body is read (405, 401, 413, 415),
  // with res.status set; empty when it is not.
  std::string Refusal(const httplib::Request& req, httplib::Response& res) const;

  Station& station_;
  std::string listen_, token_;
  std::unique_ptr<httplib::Server> server_;
  int listening_socket_ = -1;
  std::atomic<int> event_streams_{0};
  static constexpr int kListenBacklog = 1024;
};

}  // namespace monosl::station
