#pragma once
//! One SQLite connection with its prepared statements and transactions. Every sqlite3* has exactly
//! one owner (Database) and every sqlite3_stmt* exactly one (Statement); a Transaction rolls back
//! in its destructor unless it was committed. Opening a file checks that it is a graspctl database
//! of a schema version this build knows, runs PRAGMA quick_check, switches on WAL, foreign keys and
//! a busy timeout, and migrates an older schema (writers only).
//!
//! A database file in WAL mode has two companions while it is open, FILE-wal and FILE-shm. The
//! last connection to close checkpoints the log into the file and removes both, but only if it
//! may write: an SQLITE_OPEN_READONLY connection that closes last leaves them behind. A reader
//! (Mode::kReadOnly) is therefore a read-write connection with PRAGMA query_only on, which refuses
//! every write and cannot be switched off through that connection; SQLite opens it read-only by
//! itself where the file is write-protected.

#include <cstdint>
#include <filesystem>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <variant>
#include <vector>

#include "controller/errors.hpp"

struct sqlite3;
struct sqlite3_stmt;

namespace graspctl {

//! A database file is missing, is not a graspctl database, is of a newer schema, is damaged, or a
//! statement failed. The message names the file.
class StorageError : public Error {
 public:
  using Error::Error;
};

//! The schema version this build writes (PRAGMA user_version).
inline constexpr int kSchemaVersion = 7;
//! PRAGMA application_id of a graspctl database ("GRSP").
inline constexpr std::int32_t kApplicationId = 0x47525350;
//! How long a connection waits for another one's lock before it gives up [ms].
inline constexpr int kBusyTimeoutMs = 10000;

//! Receives one line (without a newline) when a connection cannot close cleanly.
using CloseReport = void (*)(const char* line);
//! Sets where such lines go (null: the standard error stream, the default) and returns the
//! previous receiver. A Database whose statements outlive it reports each of them, by its SQL,
//! as it closes; SQLite then frees the connection when the last of them is finalised.
CloseReport set_close_report(CloseReport report) noexcept;

//! Asks every open connection to stop the statement it runs (sqlite3_interrupt), which then fails
//! as "interrupted" and rolls back; for a signal handler: it takes no lock and allocates nothing.
void interrupt_open_databases() noexcept;

//! A value of one column of one row: NULL, an integer, a real or a text.
using SqlValue = std::variant<std::nullptr_t, std::int64_t, double, std::string>;

//! One prepared statement. Bind parameters are 1-based, columns 0-based.
class Statement {
 public:
  Statement(sqlite3* db, sqlite3_stmt* stmt, std::string source) noexcept;
  Statement(Statement&&) noexcept;
  Statement& operator=(Statement&&) noexcept;
  Statement(const Statement&) = delete;
  Statement& operator=(const Statement&) = delete;
  ~Statement();

  Statement& bind(int index, std::int64_t value);
  Statement& bind(int index, int value) { return bind(index, static_cast<std::int64_t>(value)); }
  //! A NaN or infinite value is stored as NULL.
  Statement& bind(int index, double value);
  Statement& bind(int index, std::string_view value);
  Statement& bind(int index, const char* value) { return bind(index, std::string_view(value)); }
  Statement& bind(int index, const std::string& value) {
    return bind(index, std::string_view(value));
  }
  Statement& bind(int index, std::nullptr_t);
  //! An empty text is stored as NULL (an optional text column: a reason, a note, a list).
  Statement& bind_text_or_null(int index, std::string_view value) {
    return value.empty() ? bind(index, nullptr) : bind(index, value);
  }
  Statement& bind(int index, const SqlValue& value);
  template <typename T>
  Statement& bind(int index, const std::optional<T>& value) {
    return value ? bind(index, *value) : bind(index, nullptr);
  }

  //! Runs the statement to its next row; false when it is done.
  bool step();
  //! Runs a statement that returns no rows.
  void run();
  //! Makes the statement ready to run again (the bindings stay).
  void reset() noexcept;

  int column_count() const noexcept;
  std::string column_name(int i) const;
  bool is_null(int i) const noexcept;
  std::int64_t column_int(int i) const noexcept;
  double column_double(int i) const noexcept;  //!< NaN for NULL
  std::string column_text(int i) const;
  std::optional<std::int64_t> column_optional_int(int i) const noexcept;
  SqlValue column_value(int i) const;
  //! True if the statement does not write to the database (sqlite3_stmt_readonly).
  bool is_readonly() const noexcept;

 private:
  [[noreturn]] void fail(std::string_view what) const;
  sqlite3* db_ = nullptr;
  sqlite3_stmt* stmt_ = nullptr;
  std::string source_;  // the file, for messages
};

//! One connection to a graspctl database.
class Database {
 public:
  enum class Mode {
    //! the file must exist; no write is possible through this connection (query_only)
    kReadOnly,
    kReadWrite,  //!< the file must exist; an older schema is migrated
    kCreate,     //!< the file is created if missing (":memory:" opens an in-memory database)
  };

  //! Opens (or creates) a database; throws StorageError naming the file on any problem, leaving
  //! the file as it was (and creating none, except in kCreate mode).
  static Database open(const std::filesystem::path& path, Mode mode);

  Database(Database&&) noexcept;
  Database& operator=(Database&&) noexcept;
  Database(const Database&) = delete;
  Database& operator=(const Database&) = delete;
  ~Database();

  //! Runs one or more statements without results.
  void exec(std::string_view sql);
  Statement prepare(std::string_view sql) const;
  //! The first column of the first row of a query (NULL: nullopt).
  std::optional<std::int64_t> scalar_int(std::string_view sql) const;
  const std::string& path() const noexcept { return path_; }
  bool read_only() const noexcept { return read_only_; }
  sqlite3* handle() const noexcept { return db_; }
  //! Schema version stored in the file.
  int schema_version() const;

 private:
  Database(sqlite3* db, std::string path, bool read_only) noexcept;
  void configure(Mode mode);
  void migrate();
  sqlite3* db_ = nullptr;
  std::string path_;
  bool read_only_ = false;
};

//! A write transaction started with BEGIN IMMEDIATE (the write lock is taken at once, so a
//! concurrent writer waits for the busy timeout instead of failing half-way). Rolls back in its
//! destructor unless commit() was called; the destructor never throws.
class Transaction {
 public:
  explicit Transaction(Database& db);
  Transaction(const Transaction&) = delete;
  Transaction& operator=(const Transaction&) = delete;
  ~Transaction();
  void commit();

 private:
  Database& db_;
  bool done_ = false;
};

}  // namespace graspctl
