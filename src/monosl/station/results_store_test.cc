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

// Queries are written with designated initializers, the other fields at
// their defaults; GCC 12 warns of the fields left out all the same.
#pragma GCC diagnostic ignored "-Wmissing-field-initializers"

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
  r.verdict = gap < 4.2 ? gapflush::Verdict::kPass : gapflush::Verdict::kFail;
  r.result = {{"status", "ok"}, {"gap_mm", gap}, {"stripes", {{{"plane", 0}}}}};
  r.sensor_hash = "ab12";
  r.software_version = "9.9.9";
  r.frame_name = "sim:gapflush#" + std::to_string(time_ms);
  r.frame_file = module == "door" ? "door-1.png" : "";
  r.values = {{"gap_mm", gap}};
  r.tolerances = {{"gap_mm", {{"nominal", 4.0}, {"tolerance", 0.2}}}};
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
      ExecutePostgres(postgres_->uri(), "DROP TABLE IF EXISTS results; DROP TABLE IF EXISTS schema_version; DROP TABLE IF EXISTS tolerances; "
                     "DROP TABLE IF EXISTS plans; DROP TABLE IF EXISTS inspections; DROP TABLE IF EXISTS inspection_features");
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
  EXPECT_EQ(out->verdict, gapflush::Verdict::kPass);
  EXPECT_EQ(out->result, in.result);
  EXPECT_EQ(out->station, "station");
  EXPECT_EQ(out->values, in.values);
  EXPECT_EQ(out->tolerances, in.tolerances);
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
  const std::vector<ResultRecord> doors = store->Query({.module = "door"});
  ASSERT_EQ(doors.size(), 5u);
  EXPECT_EQ(doors.front().id, ids[8]);
  EXPECT_EQ(doors.back().id, ids[0]);
  EXPECT_EQ(store->Query({.since_ms = 1007}).size(), 3u);
  EXPECT_EQ(store->Query({.after_id = ids[6]}).size(), 3u);
  const std::vector<ResultRecord> two = store->Query({.limit = 2});
  ASSERT_EQ(two.size(), 2u);
  EXPECT_EQ(two[0].id, ids[9]);
  EXPECT_EQ(two[1].id, ids[8]);
  EXPECT_TRUE(store->Query({.module = "gripper"}).empty());
  const std::vector<ResultRecord> before = store->Query({.before_id = ids[3], .limit = 2});
  ASSERT_EQ(before.size(), 2u);
  EXPECT_EQ(before[0].id, ids[2]);
  EXPECT_EQ(before[1].id, ids[1]);
}

// A poller asks for what follows its cursor: the oldest first, so that
// paging on with the last id it got sees every result once.
TEST_P(StoreTest, AfterAnIdGivesTheOldestThatFollowItOldestFirst) {
  auto store = OpenResultsStore(db_);
  std::vector<int64_t> ids;
  for (int i = 0; i < 12; ++i) ids.push_back(store->Insert(Sample("door", 1000 + i, 4.0)));
  const std::vector<ResultRecord> next = store->Query({.after_id = ids[2], .limit = 3});
  ASSERT_EQ(next.size(), 3u);
  EXPECT_EQ(next[0].id, ids[3]);
  EXPECT_EQ(next[2].id, ids[5]);
  std::vector<int64_t> seen;
  for (int64_t cursor = 0;;) {
    const std::vector<ResultRecord> page = store->Query({.after_id = cursor, .limit = 5});
    if (page.empty()) break;
    for (const ResultRecord& r : page) seen.push_back(r.id);
    cursor = page.back().id;
  }
  EXPECT_EQ(seen, ids);
}

