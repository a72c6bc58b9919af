#include "store/database.hpp"

#include <sqlite3.h>

namespace soilcal::store {
namespace {

[[noreturn]] void fail(sqlite3* db, const std::string& what) {
  throw DatabaseError(what + ": " + (db ? sqlite3_errmsg(db) : "out of memory"),
                      db ? sqlite3_extended_errcode(db) : SQLITE_NOMEM);
}

}  // namespace

void Statement::Finalizer::operator()(sqlite3_stmt* s) const { sqlite3_finalize(s); }
void Database::Closer::operator()(sqlite3* db) const { sqlite3_close_v2(db); }

Statement::Statement(sqlite3* db, const std::string& sql) : db_(db), sql_(sql) {
  sqlite3_stmt* raw = nullptr;
  if (sqlite3_prepare_v2(db, sql.c_str(), static_cast<int>(sql.size()), &raw, nullptr) != SQLITE_OK)
    fail(db, "prepare '" + sql + "'");
  stmt_.reset(raw);
}

int Statement::index_of(const std::string& name) const {
  const int i = sqlite3_bind_parameter_index(stmt_.get(), name.c_str());
  if (i == 0) throw DatabaseError("no parameter " + name + " in '" + sql_ + "'");
  return i;
}

Statement& Statement::bind(const std::string& name, std::int64_t v) {
  if (sqlite3_bind_int64(stmt_.get(), index_of(name), v) != SQLITE_OK) fail(db_, "bind " + name);
  return *this;
}
Statement& Statement::bind(const std::string& name, double v) {
  if (sqlite3_bind_double(stmt_.get(), index_of(name), v) != SQLITE_OK) fail(db_, "bind " + name);
  return *this;
}
Statement& Statement::bind(const std::string& name, const std::string& v) {
  if (sqlite3_bind_text(stmt_.get(), index_of(name), v.data(), static_cast<int>(v.size()), SQLITE_TRANSIENT) !=
      SQLITE_OK)
    fail(db_, "bind " + name);
  return *this;
}
Statement& Statement::bind_null(const std::string& name) {
  if (sqlite3_bind_null(stmt_.get(), index_of(name)) != SQLITE_OK) fail(db_, "bind " + name);
  return *this;
}

bool Statement::step() {
  const int rc = sqlite3_step(stmt_.get());
  if (rc == SQLITE_ROW) return true;
  if (rc == SQLITE_DONE) return false;
  fail(db_, "step '" + sql_ + "'");
}

void Statement::run() {
  while (step()) {
  }
  reset();
}

void Statement::reset() {
  sqlite3_reset(stmt_.get());
  sqlite3_clear_bindings(stmt_.get());
}

std::int64_t Statement::column_int(int i) const { return sqlite3_column_int64(stmt_.get(), i); }
double Statement::column_double(int i) const { return sqlite3_column_double(stmt_.get(), i); }
std::string Statement::column_text(int i) const {
  const auto* p = sqlite3_column_text(stmt_.get(), i);
  return p ? std::string(reinterpret_cast<const char*>(p),
                         static_cast<std::size_t>(sqlite3_column_bytes(stmt_.get(), i)))
           : std::string();
}
bool Statement::column_is_null(int i) const { return sqlite3_column_type(stmt_.get(), i) == SQLITE_NULL; }

int Statement::column(std::string_view name) const {
  if (columns_.empty()) {
    const int n = sqlite3_column_count(stmt_.get());
    for (int i = 0; i < n; ++i) {
      const char* c = sqlite3_column_name(stmt_.get(), i);
      if (!c) fail(db_, "column name " + std::to_string(i) + " of '" + sql_ + "'");
      const auto [it, fresh] = columns_.emplace(c, i);
      if (!fresh) it->second = -1;
    }
  }
  const auto it = columns_.find(name);
  if (it == columns_.end()) throw DatabaseError("no column " + std::string(name) + " in '" + sql_ + "'");
  if (it->second < 0) throw DatabaseError("column " + std::string(name) + " is ambiguous in '" + sql_ + "'");
  return it->second;
}

std::optional<std::string> Statement::column_text_or_null(std::string_view name) const {
  const int i = column(name);
  if (column_is_null(i)) return std::nullopt;
  return column_text(i);
}

std::optional<double> Statement::column_double_or_null(std::string_view name) const {
  const int i = column(name);
  if (column_is_null(i)) return std::nullopt;
  return column_double(i);
}

std::optional<Statement> StatementCache::take(std::string_view sql, Idle*& slot) {
  std::lock_guard lock(mutex_);
  auto it = idle_.find(sql);
  if (it == idle_.end()) it = idle_.emplace(std::string(sql), Idle{}).first;
  slot = &it->second;
  if (it->second.empty()) return std::nullopt;
  Statement s = std::move(it->second.back());
  it->second.pop_back();
  return s;
}

void StatementCache::give_back(Idle& slot, Statement s) {
  std::lock_guard lock(mutex_);
  slot.push_back(std::move(s));
}

CachedStatement::~CachedStatement() {
  if (!cache_) return;  // moved from
  statement_.reset();
  cache_->give_back(*slot_, std::move(statement_));
}

CachedStatement Database::cached(std::string_view sql) {
  StatementCache::Idle* slot = nullptr;
  if (auto s = cache_->take(sql, slot)) return CachedStatement(*cache_, *slot, std::move(*s));
  return CachedStatement(*cache_, *slot, prepare(std::string(sql)));
}

Database::Database(const std::string& path, int busy_timeout_ms) {
  sqlite3* raw = nullptr;
  const int rc =
      sqlite3_open_v2(path.c_str(), &raw, SQLITE_OPEN_READWRITE | SQLITE_OPEN_CREATE | SQLITE_OPEN_FULLMUTEX, nullptr);
  db_.reset(raw);
  if (rc != SQLITE_OK) fail(raw, "open '" + path + "'");
  sqlite3_busy_timeout(raw, busy_timeout_ms);
  exec("PRAGMA journal_mode=WAL");
  exec("PRAGMA synchronous=NORMAL");  // WAL + NORMAL: durable across process crashes
  exec("PRAGMA foreign_keys=ON");
}

void Database::exec(const std::string& sql) {
  char* err = nullptr;
  if (sqlite3_exec(db_.get(), sql.c_str(), nullptr, nullptr, &err) != SQLITE_OK) {
    const std::string msg = err ? err : "unknown error";
    sqlite3_free(err);
    throw DatabaseError("exec '" + sql.substr(0, 80) + "': " + msg, sqlite3_extended_errcode(db_.get()));
  }
}

std::int64_t Database::last_insert_id() const { return sqlite3_last_insert_rowid(db_.get()); }
int Database::changes() const { return sqlite3_changes(db_.get()); }
int Database::error_code() const { return sqlite3_extended_errcode(db_.get()); }

int Database::user_version() {
  Statement s = prepare("PRAGMA user_version");
  s.step();
  return static_cast<int>(s.column_int(0));
}

std::string Database::journal_mode() {
  Statement s = prepare("PRAGMA journal_mode");
  s.step();
  return s.column_text(0);
}

int Database::migrate(const std::vector<Migration>& migrations) {
  int applied = 0;
  for (const Migration& m : migrations) {
    if (m.version <= user_version()) continue;
    if (m.rebuilds_tables) exec("PRAGMA foreign_keys=OFF");  // a no-op inside a transaction
    try {
      Transaction tx(*this);
      exec(m.sql);
      if (m.rebuilds_tables) {
        Statement check = prepare("PRAGMA foreign_key_check");
        if (check.step())
          throw DatabaseError("migration " + std::to_string(m.version) + " broke a foreign key in " +
                              check.column_text(0));
      }
      exec("PRAGMA user_version=" + std::to_string(m.version));
      tx.commit();
    } catch (...) {
      if (m.rebuilds_tables) exec("PRAGMA foreign_keys=ON");
      throw;
    }
    if (m.rebuilds_tables) exec("PRAGMA foreign_keys=ON");
    ++applied;
  }
  return applied;
}

ConnectionPool::Lease::~Lease() {
  if (!db_) return;
  std::lock_guard lock(pool_->mutex_);
  if (pool_->idle_.size() < pool_->max_idle_) pool_->idle_.push_back(std::move(db_));
}

ConnectionPool::Lease ConnectionPool::acquire() {
  {
    std::lock_guard lock(mutex_);
    if (!idle_.empty()) {
      auto db = std::move(idle_.back());
      idle_.pop_back();
      return Lease(*this, std::move(db));
    }
  }
  return Lease(*this, std::make_unique<Database>(path_));
}

Transaction::Transaction(Database& db) : db_(db) { db_.exec("BEGIN IMMEDIATE"); }

Transaction::~Transaction() {
  if (!done_) sqlite3_exec(db_.handle(), "ROLLBACK", nullptr, nullptr, nullptr);
}

void Transaction::commit() {
  db_.exec("COMMIT");
  done_ = true;
}

}  // namespace soilcal::store
