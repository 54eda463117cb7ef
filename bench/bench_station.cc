// The station's read API under load: 500 requests/s of the page's reads
// (results, modules, one result, metrics) while one module measures
// continuously, with the server's memory watched throughout.
//
//   build/bench/bench_station [SECONDS=60] [RATE=500]
//
// Baseline, same run: the same load on the same store with no module
// measuring. Targets: p99 < 50 ms at 500 requests/s; RSS growth < 5 % over
// 10 minutes (SECONDS=600).
#include <httplib.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <mutex>
#include <regex>
#include <string>
#include <thread>
#include <vector>

#include "monosl/core/statistics.h"

extern char** environ;

namespace {

using Clock = std::chrono::steady_clock;

struct Server {
  pid_t pid = 0;
  int port = 0;
};

// Starts `monosl serve --config CONFIG --port 0` and reads the port it prints.
Server StartServer(const std::string& config, const std::string& data) {
  int out[2];
  if (pipe(out) != 0) throw std::runtime_error("pipe");
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_adddup2(&actions, out[1], 1);
  posix_spawn_file_actions_addclose(&actions, out[0]);
  std::vector<std::string> args = {MONOSL_CLI, "serve", "--config", config, "--port", "0", "--data", data};
  std::vector<char*> argv;
  for (std::string& a : args) argv.push_back(a.data());
  argv.push_back(nullptr);
  Server s;
  if (posix_spawn(&s.pid, MONOSL_CLI, &actions, nullptr, argv.data(), environ) != 0) throw std::runtime_error("cannot start monosl serve");
  close(out[1]);
  std::string text;
  char c;
  const std::regex open_line("open http://[^:]+:([0-9]+)/");
  std::smatch m;
  while (read(out[0], &c, 1) == 1) {
    text += c;
    if (c == '\n' && std::regex_search(text, m, open_line)) break;
  }
  if (!std::regex_search(text, m, open_line)) throw std::runtime_error("monosl serve did not start: " + text);
  s.port = std::stoi(m[1]);
  return s;
}

void StopServer(const Server& s) {
  kill(s.pid, SIGTERM);
  int status = 0;
  waitpid(s.pid, &status, 0);
}

double RssMb(pid_t pid) {
  std::ifstream status("/proc/" + std::to_string(pid) + "/status");
  std::string line;
  while (std::getline(status, line)) {
    if (line.rfind("VmRSS:", 0) == 0) return std::stod(line.substr(6)) / 1024.0;
  }
  return 0;
}

struct LoadResult {
  std::vector<double> latencies_ms;
  int errors = 0;
  double seconds = 0;
  std::vector<double> rss_mb;  // every 5 s
};

// Open-loop load: request i is due at start + i / rate whatever happened to
// the earlier ones, and its latency counts from when it was due.
LoadResult Load(const Server& server, double seconds, double rate) {
  constexpr int kClients = 8;
  LoadResult result;
  std::mutex mutex;
  std::atomic<long> latest_id{1};
  const Clock::time_point start = Clock::now() + std::chrono::milliseconds(200);
  const long total = static_cast<long>(seconds * rate);
  std::vector<std::thread> clients;
  for (int k = 0; k < kClients; ++k) {
    clients.emplace_back([&, k] {
      httplib::Client client("127.0.0.1", server.port);
      client.set_keep_alive(true);
      client.set_tcp_nodelay(true);
      std::vector<double> mine;
      int errors = 0;
      for (long i = k; i < total; i += kClients) {
        const Clock::time_point due = start + std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(i / rate));
        std::this_thread::sleep_until(due);
        std::string path;
        switch (i % 4) {
          case 0: path = "/api/results?limit=20"; break;
          case 1: path = "/api/modules"; break;
          case 2: path = "/api/results/" + std::to_string(latest_id.load()); break;
          default: path = "/metrics"; break;
        }
        const httplib::Result r = client.Get(path.c_str());
        mine.push_back(std::chrono::duration<double, std::milli>(Clock::now() - due).count());
        if (!r || r->status != 200) {
          ++errors;
        } else if (i % 4 == 0) {
          const size_t at = r->body.find("\"id\":");
          if (at != std::string::npos) latest_id = std::atol(r->body.c_str() + at + 5);
        }
      }
      std::lock_guard<std::mutex> lock(mutex);
      result.latencies_ms.insert(result.latencies_ms.end(), mine.begin(), mine.end());
      result.errors += errors;
    });
  }
  std::atomic<bool> done{false};
  std::thread watcher([&] {
    while (!done) {
      result.rss_mb.push_back(RssMb(server.pid));
      for (int i = 0; i < 50 && !done; ++i) std::this_thread::sleep_for(std::chrono::milliseconds(100));
    }
  });
  for (auto& c : clients) c.join();
  result.seconds = std::chrono::duration<double>(Clock::now() - start).count();
  done = true;
  watcher.join();
  std::sort(result.latencies_ms.begin(), result.latencies_ms.end());
  return result;
}