TEST_P(StoreTest, FiltersByStatusAndVerdict) {
  auto store = OpenResultsStore(db_);
  ResultRecord bad = Sample("door", 1, 4.0);
  bad.status = "no_stripes";
  bad.verdict = gapflush::Verdict::kNone;
  const int64_t not_ok = store->Insert(bad);
  const int64_t pass = store->Insert(Sample("door", 2, 4.0));
  const int64_t fail = store->Insert(Sample("door", 3, 4.5));
  auto ids = [&](const ResultQuery& q) {
    std::vector<int64_t> out;
    for (const ResultRecord& r : store->Query(q)) out.push_back(r.id);
    return out;
  };
  EXPECT_EQ(ids({.status = "ok"}), (std::vector<int64_t>{fail, pass}));
  EXPECT_EQ(ids({.status = "not-ok"}), (std::vector<int64_t>{not_ok}));
  EXPECT_EQ(ids({.status = "no_stripes"}), (std::vector<int64_t>{not_ok}));
  EXPECT_EQ(ids({.verdict = gapflush::Verdict::kFail}), (std::vector<int64_t>{fail}));
  EXPECT_EQ(ids({.status = "ok", .verdict = gapflush::Verdict::kPass}), (std::vector<int64_t>{pass}));
}

// Stations sharing one database each see their own results only.
TEST_P(StoreTest, EachStationSeesOnlyItsOwnResults) {
  auto line3 = OpenResultsStore(db_, "line3");
  auto line4 = OpenResultsStore(db_, "line4");
  const int64_t a = line3->Insert(Sample("door", 1, 4.0));
  const int64_t b = line4->Insert(Sample("door", 2, 4.5));
  EXPECT_EQ(line3->Count(), 1);
  EXPECT_EQ(line4->Count(), 1);
  ASSERT_EQ(line3->Query({.module = "door"}).size(), 1u);
  EXPECT_EQ(line3->Query({.module = "door"})[0].id, a);
  EXPECT_EQ(line3->Get(a)->station, "line3");
  EXPECT_FALSE(line3->Get(b)) << "line3 reads line4's result";
  EXPECT_EQ(line4->Query({.after_id = 0})[0].id, b);
  line3->SaveTolerances("door", {{{"gap_mm", {{"nominal", 4}, {"tolerance", 0.1}}}}, nlohmann::json::object(), 5});
  EXPECT_TRUE(line3->LoadTolerances("door"));
  EXPECT_FALSE(line4->LoadTolerances("door"));
}

TEST_P(StoreTest, KeepsTheTolerancesSetWhileRunning) {
  const nlohmann::json bands = {{"gap_mm", {{"nominal", 4.5}, {"tolerance", 0.1}}}};
  const nlohmann::json configured = {{"gap_mm", {{"nominal", 4.0}, {"tolerance", 0.2}}}};
  {
    auto store = OpenResultsStore(db_, "line3");
    EXPECT_FALSE(store->LoadTolerances("door"));
    store->SaveTolerances("door", {nlohmann::json::object(), configured, 1});
    store->SaveTolerances("door", {bands, configured, 2});  // the newest replaces it
  }
  const std::optional<StoredTolerances> kept = OpenResultsStore(db_, "line3")->LoadTolerances("door");
  ASSERT_TRUE(kept);
  EXPECT_EQ(kept->bands, bands);
  EXPECT_EQ(kept->configured, configured);
  EXPECT_EQ(kept->time_ms, 2);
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
  const std::vector<ResultRecord> old = store->Query({.module = "door"});
  ASSERT_EQ(old.size(), 1u);
  EXPECT_EQ(old[0].result["gap_mm"], 4);
  EXPECT_EQ(old[0].frame_file, "");  // the column the third step added
  EXPECT_EQ(old[0].station, "station");  // adopted by the station that upgraded the store
  EXPECT_TRUE(old[0].values.is_null());  // not kept then: the station derives them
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
      auto store = OpenResultsStore(db_, "line" + std::to_string(s));  // a connection of its own, as a second station has
      for (int i = 0; i < kEach; ++i) store->Insert(Sample("door", i, 4.0));
    });
  }
  for (auto& t : stations) t.join();
  for (int s = 0; s < kStations; ++s) {
    auto store = OpenResultsStore(db_, "line" + std::to_string(s));
    EXPECT_EQ(store->Count(), kEach);
    EXPECT_EQ(store->Query({.module = "door", .limit = 1000}).size(), size_t{kEach});
    EXPECT_EQ(store->IntegrityCheck(), "ok");
  }
}

