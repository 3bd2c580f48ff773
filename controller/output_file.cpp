#include "controller/output_file.hpp"

#include <fcntl.h>
#include <fmt/format.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <cstring>

#include "controller/errors.hpp"

namespace graspctl {
namespace {

namespace fs = std::filesystem;

// what a node that is not a regular file is, as a message names it; empty for a regular file
std::string not_regular(const struct stat& st) {
  switch (st.st_mode & S_IFMT) {
    case S_IFREG:
      return "";
    case S_IFDIR:
      return "is a folder, not a file";
    case S_IFCHR:
      return "is a character device (like /dev/null), not a regular file";
    case S_IFBLK:
      return "is a block device (a disk), not a regular file";
    case S_IFIFO:
      return "is a named pipe (FIFO), not a regular file";
    case S_IFSOCK:
      return "is a socket, not a regular file";
    default:
      return "is not a regular file";
  }
}

// "is a symbolic link to TARGET ..." for a link; the rename would replace the link itself
std::string symlink_problem(const fs::path& path) {
  std::error_code ec;
  const fs::path target = fs::read_symlink(path, ec);
  return fmt::format(
      "is a symbolic link{}, which writing would replace; graspctl writes regular files only "
      "(give the path of a regular file{})",
      ec ? "" : fmt::format(" (to {})", target.string()),
      ec ? "" : ", such as the link's target if it is one");
}

bool ends_with_extension(const fs::path& path, std::string_view extension) {
  std::string name = path.filename().string();
  if (name.size() <= extension.size()) return false;
  std::transform(name.begin(), name.end(), name.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return name.ends_with(extension);
}

// what is wrong with a path that does not exist yet: its folder
std::string folder_problem(const fs::path& path) {
  const fs::path dir = path.has_parent_path() ? path.parent_path() : fs::path(".");
  struct stat st {};
  if (::stat(dir.c_str(), &st) != 0)
    return fmt::format("cannot be written: the folder {} {}", dir.string(),
                       errno == ENOENT ? "does not exist" : std::strerror(errno));
  if (!S_ISDIR(st.st_mode))
    return fmt::format("cannot be written: {} is not a folder", dir.string());
  if (::access(dir.c_str(), W_OK) != 0)
    return fmt::format("cannot be written: the folder {} is not writable ({})", dir.string(),
                       std::strerror(errno));
  return "";
}

// closes a file descriptor and removes the temporary file unless released
class TempFile {
 public:
  TempFile(int fd, std::string path) : fd_(fd), path_(std::move(path)) {}
  TempFile(const TempFile&) = delete;
  TempFile& operator=(const TempFile&) = delete;
  ~TempFile() {
    if (fd_ >= 0) ::close(fd_);
    if (!released_) ::unlink(path_.c_str());
  }
  int close_fd() {
    const int rc = ::close(fd_);
    fd_ = -1;
    return rc;
  }
  void release() { released_ = true; }
  const std::string& path() const { return path_; }

 private:
  int fd_;
  std::string path_;
  bool released_ = false;
};

std::atomic<const std::atomic<bool>*> g_output_stop{nullptr};

[[noreturn]] void write_failed(const fs::path& path, std::string_view what) {
  throw Error(
      fmt::format("{}: {}: {} (the file is as it was)", path.string(), what, std::strerror(errno)));
}

}  // namespace

void stop_outputs_on(const std::atomic<bool>* flag) noexcept {
  g_output_stop.store(flag);
}

std::string_view output_extension(OutputFormat format) noexcept {
  switch (format) {
    case OutputFormat::kCsv:
      return ".csv";
    case OutputFormat::kJson:
      return ".json";
    case OutputFormat::kPng:
      return ".png";
    case OutputFormat::kLog:
      return "";
  }
  return "";
}

std::string output_path_problem(const fs::path& path, OutputFormat format) {
  if (path.empty()) return "no file name given";
  if (path == "-")
    return "'-' is not standard output here: graspctl writes its outputs to files only (rows "
           "go to standard output with graspctl query --csv or --json)";
  struct stat st {};
  if (::lstat(path.c_str(), &st) == 0) {
    if (S_ISLNK(st.st_mode)) return symlink_problem(path);
    if (std::string kind = not_regular(st); !kind.empty())
      return kind + "; graspctl writes regular files only and leaves it untouched";
  } else if (errno != ENOENT && errno != ENOTDIR) {
    return fmt::format("cannot be examined: {}", std::strerror(errno));
  } else if (std::string folder = folder_problem(path); !folder.empty()) {
    return folder;
  }
  const std::string_view extension = output_extension(format);
  if (!extension.empty() && !ends_with_extension(path, extension))
    return fmt::format("expected a name ending in {} (the file holds {} data)", extension,
                       format == OutputFormat::kCsv    ? "CSV"
                       : format == OutputFormat::kJson ? "JSON"
                                                       : "PNG");
  return "";
}

void require_output_path(std::string_view role, const fs::path& path, OutputFormat format) {
  if (std::string problem = output_path_problem(path, format); !problem.empty())
    throw ConfigError(fmt::format("{} {}: {}", role, path.string(), problem));
}

void write_output_file(const fs::path& path, std::string_view content, OutputFormat format) {
  require_output_path("output", path, format);
  const fs::path dir = path.has_parent_path() ? path.parent_path() : fs::path(".");
  std::string pattern = (dir / ("." + path.filename().string() + ".tmp-XXXXXX")).string();
  const int fd = ::mkostemp(pattern.data(), O_CLOEXEC);
  if (fd < 0) write_failed(path, fmt::format("cannot write in {}", dir.string()));
  TempFile tmp(fd, pattern);
  ::fchmod(fd, 0644);
  std::size_t written = 0;
  while (written < content.size()) {
    const ssize_t n = ::write(fd, content.data() + written, content.size() - written);
    if (n < 0) {
      if (errno == EINTR) continue;
      write_failed(path, "write failed");
    }
    written += static_cast<std::size_t>(n);
  }
  if (::fsync(fd) != 0 || tmp.close_fd() != 0) write_failed(path, "write failed");
  if (const std::atomic<bool>* stop = g_output_stop.load(); stop != nullptr && stop->load())
    throw StoppedError(fmt::format("{}: stopped by a signal; nothing was written", path.string()));
  // the path may have changed since it was checked: never rename over anything but a file
  struct stat st {};
  if (::lstat(path.c_str(), &st) == 0 && !S_ISREG(st.st_mode))
    throw ConfigError(fmt::format("output {}: {}", path.string(),
                                  S_ISLNK(st.st_mode) ? symlink_problem(path) : not_regular(st)));
  if (::rename(tmp.path().c_str(), path.c_str()) != 0)
    write_failed(path, "cannot replace the file");
  tmp.release();
}

}  // namespace graspctl
