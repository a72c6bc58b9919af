#pragma once
/// RAII SQLite connection, prepared statements and transactions (after SQLiteCpp).
/// The only place in soilcal that includes sqlite3.h.

#include <cstdint>
#include <functional>
#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <stdexcept>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

struct sqlite3;
struct sqlite3_stmt;

namespace soilcal::store {

/// An SQLite error with the statement or operation that failed.
struct DatabaseError : std::runtime_error {
  explicit DatabaseError(const std::string& what, int code = 0) : std::runtime_error(what), code(code) {}
  int code;  ///< SQLite's extended result code (SQLITE_CONSTRAINT_FOREIGNKEY, ...), 0 if none
  /// SQLITE_BUSY or SQLITE_LOCKED: another connection held the lock past the busy timeout.
  bool busy() const { return (code & 0xff) == 5 || (code & 0xff) == 6; }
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

  /// Result columns by name: the AS alias, or the column's own name. The names are read from
  /// SQLite once per statement (a cached statement keeps them); a name the result does not have,
  /// or has twice, throws DatabaseError.
  int column(std::string_view name) const;
  std::int64_t column_int(std::string_view name) const { return column_int(column(name)); }
  double column_double(std::string_view name) const { return column_double(column(name)); }
  std::string column_text(std::string_view name) const { return column_text(column(name)); }
  bool column_is_null(std::string_view name) const { return column_is_null(column(name)); }
  std::optional<std::string> column_text_or_null(std::string_view name) const;
  std::optional<double> column_double_or_null(std::string_view name) const;

 private:
  int index_of(const std::string& name) const;
  struct Finalizer {
    void operator()(sqlite3_stmt* s) const;
  };
  sqlite3* db_;
  std::unique_ptr<sqlite3_stmt, Finalizer> stmt_;
  std::string sql_;
  mutable std::map<std::string, int, std::less<>> columns_;  ///< by name; -1: the name is ambiguous
};

/// Prepared statements of one connection, by SQL text, ready for reuse.
class StatementCache {
 public:
  /// The idle statements of one SQL text (a map node: its address never changes).
  using Idle = std::vector<Statement>;
  /// An idle statement for `sql`, or nullopt; `slot` is where to give it back.
  std::optional<Statement> take(std::string_view sql, Idle*& slot);
  void give_back(Idle& slot, Statement s);

 private:
  std::mutex mutex_;
  std::map<std::string, Idle, std::less<>> idle_;
};

/// A statement lent from its connection's cache: on destruction it is reset, its bindings are
/// cleared and it goes back for the next use. Nested uses of the same SQL get their own statement.
class CachedStatement {
 public:
  CachedStatement(StatementCache& cache, StatementCache::Idle& slot, Statement s)
      : cache_(&cache), slot_(&slot), statement_(std::move(s)) {}
  CachedStatement(CachedStatement&& o) noexcept
      : cache_(std::exchange(o.cache_, nullptr)), slot_(o.slot_), statement_(std::move(o.statement_)) {}
  CachedStatement& operator=(CachedStatement&&) = delete;
  ~CachedStatement();
  Statement& operator*() { return statement_; }
  Statement* operator->() { return &statement_; }

 private:
  StatementCache* cache_;
  StatementCache::Idle* slot_;
  Statement statement_;
};
/// One schema step: applied in order, each in its own transaction, tracked by PRAGMA user_version.
struct Migration {
  int version;
  std::string sql;
  /// Rebuilds a table that others reference (SQLite's 12-step ALTER): foreign keys are switched
  /// off around the transaction, and checked with PRAGMA foreign_key_check before the commit.
  bool rebuilds_tables = false;
};

class Database {
 public:
  /// Opens (creating) the file in WAL mode with a busy timeout and foreign keys on.
  explicit Database(const std::string& path, int busy_timeout_ms = 5000);

  void exec(const std::string& sql);
  /// A new statement, finalized when it goes (one-off statements: PRAGMAs, migrations).
  Statement prepare(const std::string& sql) { return Statement(db_.get(), sql); }
  /// The repositories' statements: prepared once per connection and reused (see CachedStatement).
  CachedStatement cached(std::string_view sql);
  std::int64_t last_insert_id() const;
  int changes() const;

  int user_version();
  /// Applies the migrations above the current user_version; returns how many were applied.
  int migrate(const std::vector<Migration>& migrations);
  std::string journal_mode();

  sqlite3* handle() const { return db_.get(); }
  /// SQLite's extended result code of the last failed call on this connection.
  int error_code() const;

 private:
  struct Closer {
    void operator()(sqlite3* db) const;
  };
  std::unique_ptr<sqlite3, Closer> db_;
  // After db_: destroyed first, so the statements are finalized before the connection closes.
  std::unique_ptr<StatementCache> cache_ = std::make_unique<StatementCache>();
};

/// Connections to one database file for threads that each need their own (the HTTP workers):
/// acquire() hands out an idle one or opens a new one; the lease gives it back. SQLite in WAL mode
/// lets these readers run while a writer commits, instead of queueing behind one mutex.
class ConnectionPool {
 public:
  explicit ConnectionPool(std::string path, std::size_t max_idle = 64) : path_(std::move(path)), max_idle_(max_idle) {}

  class Lease {
   public:
    Lease(ConnectionPool& pool, std::unique_ptr<Database> db) : pool_(&pool), db_(std::move(db)) {}
    Lease(Lease&&) noexcept = default;
    Lease& operator=(Lease&&) noexcept = delete;
    ~Lease();
    Database& operator*() const { return *db_; }
    Database* operator->() const { return db_.get(); }

   private:
    ConnectionPool* pool_;
    std::unique_ptr<Database> db_;
  };
  Lease acquire();

 private:
  std::string path_;
  std::size_t max_idle_;
  std::mutex mutex_;
  std::vector<std::unique_ptr<Database>> idle_;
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
