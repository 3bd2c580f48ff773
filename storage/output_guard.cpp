#include "storage/output_guard.hpp"

#include <fmt/format.h>

#include <system_error>

#include "controller/errors.hpp"

namespace graspctl {
namespace {

namespace fs = std::filesystem;

// one path a file occupies: the file itself (no suffix) or a companion SQLite keeps beside it
struct Occupied {
  fs::path path;
  std::string suffix;
};

// the paths a file occupies; a database's by the name it was given and by its real path
std::vector<Occupied> occupied(const CommandFile& f) {
  if (f.kind != CommandFile::Kind::kDatabase) return {{f.path, ""}};
  if (f.path == ":memory:") return {};
  std::vector<fs::path> names{f.path};
  std::error_code ec;
  const fs::path real = fs::weakly_canonical(f.path, ec);
  if (!ec && real != f.path) names.push_back(real);
  std::vector<Occupied> out;
  for (const fs::path& name : names) {
    out.push_back({name, ""});
    for (const char* suffix : {"-wal", "-shm", "-journal"})
      out.push_back({name.string() + suffix, suffix});
  }
  return out;
}

// "--out t.db-wal: that is the -wal file that SQLite keeps beside the database t.db, ..."
std::string clash_message(const CommandFile& out, const CommandFile& other, const Occupied& taken) {
  const std::string head = fmt::format("{} {}: that is ", out.role, out.path.string());
  if (other.kind == CommandFile::Kind::kOutput)
    return head +
           fmt::format("also the file of {}; writing both would lose one. Choose another file.",
                       other.role);
  const std::string what = taken.suffix.empty()
                               ? fmt::format("{} {}", other.role, other.path.string())
                               : fmt::format("the {} file that SQLite keeps beside {} {}",
                                             taken.suffix, other.role, other.path.string());
  return head + what + ", which this command reads; writing there would replace it. " +
         "Choose another file.";
}

}  // namespace

bool same_file(const fs::path& a, const fs::path& b) {
  std::error_code ea;
  std::error_code eb;
  if (fs::exists(a, ea) && fs::exists(b, eb)) {
    std::error_code ec;
    const bool same = fs::equivalent(a, b, ec);
    if (!ec) return same;
  }
  std::error_code ca;
  std::error_code cb;
  const fs::path real_a = fs::weakly_canonical(a, ca);
  const fs::path real_b = fs::weakly_canonical(b, cb);
  if (ca || cb) return a.lexically_normal() == b.lexically_normal();
  return real_a == real_b;
}

void check_command_files(const std::vector<CommandFile>& files) {
  for (const CommandFile& out : files) {
    if (out.kind != CommandFile::Kind::kOutput || out.path.empty()) continue;
    for (const CommandFile& other : files) {
      if (&other == &out || other.path.empty()) continue;
      for (const Occupied& taken : occupied(other)) {
        if (same_file(out.path, taken.path)) throw ConfigError(clash_message(out, other, taken));
      }
    }
    require_output_path(out.role, out.path, out.format);
  }
}

}  // namespace graspctl
