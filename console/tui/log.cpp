#include "console/tui/log.hpp"

#include <fcntl.h>
#include <fmt/chrono.h>
#include <fmt/format.h>
#include <sys/stat.h>
#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <chrono>
#include <cstring>

#include "controller/errors.hpp"
#include "controller/output_file.hpp"
#include "storage/database.hpp"

namespace graspctl::tui {
namespace {

// the log that storage's close reports go to (set_close_report takes a plain function)
std::atomic<Log*> g_close_log{nullptr};

void report_to_log(const char* line) {
  Log* log = g_close_log.load();
  if (log == nullptr) return;
  try {
    log->write(fmt::format("storage: {}", line));
  } catch (...) {
    // called while a connection closes, from a destructor: nothing may escape
  }
}

// opens path to append to it: a regular file or a new one, never through a link, never blocking
// on a pipe, and refused when what it opened is not a regular file
std::FILE* open_log(const std::filesystem::path& path) {
  require_output_path("the console log file", path, OutputFormat::kLog);
  const int fd = ::open(path.c_str(),
                        O_WRONLY | O_APPEND | O_CREAT | O_NOFOLLOW | O_NONBLOCK | O_CLOEXEC, 0644);
  struct stat st {};
  if (fd < 0 || ::fstat(fd, &st) != 0 || !S_ISREG(st.st_mode)) {
    const int error = fd < 0 ? errno : EINVAL;
    if (fd >= 0) ::close(fd);
    throw ConfigError(fmt::format("cannot open the console log file {}: {}", path.string(),
                                  std::strerror(error)));
  }
  std::FILE* file = ::fdopen(fd, "a");
  if (file == nullptr) ::close(fd);
  return file;
}

}  // namespace

Log::Log(const std::filesystem::path& path) : path_(path), file_(open_log(path)) {
  if (!file_) {
    throw ConfigError(fmt::format("cannot open the console log file {}: {}", path.string(),
                                  std::strerror(errno)));
  }
}

void Log::write(std::string_view message) noexcept {
  try {
    const auto now = std::chrono::system_clock::now();
    const auto ms = std::chrono::time_point_cast<std::chrono::milliseconds>(now);
    const std::string line = fmt::format("{:%Y-%m-%dT%H:%M:%S}Z {}\n", ms, message);
    const std::lock_guard lock(mutex_);
    std::fwrite(line.data(), 1, line.size(), file_.get());
    std::fflush(file_.get());
  } catch (...) {
    // a log line that cannot be formatted is dropped: logging never takes the console down
  }
}

CloseReportsToLog::CloseReportsToLog(Log& log) noexcept {
  g_close_log.store(&log);
  previous_ = set_close_report(&report_to_log);
}

CloseReportsToLog::~CloseReportsToLog() {
  set_close_report(previous_);
  g_close_log.store(nullptr);
}

}  // namespace graspctl::tui
