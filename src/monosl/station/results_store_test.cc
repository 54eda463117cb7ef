#include "monosl/station/results_store.h"

#include <gtest/gtest.h>
#include <sqlite3.h>

#include <filesystem>
#include <functional>
#include <memory>
#include <thread>

#include "monosl/core/build_parts.h"
#include "monosl/core/error.h"
#include "monosl/testing/error_message.h"
#include "monosl/testing/postgres_server.h"
#include "monosl/testing/temporary_folder.h"

#if MONOSL_WITH_POSTGRES
#include <pqxx/pqxx>
#endif

namespace monosl::station {
namespace {

// Runs `sql` on the PostgreSQL server at `uri`, in one transaction.
void ExecutePostgres(const std::string& uri, const std::string& sql) {
#if MONOSL_WITH_POSTGRES
  pqxx::connection c(uri);
  pqxx::work w(c);
  w.exec(sql);
  w.commit();
#else
  throw Error("no PostgreSQL client in this build for " + uri + ": " + sql);
#endif
}

// The store's error message contains `part`.
void ExpectError(const std::function<void()>& f, const std::string& part) {
  const std::string message = testing::ErrorMessageOf(f);
  EXPECT_NE(message.find(part), std::string::npos) << "message: '" << message << "'";
}

ResultRecord Sample(const std::string& module, int64_t time_ms, double gap) {
  ResultRecord r;
  r.module = module;
  r.time_ms = time_ms;
  r.status = "ok";
  r.verdict = gap < 4.2 ? "pass" : "fail";
  r.result = {{"status", "ok"}, {"gap_mm", gap}, {"stripes", {{{"plane", 0}}}}};
  r.sensor_hash = "ab12";
  r.software_version = "9.9.9";
  r.frame_name = "sim:gapflush#" + std::to_string(time_ms);
  r.frame_file = module == "door" ? "door-1.png" : "";
  return r;
}

// The same tests for both stores: SQLite in a temporary file, and
// PostgreSQL on a throw-away server started once for them all.
class StoreTest : public ::testing::TestWithParam<std::string> {
 protected:
  static void SetUpTestSuite() {
    if (MONOSL_WITH_POSTGRES && testing::PostgresServer::Available()) postgres_ = new testing::PostgresServer();
  }
  static void TearDownTestSuite() {
    delete postgres_;
    postgres_ = nullptr;
  }
  void SetUp() override {
    if (GetParam() == "postgres") {
      if (!MONOSL_WITH_POSTGRES) GTEST_SKIP() << "this monosl has no PostgreSQL store";
      if (!postgres_) GTEST_SKIP() << "no PostgreSQL server programs (scripts/install-deps installs them)";
      ExecutePostgres(postgres_->uri(), "DROP TABLE IF EXISTS results; DROP TABLE IF EXISTS schema_version");
      db_ = postgres_->uri();
    } else {
      temporary_ = std::make_unique<testing::TemporaryFolder>("monosl-store");
      folder_ = temporary_->path();
      db_ = (folder_ / "results.sqlite").string();
    }
  }
  // Makes the store as the first version of the schema left it, with one row.
  void MakeVersionOneStore() {
    const SchemaStep& first = SchemaSteps().front();
    const std::string row = "INSERT INTO results (module, time_ms, status, verdict, result, sensor_hash, software_version, frame_name) "
                            "VALUES ('door', 5, 'ok', 'pass', '{\"status\":\"ok\",\"gap_mm\":4}', 'h', '0.0.1', 'a.png')";
    if (GetParam() == "postgres") {
      ExecutePostgres(db_, "CREATE TABLE schema_version (version INTEGER NOT NULL); INSERT INTO schema_version VALUES (1); " +
                               std::string(first.postgres) + "; " + row);
    } else {
      sqlite3* db = nullptr;
      sqlite3_open(db_.c_str(), &db);
      const std::string sql = std::string("CREATE TABLE schema_version (version INTEGER NOT NULL); INSERT INTO schema_version VALUES (1); ") +
                              first.sqlite + "; " + row;
      ASSERT_EQ(sqlite3_exec(db, sql.c_str(), nullptr, nullptr, nullptr), SQLITE_OK);
      sqlite3_close(db);
    }
  }
  void SetVersion(int version) {
    const std::string sql = "INSERT INTO schema_version VALUES (" + std::to_string(version) + ")";
    if (GetParam() == "postgres") {
      ExecutePostgres(db_, sql);
    } else {
      sqlite3* db = nullptr;
      sqlite3_open(db_.c_str(), &db);
      sqlite3_exec(db, sql.c_str(), nullptr, nullptr, nullptr);
      sqlite3_close(db);
    }
  }

