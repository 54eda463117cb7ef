// monosl serve — the measurement station: modules, web page, results store, MQTT.
#include <malloc.h>

#include <csignal>
#include <cstdio>
#include <memory>
#include <pthread.h>
#include <thread>

#include "cli_util.h"
#include "monosl/core/error.h"
#include "monosl/station/access.h"
#include "monosl/station/http_server.h"
#include "monosl/station/station.h"

namespace monosl::cli {
namespace {

struct ServeCliOptions {
  std::string config;
  bool demo = false;
  std::optional<std::string> listen, data, db, mqtt, token_file;
  std::optional<int> port;
  std::optional<double> keep_frames_mb;
};

station::StationConfig ConfigOf(const ServeCliOptions& o) {
  if (o.demo == !o.config.empty()) throw Error("give --config station.yaml, or --demo for a simulated three-module station");
  station::StationConfig c = o.demo ? station::DemoStationConfig() : station::LoadStationConfig(o.config);
  if (o.listen) c.listen = *o.listen;
  if (o.port) c.port = *o.port;
  if (o.data) c.data_dir = *o.data;
  if (o.db) c.db = *o.db;
  if (o.mqtt) c.mqtt = *o.mqtt;
  if (o.token_file) c.token_file = *o.token_file;
  if (o.keep_frames_mb) c.keep_frames_mb = *o.keep_frames_mb;
  station::CheckStationConfig(c, o.demo ? "--demo" : o.config);
  return c;
}

void Run(const ServeCliOptions& o) {
  const station::StationConfig config = ConfigOf(o);
  // A station runs for months: frames (megabytes each) are given back to the
  // system when freed, rather than glibc raising its mmap threshold and
  // keeping them in heaps that fragment and creep upwards.
  mallopt(M_MMAP_THRESHOLD, 1 << 20);
  mallopt(M_ARENA_MAX, 4);
  const std::string token = config.token_file.empty() ? "" : station::ReadTokenFile(config.token_file);
  // SIGINT and SIGTERM are taken by one thread, which stops the server;
  // every other thread (made after this) has them blocked.
  sigset_t stop_signals;
  sigemptyset(&stop_signals);
  sigaddset(&stop_signals, SIGINT);
  sigaddset(&stop_signals, SIGTERM);
  pthread_sigmask(SIG_BLOCK, &stop_signals, nullptr);

  station::Station station(config);
  station::StationServer server(station, config.listen, token);
  const int port = server.Bind(config.port);
  station.Start();
  std::printf("monosl serve: station %s, %zu module%s, results in %s\n", config.name.c_str(), config.modules.size(),
              config.modules.size() == 1 ? "" : "s", station.store().description().c_str());
  std::printf("monosl serve: open http://%s:%d/\n", config.listen.find(':') == std::string::npos ? config.listen.c_str() : ("[" + config.listen + "]").c_str(), port);
  std::fflush(stdout);
  std::thread watcher([&] {
    int signal = 0;
    sigwait(&stop_signals, &signal);
    server.Stop();
  });
  server.Listen();
  station.Stop();
  pthread_kill(watcher.native_handle(), SIGTERM);  // wakes the watcher when the server stopped by itself
  watcher.join();
  std::fprintf(stderr, "monosl serve: stopped\n");
}

}  // namespace

void AddServeCommand(CLI::App& app) {
  auto o = std::make_shared<ServeCliOptions>();
  CLI::App* command = app.add_subcommand("serve", "Run a measurement station: sensor modules, a web page, a results store, MQTT");
  command->add_option("--config", o->config, "the station's configuration (YAML or JSON, docs/station.md)");
  command->add_flag("--demo", o->demo, "a simulated station of three modules: gap & flush, surface, slip");
  command->add_option("--listen", o->listen, "the address to listen on (default 127.0.0.1; beyond it --token-file is needed)");
  command->add_option("--port", o->port, "the port, 0…65535 (default 8080; 0: any free port)")->check(CLI::Range(0, 65535));
  command->add_option("--data", o->data, "the folder of the store, overlays and kept frames (default monosl-data)");
  command->add_option("--db", o->db, "the results store: an SQLite file (default <data>/results.sqlite) or postgresql://…");
  command->add_option("--mqtt", o->mqtt, "publish each result to an MQTT broker, host:port");
  command->add_option("--token-file", o->token_file, "a file whose first line is the token for requests that change anything");
  command->add_option("--keep-frames-mb", o->keep_frames_mb, "keep the measured frames, the oldest removed beyond this many MB, 0…1e6 (default 0: none)");
  command->footer("The web page is at http://ADDRESS:PORT/; the API is in docs/station.md.");
  command->callback([o] { Run(*o); });
}

}  // namespace monosl::cli
