#include "storage/export.hpp"

#include <fcntl.h>
#include <fmt/format.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstring>
#include <nlohmann/json.hpp>

namespace graspctl {
namespace {

std::string text_of(const SqlValue& v) {
  if (std::holds_alternative<std::nullptr_t>(v)) return "";
  if (const auto* i = std::get_if<std::int64_t>(&v)) return std::to_string(*i);
  if (const auto* d = std::get_if<double>(&v)) return fmt::format("{}", *d);
  return std::get<std::string>(v);
}

std::string csv_field(const std::string& s) {
  if (s.find_first_of(",\"\r\n") == std::string::npos) return s;
  std::string out = "\"";
  for (char c : s) {
    if (c == '"') out += '"';
    out += c;
  }
  return out + "\"";
}

// closes a file descriptor and removes a temporary file unless released
class TempFile {
 public:
  TempFile(int fd, std::string path) : fd_(fd), path_(std::move(path)) {}
  TempFile(const TempFile&) = delete;
  TempFile& operator=(const TempFile&) = delete;
  ~TempFile() {
    if (fd_ >= 0) ::close(fd_);
    if (!released_) ::unlink(path_.c_str());
  }
  int fd() const { return fd_; }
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

}  // namespace

std::string to_csv(const QueryResult& result) {
  std::string out;
  for (std::size_t i = 0; i < result.columns.size(); ++i)
    out += (i ? "," : "") + csv_field(result.columns[i]);
  out += "\n";
  for (const auto& row : result.rows) {
    for (std::size_t i = 0; i < row.size(); ++i)
      out += (i ? "," : "") + csv_field(text_of(row[i]));
    out += "\n";
  }
  return out;
}

std::string to_json(const QueryResult& result) {
  nlohmann::ordered_json all = nlohmann::ordered_json::array();
  for (const auto& row : result.rows) {
    nlohmann::ordered_json o = nlohmann::ordered_json::object();
    for (std::size_t i = 0; i < row.size(); ++i) {
      const SqlValue& v = row[i];
      if (std::holds_alternative<std::nullptr_t>(v))
        o[result.columns[i]] = nullptr;
      else if (const auto* n = std::get_if<std::int64_t>(&v))
        o[result.columns[i]] = *n;
      else if (const auto* d = std::get_if<double>(&v))
        o[result.columns[i]] = *d;
      else
        o[result.columns[i]] = std::get<std::string>(v);
    }
    all.push_back(std::move(o));
  }
  return all.dump(2) + "\n";
}

std::string to_table(const QueryResult& result, const std::vector<std::string>& columns) {
  std::vector<std::size_t> pick;
  for (std::size_t i = 0; i < result.columns.size(); ++i)
    if (columns.empty() ||
        std::find(columns.begin(), columns.end(), result.columns[i]) != columns.end())
      pick.push_back(i);
  std::vector<std::size_t> width(pick.size());
  for (std::size_t k = 0; k < pick.size(); ++k)
    width[k] = result.columns[pick[k]].size();
  std::vector<std::vector<std::string>> cells;
  for (const auto& row : result.rows) {
    std::vector<std::string> line;
    for (std::size_t k = 0; k < pick.size(); ++k) {
      line.push_back(text_of(row[pick[k]]));
      width[k] = std::max(width[k], line.back().size());
    }
    cells.push_back(std::move(line));
  }
  std::string out;
  auto emit = [&](const std::vector<std::string>& line) {
    std::string l;
    for (std::size_t k = 0; k < line.size(); ++k)
      l += fmt::format("{}{:<{}}", k ? "  " : "", line[k], width[k]);
    while (!l.empty() && l.back() == ' ')
      l.pop_back();
    out += l + "\n";
  };
  std::vector<std::string> header;
  header.reserve(pick.size());
  for (std::size_t i : pick)
    header.push_back(result.columns[i]);
  emit(header);
  for (const auto& line : cells)
    emit(line);
  out += fmt::format("({} row{})\n", result.rows.size(), result.rows.size() == 1 ? "" : "s");
  return out;
}

void write_file_atomically(const std::filesystem::path& path, std::string_view content) {
  const std::filesystem::path dir = path.has_parent_path() ? path.parent_path() : ".";
  std::error_code ec;
  if (!std::filesystem::is_directory(dir, ec))
    throw StorageError(
        fmt::format("{}: the folder {} does not exist", path.string(), dir.string()));
  if (std::filesystem::is_directory(path, ec))
    throw StorageError(fmt::format("{}: is a folder, not a file", path.string()));
  std::string pattern = (dir / ("." + path.filename().string() + ".tmp-XXXXXX")).string();
  const int fd = ::mkstemp(pattern.data());
  if (fd < 0)
    throw StorageError(fmt::format("{}: cannot write in {}: {}", path.string(), dir.string(),
                                   std::strerror(errno)));
  TempFile tmp(fd, pattern);
  ::fchmod(fd, 0644);
  std::size_t written = 0;
  while (written < content.size()) {
    const ssize_t n = ::write(fd, content.data() + written, content.size() - written);
    if (n < 0) {
      if (errno == EINTR) continue;
      throw StorageError(fmt::format("{}: write failed: {}", path.string(), std::strerror(errno)));
    }
    written += static_cast<std::size_t>(n);
  }
  if (::fsync(fd) != 0 || tmp.close_fd() != 0)
    throw StorageError(fmt::format("{}: write failed: {}", path.string(), std::strerror(errno)));
  if (::rename(tmp.path().c_str(), path.c_str()) != 0)
    throw StorageError(
        fmt::format("{}: cannot replace the file: {}", path.string(), std::strerror(errno)));
  tmp.release();
}

}  // namespace graspctl
