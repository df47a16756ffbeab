#pragma once
// A prepared SQLite statement with typed binds and column reads (internal to the runner).
// bind(double) stores NaN and infinities as NULL. Errors throw by sqlite_error().
#include <sqlite3.h>

#include <cmath>
#include <stdexcept>
#include <string>

namespace areabench::runner {

// An SQLite failure as an exception. The file's or the disk's fault — read-only (permissions,
// chattr +i), full disk or file-size limit (SQLITE_FULL, SQLITE_IOERR), a file that cannot be
// opened, damaged pages, a table or column that is missing (an edited database) — is
// std::invalid_argument (exit 2) naming the database file; anything else std::runtime_error with
// `what` (the SQL). A failed statement leaves the database as it was (its transaction rolls back).
[[noreturn]] inline void sqlite_error(sqlite3* db, const std::string& what, const char* message = nullptr) {
  const int code = sqlite3_extended_errcode(db) & 0xff;
  const std::string msg = message ? message : sqlite3_errmsg(db);
  const char* f = sqlite3_db_filename(db, "main");
  const std::string file = f && *f ? f : "(database)";
  const auto bad = [&](const std::string& why) {
    return std::invalid_argument("results database '" + file + "': " + why + " (sqlite: " + msg + ")");
  };
  switch (code) {
    case SQLITE_READONLY:
      throw bad("expected a writable file and folder, it is read-only (file mode, a read-only mount or chattr +i)");
    case SQLITE_FULL:
      throw bad("cannot write: the disk is full or the file-size limit (ulimit -f) is reached; the database is as it was before");
    case SQLITE_IOERR:
      throw bad("cannot read or write the file (an I/O error, a full disk or a file-size limit); the database is as it was before");
    case SQLITE_CANTOPEN: throw bad("cannot open the file or its journal (is the folder writable?)");
    case SQLITE_CORRUPT: throw bad("the file is damaged");
    case SQLITE_NOTADB: throw bad("expected an areabench results database, the file is not an SQLite database");
    default: break;
  }
  if (msg.rfind("no such table", 0) == 0 || msg.rfind("no such column", 0) == 0)
    throw bad("expected the areabench schema, a table or column is missing (the database was edited or damaged)");
  throw std::runtime_error("sqlite: " + msg + " in: " + what);
}

class Stmt {
 public:
  Stmt(sqlite3* db, const char* sql) : db_(db) {
    if (sqlite3_prepare_v2(db, sql, -1, &s_, nullptr) != SQLITE_OK) sqlite_error(db, sql);
  }
  ~Stmt() { sqlite3_finalize(s_); }
  Stmt& bind(int i, long long v) { sqlite3_bind_int64(s_, i, v); return *this; }
  Stmt& bind(int i, int v) { sqlite3_bind_int64(s_, i, v); return *this; }
  Stmt& bind(int i, double v) {
    if (std::isfinite(v)) sqlite3_bind_double(s_, i, v);
    else sqlite3_bind_null(s_, i);
    return *this;
  }
  Stmt& bind(int i, const std::string& v) { sqlite3_bind_text(s_, i, v.c_str(), static_cast<int>(v.size()), SQLITE_TRANSIENT); return *this; }
  Stmt& null(int i) { sqlite3_bind_null(s_, i); return *this; }
  bool step() {
    const int rc = sqlite3_step(s_);
    if (rc == SQLITE_ROW) return true;
    if (rc == SQLITE_DONE) return false;
    sqlite_error(db_, sqlite3_sql(s_) ? sqlite3_sql(s_) : "(statement)");
  }
  void reset() { sqlite3_reset(s_); sqlite3_clear_bindings(s_); }
  long long i64(int c) const { return sqlite3_column_int64(s_, c); }
  double dbl(int c) const { return sqlite3_column_double(s_, c); }
  bool is_null(int c) const { return sqlite3_column_type(s_, c) == SQLITE_NULL; }
  std::string text(int c) const {
    const unsigned char* t = sqlite3_column_text(s_, c);
    return t ? reinterpret_cast<const char*>(t) : "";
  }

 private:
  sqlite3* db_;
  sqlite3_stmt* s_ = nullptr;
};

}  // namespace areabench::runner
