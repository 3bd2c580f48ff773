// Fuzz target: the query filter syntaxes, on a small trial database: the console's '/' filter
// (COLUMN OP VALUE words, console/tui/filter.hpp) parsed and matched against the rows, the
// column=value conditions of `graspctl query`, and the name=value items of `export --param`
// (console/param_filters.hpp), both run as queries. Bad input may only ever be a graspctl::Error.
#include <unistd.h>

#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <filesystem>
#include <optional>
#include <string>
#include <string_view>
#include <variant>
#include <vector>

#include "console/param_filters.hpp"
#include "console/tui/filter.hpp"
#include "controller/errors.hpp"
#include "storage/database.hpp"
#include "storage/trial_store.hpp"
#include "tests/fuzz/fuzz_database.hpp"

namespace {

using namespace graspctl;

struct Fixture {
  std::filesystem::path path;
  std::optional<Database> db;
  std::optional<TrialStore> store;
  CampaignInfo campaign;
  std::vector<std::string> columns;
  std::vector<std::vector<std::string>> rows;  // as the console's query pane holds them
};

Fixture* g_fixture = nullptr;

std::string as_text(const SqlValue& v) {
  if (const auto* s = std::get_if<std::string>(&v)) return *s;
  if (const auto* i = std::get_if<std::int64_t>(&v)) return std::to_string(*i);
  if (const auto* d = std::get_if<double>(&v)) return std::to_string(*d);
  return "";
}

std::vector<std::string> words(std::string_view text) {
  std::vector<std::string> out;
  std::size_t pos = 0;
  while (pos < text.size()) {
    const std::size_t end = std::min(text.find_first_of(" \n", pos), text.size());
    if (end > pos) out.emplace_back(text.substr(pos, end - pos));
    pos = end + 1;
  }
  return out;
}

void console_filter(std::string_view text) {
  try {
    const tui::Filter filter = tui::Filter::parse(text, g_fixture->columns);
    for (const auto& row : g_fixture->rows)
      (void)filter.matches(row);
  } catch (const Error&) {
  }
}

// graspctl query [--campaign fuzz] column=value ...: split as the command splits them
void query_conditions(const std::vector<std::string>& items, bool one_campaign) {
  std::vector<ColumnFilter> conditions;
  for (const std::string& item : items) {
    const auto eq = item.find('=');
    if (eq == std::string::npos || eq == 0) return;  // refused by the command itself
    conditions.push_back({item.substr(0, eq), item.substr(eq + 1)});
  }
  try {
    (void)g_fixture->store->query(one_campaign ? std::optional<std::string>("fuzz") : std::nullopt,
                                  conditions);
  } catch (const Error&) {
  }
}

void export_params(const std::vector<std::string>& items) {
  try {
    const auto params = swept_value_filters(items, *g_fixture->store, g_fixture->campaign);
    (void)g_fixture->store->query(std::string("fuzz"), {}, params);
  } catch (const Error&) {
  }
}

void remove_fixture() {
  if (g_fixture == nullptr) return;
  g_fixture->store.reset();
  g_fixture->db.reset();
  std::filesystem::remove(g_fixture->path);
}

}  // namespace

extern "C" int LLVMFuzzerInitialize(int* /*argc*/, char*** /*argv*/) {
  g_fixture = new Fixture;
  g_fixture->path = std::filesystem::temp_directory_path() /
                    ("graspctl-fuzz-query-" + std::to_string(::getpid()) + ".db");
  fuzz::write_fuzz_database(g_fixture->path);
  g_fixture->db.emplace(Database::open(g_fixture->path, Database::Mode::kReadOnly));
  g_fixture->store.emplace(*g_fixture->db);
  g_fixture->campaign = g_fixture->store->require_campaign("fuzz");
  const QueryResult all = g_fixture->store->query(std::nullopt, {});
  g_fixture->columns = all.columns;
  for (const auto& row : all.rows) {
    std::vector<std::string> text;
    for (const SqlValue& v : row)
      text.push_back(as_text(v));
    g_fixture->rows.push_back(std::move(text));
  }
  std::atexit(remove_fixture);
  return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  console_filter(text);
  const std::vector<std::string> items = words(text);
  query_conditions(items, size % 2 == 0);
  export_params(items);
  return 0;
}