void Print(const char* what, const LoadResult& r) {
  const auto& l = r.latencies_ms;
  std::printf("%-32s %6zu requests in %5.1f s (%5.0f/s), %d errors; latency p50 %6.2f  p95 %6.2f  p99 %6.2f  max %7.2f ms\n", what, l.size(),
              r.seconds, l.size() / r.seconds, r.errors, monosl::Percentile(l, 0.5), monosl::Percentile(l, 0.95), monosl::Percentile(l, 0.99), l.empty() ? 0 : l.back());
}

void WriteConfig(const std::string& path, const std::string& trigger) {
  std::ofstream(path) << "station: bench\nmodules:\n  - name: door\n    measure: gapflush\n"
                         "    source: sim:gapflush?gap=4.1&flush=0.3&frames=50&sweep=5\n    trigger: "
                      << trigger << "\n    tolerances: {gap_mm: {nominal: 4.0, tolerance: 0.2}}\n";
}

}  // namespace

int main(int argc, char** argv) {
  const double seconds = argc > 1 ? std::atof(argv[1]) : 60;
  const double rate = argc > 2 ? std::atof(argv[2]) : 500;
  const std::filesystem::path folder = std::filesystem::temp_directory_path() / ("monosl-bench-station-" + std::to_string(getpid()));
  std::filesystem::create_directories(folder);
  const std::string data = (folder / "data").string();

  WriteConfig((folder / "measuring.yaml").string(), "continuous");
  const Server measuring = StartServer((folder / "measuring.yaml").string(), data);
  std::this_thread::sleep_for(std::chrono::seconds(3));  // a few results in the store first
  const LoadResult main = Load(measuring, seconds, rate);
  StopServer(measuring);

  WriteConfig((folder / "idle.yaml").string(), "request");
  const Server idle = StartServer((folder / "idle.yaml").string(), data);
  const LoadResult baseline = Load(idle, std::min(seconds, 20.0), rate);
  StopServer(idle);

  std::printf("monosl serve, read API at %.0f requests/s (8 keep-alive clients, open loop)\n", rate);
  Print("one module measuring:", main);
  Print("baseline, none measuring:", baseline);
  std::printf("p99 ratio measuring / baseline: %.2f×   (target: p99 < 50 ms)\n",
              monosl::Percentile(main.latencies_ms, 0.99) / std::max(1e-9, monosl::Percentile(baseline.latencies_ms, 0.99)));
  // Memory from the first sample after a tenth of the run (caches warm) to the last.
  const std::vector<double>& rss = main.rss_mb;
  if (rss.size() >= 3) {
    const double first = rss[std::max<size_t>(1, rss.size() / 10)], last = rss.back();
    std::printf("server RSS %.1f MB → %.1f MB over %.0f s: %+.1f %%   (target: < 5 %% over 600 s)\n", first, last, main.seconds,
                100.0 * (last - first) / first);
    std::printf("server RSS every minute (MB):");
    for (size_t i = 0; i < rss.size(); i += 12) std::printf(" %.1f", rss[i]);
    std::printf("\n");
  }
  std::filesystem::remove_all(folder);
  return 0;
}
