#include "storage/export.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <nlohmann/json.hpp>

namespace graspctl {
namespace {

std::string text_of(const SqlValue& v) {
  if (std::holds_alternative<std::nullptr_t>(v)) return "";
  if (const auto* i = std::get_if<std::int64_t>(&v)) return std::to_string(*i);
  if (const auto* d = std::get_if<double>(&v)) return fmt::format("{}", *d);
  return std::get<std::string>(v);
}

// the length of the valid UTF-8 sequence at text[i] that is no control character (C1 included),
// or 0
std::size_t printable_sequence(std::string_view text, std::size_t i) {
  const auto c = static_cast<unsigned char>(text[i]);
  if (c < 0x80) return c >= 0x20 && c != 0x7f ? 1 : 0;
  const std::size_t n = c >= 0xf0 && c < 0xf5 ? 4 : c >= 0xe0 ? 3 : c >= 0xc2 && c < 0xe0 ? 2 : 0;
  if (n == 0 || i + n > text.size()) return 0;
  for (std::size_t k = 1; k < n; ++k)
    if ((static_cast<unsigned char>(text[i + k]) & 0xc0U) != 0x80) return 0;
  // U+0080 to U+009F: the C1 controls (CSI among them)
  if (c == 0xc2 && static_cast<unsigned char>(text[i + 1]) < 0xa0) return 0;
  return n;
}

// text as a terminal may show it: control characters, invalid UTF-8 and blobs' bytes as \xHH, so
// that what a database holds cannot move the cursor or change the terminal
std::string printable(std::string_view text) {
  std::string out;
  out.reserve(text.size());
  for (std::size_t i = 0; i < text.size();) {
    if (const std::size_t n = printable_sequence(text, i); n > 0) {
      out.append(text.substr(i, n));
      i += n;
    } else {
      out += fmt::format("\\x{:02x}", static_cast<unsigned char>(text[i]));
      ++i;
    }
  }
  return out;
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
      line.push_back(printable(text_of(row[pick[k]])));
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

}  // namespace graspctl
