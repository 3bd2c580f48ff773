#include "tests/support/fixtures.hpp"

#include <unistd.h>

#include <system_error>

namespace graspctl::test {

std::string eight_trial_campaign(std::string_view name, std::string_view label) {
  std::string text = "name = \"";
  text.append(name).append("\"\nlabel = \"").append(label).append("\"\n");
  text += R"(objects = ["glue_stick"]
forms = [2]
approaches = ["top"]
repetitions = 2
seed = 3
[grid]
x_mm = [0, 10]
y_mm = [0, 0]
step_mm = 10
)";
  return text;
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
  return R"(name = "rehearsal"
operator = "ana"
backend = "emulator"
objects = ["glue_stick"]
forms = [2]
approaches = ["top"]
strategies = ["adaptive"]
seed = 5
[grid]
x_mm = [0, 10]
y_mm = [0, 0]
step_mm = 10
)";
}

}  // namespace graspctl::test
