#pragma once
// The numbers of an input file and hostile values for them, for the property tests of every
// reader (campaign file, hand model, object catalogue): where each number stands in the text,
// seeded adversarial literals (integers beyond 2^53 and 2^63, infinities, NaN, subnormals, hex,
// underscores, signs, exponents, values of other types), and the canonical spelling of the value
// a literal denotes, so that a test can say "accepted with exactly its value, or refused naming
// its line".

#include <fmt/format.h>
#include <gtest/gtest.h>
#include <toml++/toml.h>

#include <cmath>
#include <cstdint>
#include <functional>
#include <optional>
#include <random>
#include <string>
#include <string_view>
#include <vector>

namespace graspctl::test {

// one number of a TOML text: where it stands (offsets into the text, its 1-based line) and the
// lines of the entry that holds it: from the header of its top-level table ([palm],
// [[objects]]; its sub-tables, [[objects.parts]], belong to it), or the file's first line, to the
// line before the next such header. A check of several values together may name any of them.
struct NumberSite {
  std::size_t begin = 0;
  std::size_t end = 0;
  int line = 0;
  int entry_first = 1;
  int entry_last = 1;
};

// the lines of the top-level entry around line
inline std::pair<int, int> entry_lines(std::string_view text, int line) {
  std::vector<int> headers;
  int n = 1;
  for (std::size_t at = 0;; ++n) {
    const std::size_t next = text.find('\n', at);
    const std::string_view l = text.substr(at, next == std::string_view::npos ? next : next - at);
    const std::size_t close = l.find(']');
    if (l.starts_with('[') && close != std::string_view::npos &&
        l.substr(0, close).find('.') == std::string_view::npos)
      headers.push_back(n);
    if (next == std::string_view::npos) break;
    at = next + 1;
  }
  int first = 1;
  int last = n;
  for (int h : headers) {
    if (h <= line) first = h;
    if (h > line) {
      last = h - 1;
      break;
    }
  }
  return {first, last};
}

inline std::size_t offset_of(std::string_view text, const toml::source_position& at) {
  std::size_t offset = 0;
  for (toml::source_index line = 1; line < at.line; ++line)
    offset = text.find('\n', offset) + 1;
  return offset + at.column - 1;
}

// every integer and floating-point value of text, in arrays too
inline std::vector<NumberSite> number_sites(std::string_view text) {
  std::vector<NumberSite> out;
  const toml::table root = toml::parse(text);
  const auto visit = [&](auto&& self, const toml::node& node) -> void {
    if (node.is_number()) {
      const toml::source_region& r = node.source();
      const int line = static_cast<int>(r.begin.line);
      const auto [first, last] = entry_lines(text, line);
      out.push_back({offset_of(text, r.begin), offset_of(text, r.end), line, first, last});
    } else if (const toml::array* a = node.as_array()) {
      for (const toml::node& e : *a)
        self(self, e);
    } else if (const toml::table* t = node.as_table()) {
      for (const auto& [key, value] : *t)
        self(self, value);
    }
  };
  visit(visit, root);
  return out;
}

// a hostile or unusual literal for a number's place
inline std::string adversarial_literal(std::mt19937_64& rng) {
  static const std::vector<std::string> kFixed = {
      "9007199254740992",
      "9007199254740993",
      "-9007199254740993",
      "9223372036854775807",
      "-9223372036854775808",
      "99999999999999999999",
      "1e308",
      "1.7976931348623157e308",
      "1e309",
      "inf",
      "-inf",
      "nan",
      "-0.0",
      "5e-324",
      "1e-320",
      "0x7fffffffffffffff",
      "0x10",
      "0o17",
      "1_000",
      "+42",
      "1.5E2",
      "150e-0",
      "0",
      "-1",
      "\"5\"",
      "true",
      "[1, 2]",
      "1979-05-27",
      "0.1",
      "2",
  };
  switch (rng() % 3) {
    case 0:
      return kFixed[rng() % kFixed.size()];
    case 1: {  // an integer of any magnitude up to 2^63
      const int bits = static_cast<int>(rng() % 63);
      const auto v = static_cast<std::int64_t>(rng() >> (63 - bits) >> 1);
      return std::to_string(rng() % 2 == 0 ? v : -v);
    }
    default: {  // a float across the magnitudes
      const double e = std::uniform_real_distribution<double>(-12.0, 12.0)(rng);
      const double v = (rng() % 2 == 0 ? 1.0 : -1.0) * std::pow(10.0, e);
      return fmt::format("{:.17e}", v);
    }
  }
}

// the value a TOML literal denotes, spelled canonically ("1000" for 1_000, "150.0" for 1.5E2);
// empty when it is no number
inline std::string canonical_literal(const std::string& literal) {
  toml::table t;
  try {
    t = toml::parse("v = " + literal);
  } catch (const toml::parse_error&) {
    return "";
  }
  const toml::node* v = t.get("v");
  if (v == nullptr) return "";
  if (const auto* i = v->as_integer()) return std::to_string(i->get());
  if (const auto* f = v->as_floating_point()) {
    const double d = f->get();
    if (std::isnan(d)) return "nan";
    if (std::isinf(d)) return d > 0 ? "inf" : "-inf";
    return fmt::format("{:.17e}", d);
  }
  return "";
}

// the value of an integer literal, when it is one
inline std::optional<std::int64_t> integer_literal(const std::string& literal) {
  try {
    const toml::table t = toml::parse("v = " + literal);
    const toml::node* v = t.get("v");
    if (const auto* i = v != nullptr ? v->as_integer() : nullptr) return i->get();
  } catch (const toml::parse_error&) {
  }
  return std::nullopt;
}

inline std::string with_literal(std::string text, const NumberSite& site,
                                const std::string& literal) {
  return text.replace(site.begin, site.end - site.begin, literal);
}

// What a reader made of a text: a projection of every value it read (exact: hex floats), or the
// message it refused the text with.
struct ReadResult {
  bool accepted = false;
  std::string text;
};

// The property every reader of an input file keeps, over seeded cases: each number of base,
// replaced by an adversarial literal, is either refused with a message naming "SOURCE:LINE:" of
// that number (or of its entry, for a check of several values together), or accepted with exactly
// the value the literal denotes (the same result as its canonical spelling; finite; an integer
// beyond 2^53 only where the field takes integers alone). read returns the projection, or throws
// for a refusal; anything else it throws fails the test. Returns the number of cases that were
// accepted.
inline int check_number_property(const std::string& base, const std::string& source,
                                 const std::function<ReadResult(const std::string&)>& read,
                                 int cases, std::uint64_t seed) {
  const std::vector<NumberSite> sites = number_sites(base);
  EXPECT_GT(sites.size(), 5U);
  for (const NumberSite& s : sites)
    EXPECT_NE(canonical_literal(base.substr(s.begin, s.end - s.begin)), "")
        << "line " << s.line << ": '" << base.substr(s.begin, s.end - s.begin) << "'";
  EXPECT_TRUE(read(base).accepted) << read(base).text;
  std::mt19937_64 rng(seed);
  int accepted = 0;
  for (int k = 0; k < cases; ++k) {
    const NumberSite& site = sites[rng() % sites.size()];
    const std::string literal = adversarial_literal(rng);
    const std::string text = with_literal(base, site, literal);
    const std::string what = fmt::format("case {}: line {}: '{}'", k, site.line, literal);
    const ReadResult r = read(text);
    if (!r.accepted) {
      bool named = r.text.find(fmt::format("{}:{}:", source, site.line)) != std::string::npos;
      for (int l = site.entry_first; l <= site.entry_last && !named; ++l)
        named = r.text.find(fmt::format("{}:{}:", source, l)) != std::string::npos;
      EXPECT_TRUE(named) << what << ": neither its line nor its entry's named: " << r.text;
      continue;
    }
    ++accepted;
    const std::string canonical = canonical_literal(literal);
    if (canonical.empty()) {
      ADD_FAILURE() << what << ": a value that is no number was accepted";
      continue;
    }
    EXPECT_TRUE(canonical != "nan" && canonical != "inf" && canonical != "-inf")
        << what << ": a value that is not finite was accepted";
    const ReadResult again = read(with_literal(base, site, canonical));
    EXPECT_TRUE(again.accepted) << what << ": its canonical spelling " << canonical
                                << " was refused: " << again.text;
    EXPECT_EQ(again.text, r.text) << what << ": read otherwise than its canonical spelling";
    const auto integer = integer_literal(literal);
    if (integer && (*integer > (std::int64_t{1} << 53) || *integer < -(std::int64_t{1} << 53))) {
      const ReadResult as_float = read(with_literal(base, site, canonical + ".0"));
      EXPECT_TRUE(!as_float.accepted && as_float.text.find("integer") != std::string::npos)
          << what << ": an integer beyond 2^53 was accepted in a field that takes numbers";
    }
  }
  return accepted;
}

}  // namespace graspctl::test
