#include "storage/database.hpp"

#include <fmt/format.h>

#include <sqlite3.h>
#include <strings.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <atomic>
#include <cctype>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <system_error>
#include <utility>

#include "storage/schema.hpp"

namespace graspctl {
namespace {

// SQLite's message, with what it means where SQLite's words do not say it
std::string errmsg(sqlite3* db) {
  if (db == nullptr) return "out of memory";
  std::string message = sqlite3_errmsg(db);
  const int code = sqlite3_extended_errcode(db) & 0xFF;
  const int system = sqlite3_system_errno(db);
  if (code == SQLITE_CORRUPT)
    message += " (the file is damaged: restore it from a copy)";
  else if (code == SQLITE_FULL)
    message +=
        " (the disk is full, or a file-size limit was reached; what was stored before is "
        "kept)";
  else if (code == SQLITE_IOERR)
    message += fmt::format(
        " ({}: the disk may be full or failing, or a file-size limit reached; what was stored "
        "before is kept)",
        system != 0 ? std::strerror(system) : "a read or write of the file failed");
  return message;
}

std::atomic<CloseReport> g_close_report{nullptr};

void report_close(const char* line) noexcept {
  const CloseReport report = g_close_report.load();
  if (report != nullptr)
    report(line);
  else
    std::fprintf(stderr, "graspctl: %s\n", line);
}

// Closes a connection. sqlite3_close refuses (SQLITE_BUSY) while a statement, a backup or a blob
// of it is open; that is a bug of ours, so it is reported, statement by statement, before
// sqlite3_close_v2 leaves the connection to close itself once the last of them is finalised.
// Allocates nothing: it runs in destructors.
// the connections open now, for interrupt_open_databases (a signal handler): lock-free slots
constexpr std::size_t kConnectionSlots = 32;
std::array<std::atomic<sqlite3*>, kConnectionSlots> g_connections{};

void register_connection(sqlite3* db) noexcept {
  for (auto& slot : g_connections) {
    sqlite3* empty = nullptr;
    if (slot.compare_exchange_strong(empty, db)) return;
  }
}

void unregister_connection(sqlite3* db) noexcept {
  for (auto& slot : g_connections) {
    sqlite3* mine = db;
    if (slot.compare_exchange_strong(mine, nullptr)) return;
  }
}

void close_connection(sqlite3* db, const std::string& path) noexcept {
  if (db != nullptr) unregister_connection(db);
  if (db == nullptr || sqlite3_close(db) == SQLITE_OK) return;
  char line[512];
  std::snprintf(line, sizeof(line), "database %s: cannot close the connection: %s", path.c_str(),
                sqlite3_errmsg(db));
  report_close(line);
  for (sqlite3_stmt* s = sqlite3_next_stmt(db, nullptr); s != nullptr;
       s = sqlite3_next_stmt(db, s)) {
    const char* sql = sqlite3_sql(s);
    std::snprintf(line, sizeof(line), "database %s: statement still open: %.400s", path.c_str(),
                  sql != nullptr ? sql : "?");
    report_close(line);
  }
  sqlite3_close_v2(db);
}

// A reader's guard beside query_only: the pragma cannot be switched off, and no other file can be
// attached (which could create one), through that connection.
// The file's size against the size its SQLite header records (bytes 16-17: the page size, 1
// meaning 65536; bytes 28-31: the page count); empty when the header cannot tell.
std::string truncation(const std::string& path) {
  std::FILE* f = std::fopen(path.c_str(), "rb");
  if (f == nullptr) return {};
  unsigned char h[100] = {};
  const std::size_t got = std::fread(h, 1, sizeof h, f);
  std::fclose(f);
  if (got < sizeof h) return {};
  const std::uint64_t page = h[16] * 256U + h[17] == 1 ? 65536U : h[16] * 256U + h[17];
  const std::uint64_t pages = (std::uint64_t{h[28]} << 24U) | (std::uint64_t{h[29]} << 16U) |
                              (std::uint64_t{h[30]} << 8U) | h[31];
  std::error_code ec;
  const std::uint64_t size = std::filesystem::file_size(path, ec);
  if (ec || pages == 0 || size >= page * pages) return {};
  return fmt::format("truncated: the file has {} bytes, its header records {} pages of {} bytes",
                     size, pages, page);
}

// Why the first read of a freshly opened file failed, in the words a user can act on.
std::string first_read_failure(sqlite3* db, const std::string& path) {
  const int code = sqlite3_extended_errcode(db);
  switch (code & 0xFF) {
    case SQLITE_NOTADB:
      return "not a graspctl database (not an SQLite database file at all)";
    case SQLITE_CORRUPT: {
      const std::string cut = truncation(path);
      return fmt::format("damaged ({})", cut.empty() ? errmsg(db) : cut);
    }
    case SQLITE_CANTOPEN:
    case SQLITE_READONLY:
    case SQLITE_PERM: {
      const std::filesystem::path dir = std::filesystem::absolute(path).parent_path();
      if (::access(dir.c_str(), W_OK) != 0)
        return fmt::format(
            "cannot read it: its directory {} is not writable, and SQLite must create {}-wal and "
            "{}-shm there to read a database in WAL mode (copy it somewhere writable)",
            dir.string(), path, path);
      return fmt::format("cannot read it: {}", errmsg(db));
    }
    default:
      return fmt::format("cannot read it: {}", errmsg(db));
  }
}

// Why sqlite3_open_v2 failed: a file that cannot be created is mostly a folder that is missing
// or not writable.
std::string open_failure(sqlite3* db, const std::filesystem::path& path) {
  const std::filesystem::path dir = std::filesystem::absolute(path).parent_path();
  std::error_code ec;
  if (!std::filesystem::is_directory(dir, ec))
    return fmt::format("cannot create it: its folder {} does not exist", dir.string());
  if (::access(dir.c_str(), W_OK) != 0)
    return fmt::format("cannot create it: its folder {} is not writable", dir.string());
  return fmt::format("cannot open it: {}", errmsg(db));
}

// A reader of a file it may not write, or in a folder it may not write, would make the -wal and
// -shm files there (or fail for want of them) and could not remove them. When no -wal is beside
// the file, no connection has it open in WAL mode, and everything is in the file itself: it is
// read as it is (SQLite's immutable mode), which makes no file at all.
bool read_as_is(sqlite3* db, const std::filesystem::path& path) {
  std::error_code ec;
  const bool may_write_file = sqlite3_db_readonly(db, "main") == 0;
  const std::filesystem::path dir = std::filesystem::absolute(path).parent_path();
  const bool may_write_dir = ::access(dir.c_str(), W_OK) == 0;
  return (!may_write_file || !may_write_dir) &&
         !std::filesystem::exists(path.string() + "-wal", ec);
}

// a path as the path of a file: URI (RFC 3986 percent-encoding of what is not a plain character)
std::string uri_path(const std::filesystem::path& path) {
  std::string out;
  for (const unsigned char c : path.string()) {
    if (std::isalnum(c) != 0 || std::strchr("/-._~", c) != nullptr)
      out.push_back(static_cast<char>(c));
    else
      out += fmt::format("%{:02X}", c);
  }
  return out;
}

int reader_authorizer(void* /*unused*/, int action, const char* arg1, const char* arg2,
                      const char* /*schema*/, const char* /*trigger*/) {
  if (action == SQLITE_ATTACH) return SQLITE_DENY;
  if (action == SQLITE_PRAGMA && arg1 != nullptr && arg2 != nullptr &&
      strcasecmp(arg1, "query_only") == 0)
    return SQLITE_DENY;
  return SQLITE_OK;
}

}  // namespace

CloseReport set_close_report(CloseReport report) noexcept {
  return g_close_report.exchange(report);
}

// ---------------------------------------------------------------------------------------------
// Statement

Statement::Statement(sqlite3* db, sqlite3_stmt* stmt, std::string source) noexcept
    : db_(db), stmt_(stmt), source_(std::move(source)) {}

Statement::Statement(Statement&& other) noexcept
    : db_(std::exchange(other.db_, nullptr)),
      stmt_(std::exchange(other.stmt_, nullptr)),
      source_(std::move(other.source_)) {}

Statement& Statement::operator=(Statement&& other) noexcept {
  if (this != &other) {
    sqlite3_finalize(stmt_);
    db_ = std::exchange(other.db_, nullptr);
    stmt_ = std::exchange(other.stmt_, nullptr);
    source_ = std::move(other.source_);
  }
  return *this;
}

Statement::~Statement() {
  sqlite3_finalize(stmt_);
}

void Statement::fail(std::string_view what) const {
  throw StorageError(fmt::format("database {}: {}: {}", source_, what, errmsg(db_)));
}

Statement& Statement::bind(int index, std::int64_t value) {
  if (sqlite3_bind_int64(stmt_, index, value) != SQLITE_OK) fail("cannot bind a value");
  return *this;
}

Statement& Statement::bind(int index, double value) {
  if (!std::isfinite(value)) return bind(index, nullptr);
  if (sqlite3_bind_double(stmt_, index, value) != SQLITE_OK) fail("cannot bind a value");
  return *this;
}

Statement& Statement::bind(int index, std::string_view value) {
  if (sqlite3_bind_text(stmt_, index, value.data(), static_cast<int>(value.size()),
                        SQLITE_TRANSIENT) != SQLITE_OK)
    fail("cannot bind a value");
  return *this;
}

Statement& Statement::bind(int index, std::nullptr_t) {
  if (sqlite3_bind_null(stmt_, index) != SQLITE_OK) fail("cannot bind a value");
  return *this;
}

Statement& Statement::bind(int index, const SqlValue& value) {
  std::visit([&](const auto& v) { bind(index, v); }, value);
  return *this;
}

bool Statement::step() {
  const int rc = sqlite3_step(stmt_);
  if (rc == SQLITE_ROW) return true;
  if (rc == SQLITE_DONE) return false;
  // the statement must be reset before it can run again; keep the error text first
  const std::string text = errmsg(db_);
  sqlite3_reset(stmt_);
  throw StorageError(fmt::format("database {}: {}", source_, text));
}

void Statement::run() {
  while (step()) {
  }
  reset();
}

void Statement::reset() noexcept {
  sqlite3_reset(stmt_);
}

int Statement::column_count() const noexcept {
  return sqlite3_column_count(stmt_);
}

std::string Statement::column_name(int i) const {
  const char* name = sqlite3_column_name(stmt_, i);
  return name != nullptr ? name : "";
}

bool Statement::is_null(int i) const noexcept {
  return sqlite3_column_type(stmt_, i) == SQLITE_NULL;
}

std::int64_t Statement::column_int(int i) const noexcept {
  return sqlite3_column_int64(stmt_, i);
}

double Statement::column_double(int i) const noexcept {
  return is_null(i) ? std::nan("") : sqlite3_column_double(stmt_, i);
}

std::string Statement::column_text(int i) const {
  const auto* text = sqlite3_column_text(stmt_, i);
  if (text == nullptr) return {};
  return {reinterpret_cast<const char*>(text),
          static_cast<std::size_t>(sqlite3_column_bytes(stmt_, i))};
}

std::optional<std::int64_t> Statement::column_optional_int(int i) const noexcept {
  if (is_null(i)) return std::nullopt;
  return column_int(i);
}

SqlValue Statement::column_value(int i) const {
  switch (sqlite3_column_type(stmt_, i)) {
    case SQLITE_INTEGER:
      return column_int(i);
    case SQLITE_FLOAT:
      return sqlite3_column_double(stmt_, i);
    case SQLITE_NULL:
      return nullptr;
    default:
      return column_text(i);
  }
}

bool Statement::is_readonly() const noexcept {
  return sqlite3_stmt_readonly(stmt_) != 0;
}

// ---------------------------------------------------------------------------------------------
// Database

Database::Database(sqlite3* db, std::string path, bool read_only) noexcept
    : db_(db), path_(std::move(path)), read_only_(read_only) {
  register_connection(db_);
}

void interrupt_open_databases() noexcept {
  for (auto& slot : g_connections)
    if (sqlite3* db = slot.load(); db != nullptr) sqlite3_interrupt(db);
}

Database::Database(Database&& other) noexcept
    : db_(std::exchange(other.db_, nullptr)),
      path_(std::move(other.path_)),
      read_only_(other.read_only_) {}

Database& Database::operator=(Database&& other) noexcept {
  if (this != &other) {
    close_connection(db_, path_);
    db_ = std::exchange(other.db_, nullptr);
    path_ = std::move(other.path_);
    read_only_ = other.read_only_;
  }
  return *this;
}

Database::~Database() {
  close_connection(db_, path_);
}

Database Database::open(const std::filesystem::path& path, Mode mode) {
  const std::string name = path.string();
  const bool memory = name == ":memory:";
  std::error_code ec;
  if (!memory && mode != Mode::kCreate && !std::filesystem::exists(path, ec))
    throw StorageError(fmt::format(
        "database {}: no such file (run 'graspctl campaign run' to create one, or name another "
        "with --db)",
        name));
  if (!memory && std::filesystem::is_directory(path, ec))
    throw StorageError(fmt::format("database {}: is a directory, not a database file", name));
  // SQLite would write a device or a pipe, and make its -wal and -shm files beside it
  if (!memory && std::filesystem::exists(path, ec) && !std::filesystem::is_regular_file(path, ec))
    throw StorageError(fmt::format(
        "database {}: is not a regular file (a device, a named pipe or a socket), not a database "
        "file; graspctl leaves it untouched",
        name));
  // a reader opens read-write too, so that it can clean up the WAL if it closes last
  // (database.hpp); query_only keeps it from writing
  int flags = SQLITE_OPEN_NOMUTEX;
  switch (mode) {
    case Mode::kReadOnly:
    case Mode::kReadWrite:
      flags |= SQLITE_OPEN_READWRITE;
      break;
    case Mode::kCreate:
      flags |= SQLITE_OPEN_READWRITE | SQLITE_OPEN_CREATE;
      break;
  }
  sqlite3* raw = nullptr;
  const int rc = sqlite3_open_v2(name.c_str(), &raw, flags, nullptr);
  Database db(raw, name, mode == Mode::kReadOnly);
  if (rc != SQLITE_OK)
    throw StorageError(fmt::format("database {}: {}", name, open_failure(raw, path)));
  sqlite3_extended_result_codes(raw, 1);
  if (mode == Mode::kReadOnly && !memory && read_as_is(raw, path)) {
    db = Database(nullptr, name, true);  // closes the first connection
    raw = nullptr;
    const std::string uri = "file:" + uri_path(std::filesystem::absolute(path)) + "?immutable=1";
    const int again =
        sqlite3_open_v2(uri.c_str(), &raw, SQLITE_OPEN_READONLY | SQLITE_OPEN_URI, nullptr);
    db = Database(raw, name, true);
    if (again != SQLITE_OK)
      throw StorageError(fmt::format("database {}: cannot open it: {}", name, errmsg(raw)));
    sqlite3_extended_result_codes(raw, 1);
  }
  // SQLite opens a file it may not write read-only by itself, and its first read would make the
  // -wal and -shm files that a read-only connection cannot remove: a writer stops before that
  if (!memory && mode != Mode::kReadOnly && sqlite3_db_readonly(raw, "main") == 1)
    throw StorageError(fmt::format(
        "database {}: cannot write it: the file is read-only for this user (permission denied); "
        "nothing was changed (give write permission, or copy it somewhere writable)",
        name));
  db.configure(mode);
  return db;
}

void Database::configure(Mode mode) {
  sqlite3_busy_timeout(db_, kBusyTimeoutMs);
  if (mode == Mode::kReadOnly) {
    // before the first read: nothing this connection runs from here on can write
    exec("PRAGMA query_only = ON");
    sqlite3_set_authorizer(db_, &reader_authorizer, nullptr);
  }
  // the first read tells whether this is an SQLite file at all
  std::int64_t app_id = 0;
  std::int64_t version = 0;
  std::int64_t objects = 0;
  try {
    app_id = scalar_int("PRAGMA application_id").value_or(0);
    version = scalar_int("PRAGMA user_version").value_or(0);
    objects = scalar_int("SELECT count(*) FROM sqlite_schema").value_or(0);
  } catch (const StorageError&) {
    throw StorageError(fmt::format("database {}: {}", path_, first_read_failure(db_, path_)));
  }
  const bool empty = objects == 0 && version == 0 && app_id == 0;
  if (!empty && app_id != kApplicationId)
    throw StorageError(fmt::format(
        "database {}: not a graspctl database (an SQLite file with application id {:#x}, "
        "expected {:#x})",
        path_, app_id, kApplicationId));
  if (!empty && version < 1)
    throw StorageError(fmt::format(
        "database {}: schema version {} is none that graspctl ever wrote (versions 1 to {}): "
        "the file is damaged or was changed by hand; it is left as it is",
        path_, version, kSchemaVersion));
  if (version > kSchemaVersion)
    throw StorageError(fmt::format(
        "database {}: schema version {} is newer than this graspctl knows ({}); use a newer "
        "graspctl",
        path_, version, kSchemaVersion));
  if (!empty) {
    std::string problems;
    try {
      Statement check = prepare("PRAGMA quick_check");
      while (check.step()) {
        const std::string line = check.column_text(0);
        if (line != "ok") problems += (problems.empty() ? "" : "; ") + line;
      }
    } catch (const StorageError&) {
      // a page so damaged that the check itself cannot read it
      problems = errmsg(db_);
    }
    if (!problems.empty())
      throw StorageError(fmt::format("database {}: damaged (quick_check: {})", path_, problems));
  }
  if (mode == Mode::kReadOnly) {
    if (empty)
      throw StorageError(fmt::format("database {}: not a graspctl database (empty file)", path_));
    if (version < kSchemaVersion)
      throw StorageError(fmt::format(
          "database {}: schema version {} is older than {}; run a command that writes (for "
          "example 'graspctl campaign run') to migrate it first",
          path_, version, kSchemaVersion));
    exec("PRAGMA foreign_keys = ON");
    return;
  }
  if (empty && mode != Mode::kCreate)
    throw StorageError(fmt::format("database {}: not a graspctl database (empty file)", path_));
  // WAL: readers go on while a campaign writes; NORMAL keeps every commit across a crash
  if (path_ != ":memory:") {
    Statement wal = prepare("PRAGMA journal_mode = WAL");
    if (wal.step() && wal.column_text(0) != "wal")
      throw StorageError(fmt::format("database {}: cannot switch to WAL mode", path_));
  }
  exec("PRAGMA synchronous = NORMAL; PRAGMA foreign_keys = ON");
  if (version < kSchemaVersion) migrate();
}

void Database::migrate() {
  Transaction tx(*this);
  // re-read inside the write lock: another process may have migrated in the meantime
  const int from = static_cast<int>(scalar_int("PRAGMA user_version").value_or(0));
  for (int v = from; v < kSchemaVersion; ++v) {
    try {
      exec(schema::migration(v + 1));
    } catch (const StorageError& e) {
      // the transaction rolls back: the file stays at its version
      throw StorageError(fmt::format(
          "database {}: its tables do not match its schema version {} (the migration to version "
          "{} failed: {}): the file is damaged or was changed by hand; it is left as it is",
          path_, from, v + 1, e.what()));
    }
  }
  exec(fmt::format("PRAGMA application_id = {}; PRAGMA user_version = {}", kApplicationId,
                   kSchemaVersion));
  tx.commit();
}

int Database::schema_version() const {
  return static_cast<int>(scalar_int("PRAGMA user_version").value_or(0));
}

void Database::exec(std::string_view sql) {
  const std::string text(sql);
  char* message = nullptr;
  if (sqlite3_exec(db_, text.c_str(), nullptr, nullptr, &message) != SQLITE_OK) {
    sqlite3_free(message);
    const std::string what = errmsg(db_);
    throw StorageError(fmt::format("database {}: {}", path_, what));
  }
}

Statement Database::prepare(std::string_view sql) const {
  sqlite3_stmt* stmt = nullptr;
  const char* tail = nullptr;
  const int rc = sqlite3_prepare_v2(db_, sql.data(), static_cast<int>(sql.size()), &stmt, &tail);
  Statement owner(db_, stmt, path_);
  if (rc == SQLITE_AUTH && read_only_)
    throw StorageError(fmt::format(
        "database {}: opened for reading only, which allows neither ATTACH nor switching "
        "query_only off: {}",
        path_, sql));
  if (rc != SQLITE_OK) throw StorageError(fmt::format("database {}: {}", path_, errmsg(db_)));
  if (stmt == nullptr)
    throw StorageError(fmt::format("database {}: the SQL text holds no statement", path_));
  // one statement only: what follows it may be blanks, semicolons and comments, nothing that
  // would be silently left unrun
  const std::string_view rest = sql.substr(static_cast<std::size_t>(tail - sql.data()));
  sqlite3_stmt* next = nullptr;
  const int next_rc =
      sqlite3_prepare_v2(db_, rest.data(), static_cast<int>(rest.size()), &next, nullptr);
  sqlite3_finalize(next);
  if (next != nullptr || next_rc != SQLITE_OK)
    throw StorageError(fmt::format(
        "database {}: the SQL text holds more than one statement; give one (after the first "
        "comes: {})",
        path_, rest.substr(std::min(rest.size(), rest.find_first_not_of(" \t\r\n;")))));
  return owner;
}

std::optional<std::int64_t> Database::scalar_int(std::string_view sql) const {
  Statement s = prepare(sql);
  if (!s.step()) return std::nullopt;
  return s.column_optional_int(0);
}

// ---------------------------------------------------------------------------------------------
// Transaction

Transaction::Transaction(Database& db) : db_(db) {
  db_.exec("BEGIN IMMEDIATE");
}

Transaction::~Transaction() {
  if (!done_) sqlite3_exec(db_.handle(), "ROLLBACK", nullptr, nullptr, nullptr);
}

void Transaction::commit() {
  db_.exec("COMMIT");
  done_ = true;
}

}  // namespace graspctl
