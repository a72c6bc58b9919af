// The store against a real SQLite file.
#include <gtest/gtest.h>

#include <sqlite3.h>  // the result codes DatabaseError carries

#include <filesystem>

#include "store/campaign_store.hpp"
#include "store/database.hpp"
#include "store/schema.hpp"

namespace soilcal::store {
namespace {

std::string fresh_path(const std::string& name) {
  const auto p = std::filesystem::temp_directory_path() / ("soilcal_store_" + name + ".sqlite");
  for (const char* suffix : {"", "-wal", "-shm"}) std::filesystem::remove(p.string() + suffix);
  return p.string();
}

const std::vector<Migration> kMigrations{
    {1, "CREATE TABLE item (id INTEGER PRIMARY KEY, name TEXT NOT NULL, value REAL)"},
    {2, "ALTER TABLE item ADD COLUMN note TEXT"},
};

TEST(Database, WalModeAndMigrationsAppliedOnce) {
  const std::string path = fresh_path("migrate");
  {
    Database db(path);
    EXPECT_EQ(db.journal_mode(), "wal");
    EXPECT_EQ(db.user_version(), 0);
    EXPECT_EQ(db.migrate(kMigrations), 2);
    EXPECT_EQ(db.user_version(), 2);
  }
  Database again(path);
  EXPECT_EQ(again.migrate(kMigrations), 0);  // reopened: nothing to do
  again.prepare("INSERT INTO item (name, value, note) VALUES (:name, :value, :note)")
      .bind(":name", std::string("mu_s"))
      .bind(":value", 0.734)
      .bind_null(":note")
      .run();
  auto q = again.prepare("SELECT name, value, note FROM item");
  ASSERT_TRUE(q.step());
  EXPECT_EQ(q.column_text(0), "mu_s");
  EXPECT_DOUBLE_EQ(q.column_double(1), 0.734);
  EXPECT_TRUE(q.column_is_null(2));
  EXPECT_FALSE(q.step());
}

TEST(Database, TransactionRollsBackUnlessCommitted) {
  Database db(fresh_path("tx"));
  db.migrate(kMigrations);
  try {
    Transaction tx(db);
    db.exec("INSERT INTO item (name) VALUES ('lost')");
    throw std::runtime_error("crash mid-change");
  } catch (const std::runtime_error&) {
  }
  {
    Transaction tx(db);
    db.exec("INSERT INTO item (name) VALUES ('kept')");
    tx.commit();
  }
  auto q = db.prepare("SELECT group_concat(name) FROM item");
  ASSERT_TRUE(q.step());
  EXPECT_EQ(q.column_text(0), "kept");
}

TEST(Database, ErrorsNameTheStatement) {
  Database db(fresh_path("err"));
  try {
    db.prepare("SELECT * FROM missing_table");
    FAIL();
  } catch (const DatabaseError& e) {
    EXPECT_NE(std::string(e.what()).find("missing_table"), std::string::npos);
  }
  db.migrate(kMigrations);
  EXPECT_THROW(db.prepare("SELECT * FROM item WHERE id = :id").bind(":nope", std::int64_t{1}), DatabaseError);
  EXPECT_THROW(db.exec("INSERT INTO item (value) VALUES (1)"), DatabaseError);  // NOT NULL name
}

/// Statements prepared on the connection now (cached ones included).
int prepared_statements(Database& db) {
  int n = 0;
  for (sqlite3_stmt* s = sqlite3_next_stmt(db.handle(), nullptr); s; s = sqlite3_next_stmt(db.handle(), s)) ++n;
  return n;
}

TEST(Database, CachedStatementsArePreparedOnceAndResetForTheNextUse) {
  Database db(fresh_path("cache"));
  db.migrate(kMigrations);
  const std::string insert = "INSERT INTO item (name, value) VALUES (:name, :value)";
  for (int i = 0; i < 100; ++i)
    db.cached(insert)->bind(":name", "item" + std::to_string(i)).bind(":value", double(i)).run();
  EXPECT_EQ(prepared_statements(db), 1);
  // Bindings are cleared: a use that binds only :name stores NULL, not the last value (99).
  db.cached(insert)->bind(":name", std::string("no value")).run();
  {
    auto q = db.cached("SELECT value FROM item WHERE name = :name");
    q->bind(":name", std::string("no value"));
    ASSERT_TRUE(q->step());
    EXPECT_TRUE(q->column_is_null("value"));
  }
  // A use left mid-result (an exception while reading) is reset: the next one starts at the first row.
  const std::string all = "SELECT name FROM item ORDER BY id";
  try {
    auto q = db.cached(all);
    ASSERT_TRUE(q->step());
    ASSERT_TRUE(q->step());
    throw std::runtime_error("reader gave up");
  } catch (const std::runtime_error&) {
  }
  {
    auto q = db.cached(all);
    ASSERT_TRUE(q->step());
    EXPECT_EQ(q->column_text("name"), "item0");
    // The same SQL while it is in use: a second statement, not the one being read.
    auto nested = db.cached(all);
    ASSERT_TRUE(nested->step());
    EXPECT_EQ(nested->column_text("name"), "item0");
    ASSERT_TRUE(q->step());
    EXPECT_EQ(q->column_text("name"), "item1");
  }
  EXPECT_EQ(prepared_statements(db), 4);  // insert, the NULL check, and the two of `all`
}

TEST(Database, ColumnsAreReadByName) {
  Database db(fresh_path("columns"));
  db.migrate(kMigrations);
  db.exec("INSERT INTO item (name, value, note) VALUES ('mu_r', 0.2, 'rolling')");
  auto q = db.cached("SELECT note, value, name, value * 2 AS twice, id, id FROM item");
  ASSERT_TRUE(q->step());
  EXPECT_EQ(q->column_text("name"), "mu_r");
  EXPECT_DOUBLE_EQ(q->column_double("value"), 0.2);
  EXPECT_DOUBLE_EQ(q->column_double("twice"), 0.4);
  EXPECT_EQ(q->column_text_or_null("note"), "rolling");
  EXPECT_EQ(q->column("name"), 2);
  try {
    q->column_text("colour");
    FAIL();
  } catch (const DatabaseError& e) {
    EXPECT_NE(std::string(e.what()).find("no column colour"), std::string::npos) << e.what();
  }
  EXPECT_THROW(q->column_int("id"), DatabaseError);  // selected twice: ambiguous
}

TEST(Database, ErrorsCarrySqlitesExtendedResultCode) {
  Database db = open_store(fresh_path("codes"));
  CampaignStore store(db);
  const auto id = store.create_campaign("c", "{}");
  // CHECK: a state the schema does not list.
  try {
    db.cached("UPDATE campaigns SET state = :s WHERE id = :id")
        ->bind(":s", std::string("paused"))
        .bind(":id", id)
        .run();
    FAIL();
  } catch (const DatabaseError& e) {
    EXPECT_EQ(e.code, SQLITE_CONSTRAINT_CHECK) << e.what();
    EXPECT_FALSE(e.busy());
    EXPECT_NE(std::string(e.what()).find("UPDATE campaigns"), std::string::npos) << e.what();
  }
  // UNIQUE (campaign_id, name) of stages, through the repository: the second stage "pb" is
  // refused and its transaction leaves nothing behind.
  ASSERT_TRUE(store.set_campaign_state(id, "running", std::nullopt));
  ASSERT_TRUE(store.create_stage(id, "pb", "{}", {{"{}", "{}", {1}}}));
  try {
    store.create_stage(id, "pb", "{}", {{"{}", "{}", {2, 3}}});
    FAIL();
  } catch (const DatabaseError& e) {
    EXPECT_EQ(e.code, SQLITE_CONSTRAINT_UNIQUE) << e.what();
  }
  EXPECT_EQ(store.run_counts(id).total(), 1);
  EXPECT_EQ(store.stages(id).size(), 1u);
  // FOREIGN KEY: an event of a campaign that does not exist.
  try {
    db.exec("INSERT INTO events (campaign_id, at, kind, message) VALUES (999, 0, 'x', 'y')");
    FAIL();
  } catch (const DatabaseError& e) {
    EXPECT_EQ(e.code, SQLITE_CONSTRAINT_FOREIGNKEY) << e.what();
  }
}

}  // namespace
}  // namespace soilcal::store
