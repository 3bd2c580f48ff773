#include "tests/support/fixtures.hpp"

#include <unistd.h>

#include <sstream>
#include <system_error>

namespace graspctl::test {
namespace {

std::string toml_string(std::string_view text) {
  return "\"" + std::string(text) + "\"";
}

// a TOML array of the items, each written by `item`
template <typename T, typename Item>
std::string array(const T& items, Item item) {
  std::string out = "[";
  for (const auto& x : items)
    out += (out.size() > 1 ? ", " : "") + item(x);
  return out + "]";
}

std::string number(double x) {
  std::ostringstream out;
  out << x;
  return out.str();
}

}  // namespace

std::string CampaignFile::toml() const {
  std::string out = "name = " + toml_string(name) + "\n";
  const auto text_line = [&out](const char* key, const std::string& value) {
    if (!value.empty()) out += std::string(key) + " = " + toml_string(value) + "\n";
  };
  text_line("label", label);
  text_line("operator", operator_name);
  text_line("backend", backend);
  out += "objects = " + array(objects, toml_string) + "\n";
  out += "forms = " + array(forms, [](int f) { return std::to_string(f); }) + "\n";
  out += "approaches = " + array(approaches, toml_string) + "\n";
  if (!strategies.empty()) out += "strategies = " + array(strategies, toml_string) + "\n";
  if (repetitions != 1) out += "repetitions = " + std::to_string(repetitions) + "\n";
  if (seed) out += "seed = " + std::to_string(*seed) + "\n";
  out += "[grid]\nx_mm = " + array(x_mm, number) + "\ny_mm = " + array(y_mm, number) +
         "\nstep_mm = " + number(step_mm) + "\n";
  return out + tables;
}

std::string eight_trial_campaign(std::string_view name, std::string_view label) {
  CampaignFile file;
  file.name = std::string(name);
  file.label = std::string(label);
  file.repetitions = 2;
  file.seed = 3;
  file.x_mm = {0.0, 10.0};
  return file.toml();
}

std::filesystem::path temp_database_path(std::string_view stem) {
  return std::filesystem::temp_directory_path() /
         (std::string(stem) + "-" + std::to_string(getpid()) + ".db");
}

void remove_database_files(const std::filesystem::path& db) {
  std::error_code ec;
  for (const char* suffix : {"", "-wal", "-shm"})
    std::filesystem::remove(db.string() + suffix, ec);
}

std::string rehearsal_campaign() {
  CampaignFile file;
  file.name = "rehearsal";
  file.operator_name = "ana";
  file.backend = "emulator";
  file.strategies = {"adaptive"};
  file.seed = 5;
  file.x_mm = {0.0, 10.0};
  return file.toml();
}

}  // namespace graspctl::test
