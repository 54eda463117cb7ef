#pragma once

#include <string>

namespace monosl::testing {

// A throw-away PostgreSQL server for a test: a new cluster (Debian's
// initdb and pg_ctl) in a temporary folder, on a free port of 127.0.0.1,
// removed when the object goes. Under root the server runs as the
// `postgres` user, as initdb requires.
class PostgresServer {
 public:
  PostgresServer();  // throws std::runtime_error when the server cannot start
  ~PostgresServer();
  PostgresServer(const PostgresServer&) = delete;
  PostgresServer& operator=(const PostgresServer&) = delete;

  // postgresql://postgres@127.0.0.1:PORT/postgres
  const std::string& uri() const { return uri_; }
  // True where Debian's PostgreSQL server programs are installed.
  static bool Available();

 private:
  std::string Command(const std::string& program) const;
  std::string folder_, uri_;
  int port_ = 0;
};

// A TCP port on 127.0.0.1 that nothing listens on just now.
int FreePort();

}  // namespace monosl::testing
