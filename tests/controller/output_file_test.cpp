// Writing an output file: a regular file is replaced whole, a new one made in its folder; a
// device, a named pipe, a socket, a symbolic link, a folder, a missing folder and a name of the
// wrong format are refused, and the node at the path is exactly as it was (same inode, type and
// device number), with no temporary file left beside it.
#include "controller/output_file.hpp"

#include <gtest/gtest.h>
#include <sys/socket.h>
#include <sys/stat.h>
#include <sys/sysmacros.h>
#include <sys/un.h>
#include <unistd.h>

#include <cerrno>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <functional>
#include <random>
#include <set>
#include <sstream>
#include <string>

#include "controller/errors.hpp"
#include "tests/controller/property.hpp"

namespace graspctl {
namespace {

namespace fs = std::filesystem;

struct ScratchDir {
  ScratchDir() {
    std::string pattern = (fs::temp_directory_path() / "output-file-XXXXXX").string();
    path = ::mkdtemp(pattern.data());
  }
  ~ScratchDir() {
    std::error_code ec;
    fs::remove_all(path, ec);
  }
  fs::path operator/(const std::string& name) const { return path / name; }
  fs::path path;
};

// what identifies the node at a path: its inode, type and device number ("none" when absent)
std::string node_of(const fs::path& path) {
  struct stat st {};
  if (::lstat(path.c_str(), &st) != 0) return "none";
  std::ostringstream out;
  out << st.st_ino << ':' << (st.st_mode & S_IFMT) << ':' << st.st_rdev << ':' << st.st_size;
  return out.str();
}

std::set<std::string> names_in(const fs::path& dir) {
  std::set<std::string> out;
  for (const auto& e : fs::directory_iterator(dir))
    out.insert(e.path().filename().string());
  return out;
}

std::string read(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

// the kinds of node a test makes at a path; false when this user may not make it (a device
// needs root)
enum class Node {
  kNone,
  kRegular,
  kFolder,
  kFifo,
  kSocket,
  kCharDevice,
  kLinkToFile,
  kLinkToFifo,
  kDanglingLink
};

bool make_node(const fs::path& path, Node node) {
  switch (node) {
    case Node::kNone:
      return true;
    case Node::kRegular:
      std::ofstream(path) << "old content\n";
      return true;
    case Node::kFolder:
      return fs::create_directory(path);
    case Node::kFifo:
      return ::mkfifo(path.c_str(), 0644) == 0;
    case Node::kSocket: {
      const int fd = ::socket(AF_UNIX, SOCK_STREAM, 0);
      sockaddr_un addr{};
      addr.sun_family = AF_UNIX;
      if (path.string().size() >= sizeof(addr.sun_path)) return false;
      std::strcpy(addr.sun_path, path.c_str());
      const bool ok = ::bind(fd, reinterpret_cast<sockaddr*>(&addr), sizeof(addr)) == 0;
      ::close(fd);
      return ok;
    }
    case Node::kCharDevice:
      // the null device's numbers, in the test's folder: never the system's own node
      return ::mknod(path.c_str(), S_IFCHR | 0644, makedev(1, 3)) == 0;
    case Node::kLinkToFile:
      std::ofstream(path.string() + ".target") << "target\n";
      return ::symlink((path.string() + ".target").c_str(), path.c_str()) == 0;
    case Node::kLinkToFifo:
      return ::mkfifo((path.string() + ".target").c_str(), 0644) == 0 &&
             ::symlink((path.string() + ".target").c_str(), path.c_str()) == 0;
    case Node::kDanglingLink:
      return ::symlink("/nonexistent/graspctl-test", path.c_str()) == 0;
  }
  return false;
}

std::string problem_of(const std::function<void()>& f) {
  try {
    f();
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "";
}

TEST(OutputFile, ReplacesARegularFileWholeAndMakesANewOne) {
  const ScratchDir dir;
  make_node(dir / "a.csv", Node::kRegular);
  write_output_file(dir / "a.csv", "x,y\n1,2\n", OutputFormat::kCsv);
  EXPECT_EQ(read(dir / "a.csv"), "x,y\n1,2\n");
  write_output_file(dir / "B.PNG", std::string("\x89PNG\0", 5), OutputFormat::kPng);
  EXPECT_EQ(read(dir / "B.PNG"), std::string("\x89PNG\0", 5));
  write_output_file(dir / "console.log", "", OutputFormat::kLog);
  EXPECT_TRUE(fs::is_regular_file(dir / "console.log"));
  EXPECT_EQ(names_in(dir.path), (std::set<std::string>{"a.csv", "B.PNG", "console.log"}));
}

TEST(OutputFile, RefusesEveryPathThatIsNotARegularFileNamingWhatItIs) {
  const ScratchDir dir;
  struct Case {
    Node node;
    std::string name;
    std::string words;
  };
  const std::vector<Case> cases = {
      {Node::kFolder, "f.csv", "is a folder"},
      {Node::kFifo, "p.csv", "is a named pipe (FIFO)"},
      {Node::kSocket, "s.csv", "is a socket"},
      {Node::kCharDevice, "d.csv", "is a character device"},
      {Node::kLinkToFile, "l.csv", "is a symbolic link (to "},
      {Node::kLinkToFifo, "lp.csv", "is a symbolic link"},
      {Node::kDanglingLink, "ld.csv", "is a symbolic link"},
  };
  int made = 0;
  for (const Case& c : cases) {
    const fs::path path = dir / c.name;
    if (!make_node(path, c.node)) continue;  // a device when not root
    ++made;
    const std::string before = node_of(path);
    const auto names = names_in(dir.path);
    const std::string why =
        problem_of([&] { write_output_file(path, "new\n", OutputFormat::kCsv); });
    EXPECT_NE(why.find(path.string()), std::string::npos) << why;
    EXPECT_NE(why.find(c.words), std::string::npos) << why;
    EXPECT_EQ(problem_of([&] {
                require_output_path("--out", path, OutputFormat::kCsv);
              }).rfind("--out " + path.string() + ": ", 0),
              0U);
    EXPECT_EQ(node_of(path), before) << c.name;
    EXPECT_EQ(names_in(dir.path), names) << "a temporary file was left for " << c.name;
  }
  EXPECT_GE(made, static_cast<int>(cases.size()) - 1);
}

TEST(OutputFile, RefusesAMissingFolderADashAndAWrongEnding) {
  const ScratchDir dir;
  make_node(dir / "file", Node::kRegular);
  const auto why = [](const fs::path& p, OutputFormat f) { return output_path_problem(p, f); };
  EXPECT_NE(why(dir / "nodir" / "x.csv", OutputFormat::kCsv).find("does not exist"),
            std::string::npos);
  EXPECT_NE(why(dir / "file" / "x.csv", OutputFormat::kCsv).find("not a folder"),
            std::string::npos);
  EXPECT_NE(why("-", OutputFormat::kCsv).find("'-' is not standard output"), std::string::npos);
  EXPECT_EQ(why("", OutputFormat::kCsv), "no file name given");
  EXPECT_NE(why(dir / "x.jpg", OutputFormat::kPng).find("ending in .png"), std::string::npos);
  EXPECT_NE(why(dir / "x.csv", OutputFormat::kJson).find("ending in .json"), std::string::npos);
  EXPECT_NE(why(dir / ".png", OutputFormat::kPng).find("ending in .png"), std::string::npos);
  EXPECT_NE(why(dir / "x", OutputFormat::kCsv).find("ending in .csv"), std::string::npos);
  EXPECT_EQ(why(dir / "x.Json", OutputFormat::kJson), "");
  EXPECT_EQ(why(dir / "any name", OutputFormat::kLog), "");
  EXPECT_EQ(names_in(dir.path), (std::set<std::string>{"file"}));
}

// seeded random nodes, names and formats: either the path held a regular file or nothing, its
// name fits the format, and it now holds exactly the new content; or the write was refused and
// the node (and the folder) is exactly as it was
TEST(OutputFileProperty, EitherWritesExactlyTheContentOrChangesNothing) {
  const ScratchDir dir;
  std::mt19937_64 rng(36);
  const std::vector<Node> nodes = {Node::kNone,       Node::kRegular,    Node::kFolder,
                                   Node::kFifo,       Node::kSocket,     Node::kCharDevice,
                                   Node::kLinkToFile, Node::kLinkToFifo, Node::kDanglingLink};
  const std::vector<std::string> endings = {".csv", ".CSV", ".json",   ".png",
                                            ".jpg", "",     ".csv.tmp"};
  const std::vector<OutputFormat> formats = {OutputFormat::kCsv, OutputFormat::kJson,
                                             OutputFormat::kPng, OutputFormat::kLog};
  const int cases = testing::property_cases(400);
  for (int i = 0; i < cases; ++i) {
    const Node node = nodes[rng() % nodes.size()];
    const std::string& ending = endings[rng() % endings.size()];
    const OutputFormat format = formats[rng() % formats.size()];
    const fs::path path = dir / ("case" + std::to_string(i) + ending);
    if (!make_node(path, node)) continue;
    const std::string before = node_of(path);
    const auto names = names_in(dir.path);
    const std::string content(rng() % 5000, static_cast<char>('a' + i % 26));
    const std::string ext(output_extension(format));
    std::string lower = ending;
    for (char& c : lower)
      c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
    const bool may =
        (node == Node::kNone || node == Node::kRegular) && (ext.empty() || lower == ext);
    std::string refused;
    try {
      write_output_file(path, content, format);
    } catch (const Error& e) {
      refused = e.what();
    }
    if (may) {
      EXPECT_EQ(refused, "") << path;
      EXPECT_EQ(read(path), content) << path;
      EXPECT_TRUE(fs::is_regular_file(fs::symlink_status(path)));
    } else {
      EXPECT_NE(refused, "") << path;
      EXPECT_EQ(node_of(path), before) << path;
      EXPECT_EQ(names_in(dir.path), names) << path;
    }
  }
}

}  // namespace
}  // namespace graspctl
