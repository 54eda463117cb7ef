#include "monosl/testing/postgres_server.h"

#include <arpa/inet.h>
#include <netinet/in.h>
#include <pwd.h>
#include <sys/socket.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <stdexcept>

namespace monosl::testing {
namespace {

constexpr const char* kBin = "/usr/lib/postgresql/15/bin/";

void Run(const std::string& command) {
  if (std::system(command.c_str()) != 0) throw std::runtime_error("the test's PostgreSQL server: failed: " + command);
}

}  // namespace

int FreePort() {
  const int fd = socket(AF_INET, SOCK_STREAM, 0);
  sockaddr_in address{};
  address.sin_family = AF_INET;
  address.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  socklen_t length = sizeof address;
  if (fd < 0 || bind(fd, reinterpret_cast<sockaddr*>(&address), sizeof address) != 0 ||
      getsockname(fd, reinterpret_cast<sockaddr*>(&address), &length) != 0) {
    throw std::runtime_error("no free port on 127.0.0.1");
  }
  const int port = ntohs(address.sin_port);
  close(fd);
  return port;
}

bool PostgresServer::Available() { return std::filesystem::exists(std::string(kBin) + "initdb"); }

std::string PostgresServer::Command(const std::string& program) const {
  const std::string path = std::string(kBin) + program;
  return geteuid() == 0 ? "runuser -u postgres -- " + path : path;
}

PostgresServer::PostgresServer() {
  char pattern[] = "/tmp/monosl-pg-XXXXXX";
  if (!mkdtemp(pattern)) throw std::runtime_error("cannot make a folder for the test's PostgreSQL server");
  folder_ = pattern;
  if (geteuid() == 0) {
    const passwd* postgres = getpwnam("postgres");
    if (!postgres || chown(folder_.c_str(), postgres->pw_uid, postgres->pw_gid) != 0) {
      throw std::runtime_error("the test's PostgreSQL server needs the postgres user (Debian's postgresql package)");
    }
  }
  port_ = FreePort();
  Run(Command("initdb") + " -D " + folder_ + "/data -A trust -U postgres --no-sync > " + folder_ + "/initdb.log 2>&1");
  Run(Command("pg_ctl") + " -D " + folder_ + "/data -w -l " + folder_ + "/server.log -o \"-p " + std::to_string(port_) + " -k " + folder_ +
      " -c listen_addresses=127.0.0.1 -c fsync=off\" start > /dev/null");
  uri_ = "postgresql://postgres@127.0.0.1:" + std::to_string(port_) + "/postgres";
}

PostgresServer::~PostgresServer() {
  if (!uri_.empty()) std::system((Command("pg_ctl") + " -D " + folder_ + "/data -m immediate stop > /dev/null 2>&1").c_str());
  std::error_code ec;
  std::filesystem::remove_all(folder_, ec);
}

}  // namespace monosl::testing
