// The store against a real SQLite file.
#include <gtest/gtest.h>

#include <filesystem>

#include "store/database.hpp"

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
      .bind(":name", std::string("mu_s")).bind(":value", 0.734).bind_null(":note").run();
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

}  // namespace
}  // namespace soilcal::store
