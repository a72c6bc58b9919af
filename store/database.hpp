#pragma once
/// RAII SQLite connection, prepared statements and transactions (after SQLiteCpp).
/// The only place in soilcal that includes sqlite3.h.

#include <cstdint>
#include <functional>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

struct sqlite3;
struct sqlite3_stmt;

namespace soilcal::store {

/// An SQLite error with the statement or operation that failed.
struct DatabaseError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

class Statement {
 public:
  Statement(sqlite3* db, const std::string& sql);
  Statement(Statement&&) noexcept = default;
  Statement& operator=(Statement&&) noexcept = default;

  /// Named binds (":campaign_id"); throws DatabaseError for a name the SQL does not use.
  Statement& bind(const std::string& name, std::int64_t value);
  Statement& bind(const std::string& name, double value);
  Statement& bind(const std::string& name, const std::string& value);
  Statement& bind_null(const std::string& name);
  /// Advances to the next row; false when done.
  bool step();
  /// Runs a statement that returns no rows.
  void run();
  void reset();

  std::int64_t column_int(int i) const;
  double column_double(int i) const;
  std::string column_text(int i) const;
  bool column_is_null(int i) const;

 private:
  int index_of(const std::string& name) const;
  struct Finalizer {
    void operator()(sqlite3_stmt* s) const;
  };
  sqlite3* db_;
  std::unique_ptr<sqlite3_stmt, Finalizer> stmt_;
  std::string sql_;
};

/// One schema step: applied in order, each in its own transaction, tracked by PRAGMA user_version.
struct Migration {
  int version;
  std::string sql;
};

class Database {
 public:
  /// Opens (creating) the file in WAL mode with a busy timeout and foreign keys on.
  explicit Database(const std::string& path, int busy_timeout_ms = 5000);

  void exec(const std::string& sql);
  Statement prepare(const std::string& sql) { return Statement(db_.get(), sql); }
  std::int64_t last_insert_id() const;
  int changes() const;

  int user_version();
  /// Applies the migrations above the current user_version; returns how many were applied.
  int migrate(const std::vector<Migration>& migrations);
  std::string journal_mode();

  sqlite3* handle() const { return db_.get(); }

 private:
  struct Closer {
    void operator()(sqlite3* db) const;
  };
  std::unique_ptr<sqlite3, Closer> db_;
};

/// BEGIN IMMEDIATE on construction; rolls back on destruction unless commit() was called, so
/// every state change is one transaction and an exception leaves the database unchanged.
class Transaction {
 public:
  explicit Transaction(Database& db);
  ~Transaction();
  Transaction(const Transaction&) = delete;
  Transaction& operator=(const Transaction&) = delete;
  void commit();

 private:
  Database& db_;
  bool done_ = false;
};

}  // namespace soilcal::store
