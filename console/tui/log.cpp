#include "console/tui/log.hpp"

#include <fmt/chrono.h>
#include <fmt/format.h>

#include <cerrno>
#include <chrono>
#include <cstring>

#include "controller/errors.hpp"

namespace graspctl::tui {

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

}  // namespace graspctl::tui
