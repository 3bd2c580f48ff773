#pragma once
//! The console's log file: one line per event (start, keys that change state, work started and
//! stopped, errors), with a UTC time stamp. The screen is for the operator; the log is what is left
//! afterwards. Thread-safe: workers and the screen write to the same log.

#include <cstdio>
#include <filesystem>
#include <memory>
#include <mutex>
#include <string_view>

namespace graspctl::tui {

class Log {
 public:
  //! Opens path for appending; throws ConfigError naming the path if it cannot be opened.
  explicit Log(const std::filesystem::path& path);
  Log(const Log&) = delete;
  Log& operator=(const Log&) = delete;

  //! Appends one line ("2026-12-13T05:10:42.123Z message") and flushes it.
  void write(std::string_view message) noexcept;
  const std::filesystem::path& path() const noexcept { return path_; }

 private:
  struct FileCloser {
    void operator()(std::FILE* f) const noexcept { std::fclose(f); }
  };
  std::filesystem::path path_;
  std::mutex mutex_;
  std::unique_ptr<std::FILE, FileCloser> file_;
};

//! While it lives, a database connection that cannot close (storage's set_close_report) reports
//! to this log instead of the standard error stream, which curses owns: a line there would be
//! drawn over the screen and lost. One at a time; the previous receiver is restored at the end.
class CloseReportsToLog {
 public:
  explicit CloseReportsToLog(Log& log) noexcept;
  CloseReportsToLog(const CloseReportsToLog&) = delete;
  CloseReportsToLog& operator=(const CloseReportsToLog&) = delete;
  ~CloseReportsToLog();

 private:
  void (*previous_)(const char*) = nullptr;
};

}  // namespace graspctl::tui