// Plans by version, inspections, and each feature's entries: a new entry
// supersedes the feature's current one, with its result, in one transaction.
TEST_P(StoreTest, KeepsPlansInspectionsAndFeatureEntries) {
  auto store = OpenResultsStore(db_, "line1");
  auto other = OpenResultsStore(db_, "line2");
  const int64_t v1 = store->SavePlan({0, "door", "h1", "file", {{"plan", "door"}}, 10});
  const int64_t v2 = store->SavePlan({0, "door", "h2", "upload", {{"plan", "door"}, {"product", "x"}}, 20});
  store->SavePlan({0, "hood", "h3", "file", {{"plan", "hood"}}, 30});
  other->SavePlan({0, "roof", "h4", "file", {{"plan", "roof"}}, 40});
  ASSERT_EQ(store->LatestPlans().size(), 2u);
  EXPECT_EQ(store->LatestPlans()[0].id, v2);
  EXPECT_EQ(store->LatestPlan("door", "file")->id, v1);
  EXPECT_EQ(store->LatestPlan("door", "")->id, v2);
  EXPECT_EQ(store->GetPlan(v2)->plan["product"], "x");
  EXPECT_FALSE(other->GetPlan(v2)) << "a station read another's plan";

  InspectionRecord in{0, v2, "door", "VIN1", "anna", 1000, 0};
  in.id = store->InsertInspection(in);
  const int64_t second = store->InsertInspection({0, v2, "door", "VIN2", "", 2000, 0});
  EXPECT_EQ(store->GetInspection(in.id)->part_id, "VIN1");
  EXPECT_FALSE(other->GetInspection(in.id));
  InspectionQuery q;
  q.plan = "door";
  ASSERT_EQ(store->QueryInspections(q).size(), 2u);
  EXPECT_EQ(store->QueryInspections(q)[0].id, second);  // newest first
  q.part_id = "VIN1";
  EXPECT_EQ(store->QueryInspections(q).size(), 1u);

  FeatureEntry e;
  e.inspection_id = in.id;
  e.feature = "top";
  e.kind = "measured";
  e.status = "ok";
  e.verdict = gapflush::Verdict::kPass;
  e.values = {{"gap_mm", 4.05}};
  e.time_ms = 1100;
  ResultRecord result = Sample("door", 1100, 4.05);
  const FeatureEntry first = store->RecordFeature(&result, e, 0);
  EXPECT_GT(first.result_id, 0);
  EXPECT_NEAR(store->Get(first.result_id)->result["gap_mm"].get<double>(), 4.05, 1e-12);
  e.values = {{"gap_mm", 4.10}};
  const FeatureEntry again = store->RecordFeature(&result, e, 1200);
  FeatureEntry skipped = e;
  skipped.feature = "sill";
  skipped.kind = "skipped";
  skipped.reason = "no access";
  skipped.values = nlohmann::json::object();
  store->RecordFeature(nullptr, skipped, 1200);
  const std::vector<FeatureEntry> all = store->FeatureEntries(in.id);
  ASSERT_EQ(all.size(), 3u);
  EXPECT_EQ(all[0].superseded_by, again.id);
  EXPECT_EQ(all[1].superseded_by, 0);
  EXPECT_EQ(all[2].result_id, 0);
  EXPECT_EQ(all[2].reason, "no access");
  EXPECT_EQ(store->GetInspection(in.id)->completed_ms, 1200);
  const std::vector<FeatureEntry> current = store->CurrentEntries({in.id, second});
  ASSERT_EQ(current.size(), 2u);
  EXPECT_NEAR(current[0].values["gap_mm"].get<double>(), 4.10, 1e-12);
  EXPECT_TRUE(store->CurrentEntries({}).empty());
}

INSTANTIATE_TEST_SUITE_P(Stores, StoreTest, ::testing::Values("sqlite", "postgres"),
                         [](const ::testing::TestParamInfo<std::string>& p) { return p.param; });

TEST(PostgresStore, RefusesASecondStationOfTheSameName) {
  if (!testing::PostgresServer::Available()) GTEST_SKIP() << "no PostgreSQL server programs";
  testing::PostgresServer server;
  auto first = OpenPostgresStore(server.uri(), "line3");
  ExpectError([&] { OpenPostgresStore(server.uri(), "line3"); }, "a station named 'line3' already runs on this database");
  EXPECT_NO_THROW(OpenPostgresStore(server.uri(), "line4"));
  first.reset();
  EXPECT_NO_THROW(OpenPostgresStore(server.uri(), "line3"));  // free again once the first has gone
}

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
