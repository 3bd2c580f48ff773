// Reading an input text file: a folder, a pipe, a device and an oversized file are refused
// without being read (a FIFO is never opened, so nothing blocks), a regular file is read whole.
#include "controller/text_file.hpp"

#include <gtest/gtest.h>
#include <sys/stat.h>

#include <cstdlib>
#include <fstream>
#include <string>

namespace graspctl {
namespace {

// a folder of the test's own, removed with what it holds
struct ScratchDir {
  ScratchDir() {
    std::string pattern = (std::filesystem::temp_directory_path() / "text-file-XXXXXX").string();
    path = ::mkdtemp(pattern.data());
  }
  ~ScratchDir() {
    std::error_code ec;
    std::filesystem::remove_all(path, ec);
  }
  std::filesystem::path operator/(const char* name) const { return path / name; }
  std::filesystem::path path;
};

TEST(TextFile, ReadsARegularFileWholeAndRefusesWhatIsNotOne) {
  const ScratchDir dir;
  const std::string text =
      "name = \"x\"\n# a line with a NUL byte follows\n" + std::string(1, '\0');
  std::ofstream(dir / "a.toml", std::ios::binary) << text;
  const TextFile ok = read_text_file(dir / "a.toml");
  EXPECT_EQ(ok.error, "");
  EXPECT_EQ(ok.text, text);

  EXPECT_EQ(read_text_file(dir / "missing.toml").error, "no such file");
  std::filesystem::create_directory(dir / "folder.toml");
  EXPECT_EQ(read_text_file(dir / "folder.toml").error, "is a folder, not a file");
  ASSERT_EQ(::mkfifo((dir / "fifo.toml").c_str(), 0600), 0);
  const TextFile fifo = read_text_file(dir / "fifo.toml");
  EXPECT_NE(fifo.error.find("not a regular file"), std::string::npos) << fifo.error;
  EXPECT_NE(read_text_file("/dev/zero").error.find("not a regular file"), std::string::npos);

  // the limit: a file of exactly kMaxTextFileBytes is read, one byte more is refused
  {
    std::ofstream big(dir / "big.toml", std::ios::binary);
    big << std::string(kMaxTextFileBytes, '#');
  }
  const TextFile at_limit = read_text_file(dir / "big.toml");
  EXPECT_EQ(at_limit.error, "");
  EXPECT_EQ(at_limit.text.size(), kMaxTextFileBytes);
  std::ofstream(dir / "big.toml", std::ios::binary | std::ios::app) << "#";
  const TextFile over = read_text_file(dir / "big.toml");
  EXPECT_NE(over.error.find("more than the 4 MiB"), std::string::npos) << over.error;
  EXPECT_TRUE(over.text.empty());
}

}  // namespace
}  // namespace graspctl
