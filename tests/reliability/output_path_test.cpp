// No command writes anything but a regular file at a path a user gave, through the binary: every
// output flag (export csv|json|map|panel|quality|engines --out, trial --trace|--snapshot|--plot,
// experiment springs|collision --out, console --log) and --db, onto a named pipe, a character
// device made with mknod (when this user may make one), a socket, a symbolic link to the
// system's /dev/null, '-' and a name of the wrong format. Each must exit with status 2 before any
// work, name the flag and the path, and leave the node and every file of its folder exactly as
// they were (inode, type, device number, and the bytes of the regular files).
#include <fmt/format.h>
#include <fmt/ranges.h>
#include <gtest/gtest.h>
#include <sys/socket.h>
#include <sys/stat.h>
#include <sys/sysmacros.h>
#include <sys/un.h>
#include <unistd.h>

#include <cstring>
#include <fstream>
#include <map>
#include <string>
#include <vector>

#include "tests/reliability/child.hpp"
#include "tests/support/process.hpp"

namespace graspctl::test {
namespace {

namespace fs = std::filesystem;

// a command with one output; "{out}" stands for the path under test, "{d}" for the folder
struct OutputFlag {
  std::vector<std::string> args;
  std::string flag;
  std::string ending;  // the name's ending its format needs ("" for a log or a database)
};

std::vector<OutputFlag> output_flags() {
  const std::vector<std::string> db = {"--db", "{d}/small.db", "--campaign", "small"};
  const auto with = [](std::vector<std::string> a, const std::vector<std::string>& b) {
    a.insert(a.end(), b.begin(), b.end());
    return a;
  };
  return {
      {with({"export", "csv"}, with(db, {"--out", "{out}"})), "--out", ".csv"},
      {with({"export", "json"}, with(db, {"--out", "{out}"})), "--out", ".json"},
      {with({"export", "map"}, with(db, {"--out", "{out}"})), "--out", ".png"},
      {with({"export", "panel"}, with(db, {"--out", "{out}"})), "--out", ".png"},
      {with({"export", "quality"}, with(db, {"--out", "{out}"})), "--out", ".png"},
      {with({"export", "engines"}, with(db, {"--out", "{out}"})), "--out", ".png"},
      {{"trial", "--trace", "{out}"}, "--trace", ".csv"},
      {{"trial", "--snapshot", "{out}"}, "--snapshot", ".png"},
      {{"trial", "--plot", "{out}"}, "--plot", ".png"},
      {{"experiment", "springs", "--out", "{out}"}, "--out", ".csv"},
      {{"experiment", "collision", "--out", "{out}"}, "--out", ".csv"},
      {{"console", "--db", "{d}/small.db", "--log", "{out}"}, "--log", ""},
      {{"campaign", "run", "{d}/small.toml", "--db", "{out}"}, "database", ""},
      {{"campaign", "list", "--db", "{out}"}, "database", ""},
  };
}

// what a path under test is made as
enum class Node { kFifo, kCharDevice, kSocket, kLinkToDevNull, kDash, kWrongEnding };

const char* name_of(Node n) {
  switch (n) {
    case Node::kFifo:
      return "a named pipe";
    case Node::kCharDevice:
      return "a character device";
    case Node::kSocket:
      return "a socket";
    case Node::kLinkToDevNull:
      return "a link to /dev/null";
    case Node::kDash:
      return "'-'";
    case Node::kWrongEnding:
      return "a wrong ending";
  }
  return "?";
}

// makes the node; the path an argument names (relative for '-', run in the folder); empty when
// this user may not make it
std::string make(const fs::path& dir, Node n, const std::string& ending) {
  const fs::path p = dir / ("out" + ending);
  switch (n) {
    case Node::kFifo:
      return ::mkfifo(p.c_str(), 0644) == 0 ? p.string() : "";
    case Node::kCharDevice:
      // the null device's numbers, made in the test's own folder
      return ::mknod(p.c_str(), S_IFCHR | 0666, makedev(1, 3)) == 0 ? p.string() : "";
    case Node::kSocket: {
      const int fd = ::socket(AF_UNIX, SOCK_STREAM, 0);
      sockaddr_un addr{};
      addr.sun_family = AF_UNIX;
      std::strncpy(addr.sun_path, p.c_str(), sizeof(addr.sun_path) - 1);
      const bool ok = ::bind(fd, reinterpret_cast<sockaddr*>(&addr), sizeof(addr)) == 0;
      ::close(fd);
      return ok ? p.string() : "";
    }
    case Node::kLinkToDevNull:
      return ::symlink("/dev/null", p.c_str()) == 0 ? p.string() : "";
    case Node::kDash:
      return "-";
    case Node::kWrongEnding:
      return ending.empty() ? "" : (dir / "out.jpg").string();
  }
  return "";
}

// every entry of a folder by name: its type, inode and device number, and a regular file's bytes
std::map<std::string, std::string> snapshot(const fs::path& dir) {
  std::map<std::string, std::string> out;
  for (const auto& e : fs::directory_iterator(dir)) {
    struct stat st {};
    ::lstat(e.path().c_str(), &st);
    std::string what = fmt::format("{}:{}:{}", st.st_mode & S_IFMT, st.st_ino, st.st_rdev);
    if (S_ISREG(st.st_mode)) what += ":" + read_file(e.path());
    out[e.path().filename().string()] = what;
  }
  return out;
}

std::string expand(std::string text, const fs::path& dir, const std::string& out) {
  for (auto [from, to] : {std::pair<std::string, std::string>{"{out}", out}, {"{d}", dir.string()}})
    for (auto at = text.find(from); at != std::string::npos; at = text.find(from, at + to.size()))
      text.replace(at, from.size(), to);
  return text;
}

TEST(OutputPath, NoCommandWritesAnythingButARegularFile) {
  TempDir base;
  std::ofstream(base / "small.toml") << short_campaign("small", 1, 1);
  const Timed made = run_with_deadline(
      {"campaign", "run", (base / "small.toml").string(), "--db", (base / "small.db").string()});
  ASSERT_EQ(made.status, 0) << made.err;
  struct stat null_before {};
  ASSERT_EQ(::stat("/dev/null", &null_before), 0);

  int tried = 0;
  int failed = 0;
  int devices = 0;
  for (const OutputFlag& f : output_flags()) {
    for (Node n : {Node::kFifo, Node::kCharDevice, Node::kSocket, Node::kLinkToDevNull, Node::kDash,
                   Node::kWrongEnding}) {
      if (n == Node::kDash && f.flag == "database") continue;  // a file named '-' is a file
      TempDir dir;
      fs::copy_file(base / "small.db", dir / "small.db");
      fs::copy_file(base / "small.toml", dir / "small.toml");
      const std::string out = make(dir.path(), n, f.ending);
      if (out.empty()) continue;
      if (n == Node::kCharDevice) ++devices;
      std::vector<std::string> args;
      for (const std::string& a : f.args)
        args.push_back(expand(a, dir.path(), out));
      const auto before = snapshot(dir.path());
      // '-' is a name relative to the folder the command runs in: the test's folder
      const Timed t = run_with_deadline(
          args, 20.0,
          n == Node::kDash ? std::vector<std::string>{"env", "-C", dir.path().string()}
                           : std::vector<std::string>{});
      ++tried;
      std::vector<std::string> problems;
      if (t.status != 2) problems.push_back(fmt::format("exit status {}", t.status));
      if (t.err.find(f.flag) == std::string::npos)
        problems.push_back(fmt::format("no '{}' in the message", f.flag));
      if (t.err.find(out) == std::string::npos) problems.emplace_back("the path is not named");
      if (snapshot(dir.path()) != before) problems.emplace_back("a node or a file changed");
      if (!problems.empty()) {
        ++failed;
        ADD_FAILURE() << fmt::format("graspctl {} onto {}: {}", fmt::join(f.args, " "), name_of(n),
                                     fmt::join(problems, "; "))
                      << "\n  " << t.err.substr(0, 400);
      }
    }
  }
  struct stat null_after {};
  ASSERT_EQ(::stat("/dev/null", &null_after), 0);
  EXPECT_TRUE(S_ISCHR(null_after.st_mode));
  EXPECT_EQ(null_after.st_ino, null_before.st_ino);
  RecordProperty("cases", tried);
  RecordProperty("not_refused_cleanly", failed);
  RecordProperty("device_cases", devices);
  EXPECT_GE(tried, 60);
}

}  // namespace
}  // namespace graspctl::test
