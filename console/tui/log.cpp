#include "console/tui/log.hpp"

#include <fmt/chrono.h>
#include <fmt/format.h>

#include <atomic>
#include <cerrno>
#include <chrono>
#include <cstring>

#include "controller/errors.hpp"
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

}  // namespace

Log::Log(const std::filesystem::path& path) : path_(path), file_(std::fopen(path.c_str(), "a")) {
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
