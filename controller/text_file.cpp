#include "controller/text_file.hpp"

#include <fmt/format.h>

#include <cerrno>
#include <cstring>
#include <fstream>
#include <system_error>

namespace graspctl {

TextFile read_text_file(const std::filesystem::path& path) {
  namespace fs = std::filesystem;
  TextFile out;
  std::error_code ec;
  const fs::file_status status = fs::status(path, ec);
  if (status.type() == fs::file_type::none) {
    out.error = fmt::format("cannot be read: {}", ec.message());
  } else if (!fs::exists(status)) {
    out.error = "no such file";
  } else if (fs::is_directory(status)) {
    out.error = "is a folder, not a file";
  } else if (!fs::is_regular_file(status)) {
    out.error = "is not a regular file (a pipe, a device or a socket)";
  }
  const std::uintmax_t size = out.error.empty() ? fs::file_size(path, ec) : 0;
  if (out.error.empty() && !ec && size > kMaxTextFileBytes)
    out.error = fmt::format("is {} bytes, more than the {} MiB an input file may have", size,
                            kMaxTextFileBytes >> 20U);
  if (!out.error.empty()) return out;
  std::ifstream in(path, std::ios::binary);
  if (!in) {
    out.error = fmt::format("cannot be read: {}", std::strerror(errno));
    return out;
  }
  // one byte more than its size, so that a file that grows past the limit while it is read is
  // refused too
  out.text.resize(static_cast<std::size_t>(ec ? kMaxTextFileBytes : size) + 1);
  in.read(out.text.data(), static_cast<std::streamsize>(out.text.size()));
  out.text.resize(static_cast<std::size_t>(in.gcount()));
  if (in.bad()) {
    out.text.clear();
    out.error = "cannot be read";
  } else if (out.text.size() > kMaxTextFileBytes) {
    out.text.clear();
    out.error =
        fmt::format("is more than the {} MiB an input file may have", kMaxTextFileBytes >> 20U);
  }
  return out;
}

}  // namespace graspctl
