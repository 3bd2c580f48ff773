#include "cluster/wire.hpp"

#include <fmt/format.h>

#include <bit>
#include <limits>

namespace graspctl::cluster {

void WireWriter::unsigned_le(std::uint64_t v, int n) {
  for (int i = 0; i < n; ++i)
    bytes_.push_back(static_cast<std::byte>((v >> (8 * i)) & 0xFFU));
}

void WireWriter::f64(double v) {
  static_assert(std::numeric_limits<double>::is_iec559, "doubles travel as IEEE-754 binary64");
  u64(std::bit_cast<std::uint64_t>(v));
}

void WireWriter::text(std::string_view v, std::string_view field) {
  if (v.size() > kMaxTextBytes)
    throw MessageError(fmt::format("message field {}: {} bytes of text, more than the {} allowed",
                                   field, v.size(), kMaxTextBytes));
  u32(static_cast<std::uint32_t>(v.size()));
  for (char c : v)
    bytes_.push_back(static_cast<std::byte>(c));
}

void WireReader::need(std::size_t n, std::string_view field) const {
  if (n > left())
    throw MessageError(
        fmt::format("message too short: field {} at byte {} needs {} byte{}, {} left (of {})",
                    field, at_, n, n == 1 ? "" : "s", left(), bytes_.size()));
}

std::uint64_t WireReader::unsigned_le(int n, std::string_view field) {
  need(static_cast<std::size_t>(n), field);
  std::uint64_t v = 0;
  for (int i = 0; i < n; ++i)
    v |= static_cast<std::uint64_t>(bytes_[at_ + static_cast<std::size_t>(i)]) << (8 * i);
  at_ += static_cast<std::size_t>(n);
  return v;
}

double WireReader::f64(std::string_view field) {
  return std::bit_cast<double>(u64(field));
}

std::string WireReader::text(std::string_view field) {
  const std::uint32_t n = u32(field);
  if (n > kMaxTextBytes)
    throw MessageError(fmt::format("message field {}: a text of {} bytes, more than the {} allowed",
                                   field, n, kMaxTextBytes));
  need(n, field);
  std::string out(reinterpret_cast<const char*>(bytes_.data() + at_), n);
  at_ += n;
  return out;
}

bool WireReader::flag(std::string_view field) {
  const std::size_t at = at_;
  const std::uint8_t v = u8(field);
  if (v > 1)
    throw MessageError(
        fmt::format("message field {} at byte {}: expected 0 or 1, found {}", field, at, v));
  return v == 1;
}

void WireReader::expect_end(std::string_view what) const {
  if (left() != 0)
    throw MessageError(fmt::format("{} message: {} byte{} left after its last field (of {})", what,
                                   left(), left() == 1 ? "" : "s", bytes_.size()));
}

}  // namespace graspctl::cluster