  static testing::PostgresServer* postgres_;
  std::unique_ptr<testing::TemporaryFolder> temporary_;
  std::filesystem::path folder_;
  std::string db_;
};

testing::PostgresServer* StoreTest::postgres_ = nullptr;

TEST_P(StoreTest, KeepsEveryFieldOfARecord) {
  auto store = OpenResultsStore(db_);
  const ResultRecord in = Sample("door", 1700000000123, 4.05);
  const int64_t id = store->Insert(in);
  const std::optional<ResultRecord> out = store->Get(id);
  ASSERT_TRUE(out);
  EXPECT_EQ(out->id, id);
  EXPECT_EQ(out->module, "door");
  EXPECT_EQ(out->time_ms, 1700000000123);
  EXPECT_EQ(out->status, "ok");
  EXPECT_EQ(out->verdict, "pass");
  EXPECT_EQ(out->result, in.result);
  EXPECT_EQ(out->sensor_hash, "ab12");
  EXPECT_EQ(out->software_version, "9.9.9");
  EXPECT_EQ(out->frame_name, in.frame_name);
  EXPECT_EQ(out->frame_file, "door-1.png");
  EXPECT_FALSE(store->Get(id + 1000));
  EXPECT_EQ(store->Count(), 1);
  EXPECT_EQ(store->IntegrityCheck(), "ok");
}

TEST_P(StoreTest, QueriesByModuleTimeIdAndLimitNewestFirst) {
  auto store = OpenResultsStore(db_);
  std::vector<int64_t> ids;
  for (int i = 0; i < 10; ++i) ids.push_back(store->Insert(Sample(i % 2 ? "panel" : "door", 1000 + i, 4.0 + 0.01 * i)));
  const std::vector<ResultRecord> doors = store->Query({"door", 0, 0, 100});
  ASSERT_EQ(doors.size(), 5u);
  EXPECT_EQ(doors.front().id, ids[8]);
  EXPECT_EQ(doors.back().id, ids[0]);
  EXPECT_EQ(store->Query({"", 1007, 0, 100}).size(), 3u);
  EXPECT_EQ(store->Query({"", 0, ids[6], 100}).size(), 3u);
  const std::vector<ResultRecord> two = store->Query({"", 0, 0, 2});
  ASSERT_EQ(two.size(), 2u);
  EXPECT_EQ(two[0].id, ids[9]);
  EXPECT_EQ(two[1].id, ids[8]);
  EXPECT_TRUE(store->Query({"gripper", 0, 0, 100}).empty());
}

TEST_P(StoreTest, SchemaIsCurrentAndReopeningKeepsTheData) {
  { OpenResultsStore(db_)->Insert(Sample("door", 1, 4.0)); }
  auto store = OpenResultsStore(db_);
  EXPECT_EQ(store->SchemaVersion(), SchemaSteps().back().version);
  EXPECT_EQ(store->Count(), 1);
}

TEST_P(StoreTest, MigratesAStoreOfTheFirstSchema) {
  MakeVersionOneStore();
  auto store = OpenResultsStore(db_);
  EXPECT_EQ(store->SchemaVersion(), SchemaSteps().back().version);
  const std::vector<ResultRecord> old = store->Query({"door", 0, 0, 10});
  ASSERT_EQ(old.size(), 1u);
  EXPECT_EQ(old[0].result["gap_mm"], 4);
  EXPECT_EQ(old[0].frame_file, "");  // the column the third step added
  const int64_t id = store->Insert(Sample("door", 6, 4.1));
  EXPECT_EQ(store->Get(id)->frame_file, "door-1.png");
}

TEST_P(StoreTest, RefusesAStoreOfANewerSchema) {
  { OpenResultsStore(db_); }
  SetVersion(SchemaSteps().back().version + 1);
  ExpectError([&] { OpenResultsStore(db_); }, "newer than this monosl's");
}

TEST_P(StoreTest, StationsWritingAtOnceLoseNothing) {
  { OpenResultsStore(db_); }
  constexpr int kStations = 3, kEach = 40;
  std::vector<std::thread> stations;
  for (int s = 0; s < kStations; ++s) {
    stations.emplace_back([&, s] {
      auto store = OpenResultsStore(db_);  // a connection of its own, as a second station has
      for (int i = 0; i < kEach; ++i) store->Insert(Sample("m" + std::to_string(s), i, 4.0));
    });
  }
  for (auto& t : stations) t.join();
  auto store = OpenResultsStore(db_);
  EXPECT_EQ(store->Count(), kStations * kEach);
  for (int s = 0; s < kStations; ++s) EXPECT_EQ(store->Query({"m" + std::to_string(s), 0, 0, 1000}).size(), size_t{kEach});
  EXPECT_EQ(store->IntegrityCheck(), "ok");
}

INSTANTIATE_TEST_SUITE_P(Stores, StoreTest, ::testing::Values("sqlite", "postgres"),
                         [](const ::testing::TestParamInfo<std::string>& p) { return p.param; });

TEST(SqliteStore, ExplainsAFolderThatCannotHoldIt) {
  ExpectError([] { OpenSqliteStore("/proc/monosl/results.sqlite"); }, "cannot open the results store");
}

TEST(PostgresStore, ExplainsAServerThatIsNotThereWithoutItsPassword) {
  if (!MONOSL_WITH_POSTGRES) GTEST_SKIP() << "this monosl has no PostgreSQL store";
  const std::string uri = "postgresql://user:secret@127.0.0.1:" + std::to_string(testing::FreePort()) + "/x";
  try {
    OpenPostgresStore(uri);
    FAIL() << "opened a store on a port nothing listens on";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("cannot open the results store"), std::string::npos) << e.what();
    EXPECT_EQ(std::string(e.what()).find("secret"), std::string::npos) << e.what();
  }
}

TEST(PostgresStore, IsRefusedInOneLineWithoutPostgres) {
  if (MONOSL_WITH_POSTGRES) GTEST_SKIP() << "this monosl has a PostgreSQL store";
  ExpectError([] { OpenResultsStore("postgresql://gauge@db.plant/results"); }, "monosl was built without PostgreSQL (");
}

}  // namespace
}  // namespace monosl::station
