// Fuzz target: the read-only SQL guard of `graspctl query --sql` (storage: run_readonly_sql on a
// connection opened Database::Mode::kReadOnly), on a small trial database. Whatever the statement,
// the guard either refuses it with a graspctl::Error or runs it, and the database file is never
// changed and stays query-only. Each run is bounded (a progress handler interrupts a statement
// after 200 000 virtual machine steps, and texts and blobs are limited to 1 MiB) so that
// a statement that would run for ever or build a huge value ends in a refusal, not a timeout.
#include <sqlite3.h>
#include <unistd.h>

#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <optional>
#include <string>
#include <string_view>

#include "controller/errors.hpp"
#include "storage/database.hpp"
#include "storage/trial_store.hpp"
#include "tests/fuzz/fuzz_database.hpp"

namespace {

using namespace graspctl;

constexpr int kProgressPeriod = 1000;  // virtual machine steps between progress calls
constexpr int kProgressCalls = 200;    // calls before a statement is interrupted

struct Fixture {
  std::filesystem::path path;
  std::optional<Database> db;
  std::string original;  // the file's bytes
  std::string now;       // the file's bytes after an input, read into the same buffer each time
  int progress_calls = 0;
};

Fixture* g_fixture = nullptr;

// the file's bytes into out, in one read (a read per character took a third of the run's time)
void read_file(const std::filesystem::path& path, std::string& out) {
  std::ifstream in(path, std::ios::binary | std::ios::ate);
  out.resize(static_cast<std::size_t>(in.tellg()));
  in.seekg(0);
  in.read(out.data(), static_cast<std::streamsize>(out.size()));
  if (!in) out.clear();
}

int on_progress(void* fixture) {
  return ++static_cast<Fixture*>(fixture)->progress_calls > kProgressCalls ? 1 : 0;
}

void remove_fixture() {
  if (g_fixture == nullptr) return;
  g_fixture->db.reset();
  for (const char* suffix : {"", "-wal", "-shm"})
    std::filesystem::remove(g_fixture->path.string() + suffix);
}

}  // namespace

extern "C" int LLVMFuzzerInitialize(int* /*argc*/, char*** /*argv*/) {
  g_fixture = new Fixture;
  g_fixture->path = std::filesystem::temp_directory_path() /
                    ("graspctl-fuzz-sql-" + std::to_string(::getpid()) + ".db");
  fuzz::write_fuzz_database(g_fixture->path);
  read_file(g_fixture->path, g_fixture->original);
  if (g_fixture->original.empty()) std::abort();
  g_fixture->db.emplace(Database::open(g_fixture->path, Database::Mode::kReadOnly));
  sqlite3* handle = g_fixture->db->handle();
  sqlite3_progress_handler(handle, kProgressPeriod, on_progress, g_fixture);
  sqlite3_limit(handle, SQLITE_LIMIT_LENGTH, 1 << 20);
  std::atexit(remove_fixture);
  return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view sql(reinterpret_cast<const char*>(data), size);
  g_fixture->progress_calls = 0;
  try {
    (void)run_readonly_sql(*g_fixture->db, sql);
  } catch (const Error&) {
    // refused, or failed with a message
  }
  // nothing the statement did may have changed the file or lifted the guard
  if (g_fixture->db->scalar_int("PRAGMA query_only") != 1) std::abort();
  if (sqlite3_total_changes(g_fixture->db->handle()) != 0) std::abort();
  read_file(g_fixture->path, g_fixture->now);
  if (g_fixture->now != g_fixture->original) std::abort();
  return 0;
}
