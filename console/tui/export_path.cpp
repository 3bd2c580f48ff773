#include "console/tui/export_path.hpp"

#include <fmt/format.h>

#include <cctype>
#include <filesystem>

#include "controller/errors.hpp"

namespace graspctl::tui {
namespace {

bool name_character(char c) {
  return std::isalnum(static_cast<unsigned char>(c)) != 0 ||
         std::string_view("._-+=,@").find(c) != std::string_view::npos;
}

}  // namespace

std::string export_file_name(std::string_view campaign, std::string_view what,
                             std::string_view extension) {
  // operators as words, spaces as '-', anything else not safe in a name as '_'
  std::string slug;
  for (std::size_t i = 0; i < what.size(); ++i) {
    const std::string_view rest = what.substr(i);
    const auto take = [&](std::string_view op, std::string_view word) {
      if (!rest.starts_with(op)) return false;
      slug += word;
      i += op.size() - 1;
      return true;
    };
    if (take("!=", "_not_") || take("<=", "_le_") || take(">=", "_ge_") || take("<", "_lt_") ||
        take(">", "_gt_") || take("~", "_has_") || take("=", "_")) {
      continue;
    }
    const char c = what[i];
    if (c == ' ') {
      if (!slug.empty() && slug.back() != '-') slug += '-';
    } else {
      slug += std::isalnum(static_cast<unsigned char>(c)) != 0 || c == '.' || c == '-' ? c : '_';
    }
  }
  while (!slug.empty() && slug.back() == '-')
    slug.pop_back();
  if (slug.size() > 80) slug.resize(80);
  std::string name(campaign.empty() ? "trials" : campaign);
  if (!slug.empty()) name += "-" + slug;
  return name + std::string(extension);
}

void check_export_path(const std::string& path, std::string_view extension, std::string_view what) {
  if (path.empty()) throw ConfigError(fmt::format("type the path of the {}", what));
  const std::string name = std::filesystem::path(path).filename().string();
  if (!name.ends_with(extension) || name.size() == extension.size()) {
    throw ConfigError(fmt::format("'{}': the {}'s name must end in {}", path, what, extension));
  }
  for (const char c : name) {
    if (!name_character(c)) {
      throw ConfigError(fmt::format(
          "'{}': a file name of letters, digits and . _ - + = , @ only (found '{}')", path, c));
    }
  }
}

}  // namespace graspctl::tui
