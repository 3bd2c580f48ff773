#pragma once
//! The primitives of the cluster's messages (docs/cluster.md, "Message layout"): whole numbers in
//! little-endian two's complement, doubles as their IEEE-754 binary64 bit pattern (NaN and -0
//! travel exactly), text as a 32-bit length and its bytes. Written field by field, never as a
//! struct's memory, so that the layout is the same on every machine and compiler.

#include <cstddef>
#include <cstdint>
#include <span>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "controller/errors.hpp"

namespace graspctl::cluster {

//! A message that cannot be read: too short, of another layout, or with a field out of range.
//! The message names the field and what was expected.
class MessageError : public Error {
 public:
  using Error::Error;
};

//! Longest text field a message may carry [bytes].
inline constexpr std::uint32_t kMaxTextBytes = 1U << 20;

//! Appends fields to a byte buffer.
class WireWriter {
 public:
  void u8(std::uint8_t v) { bytes_.push_back(static_cast<std::byte>(v)); }
  void u16(std::uint16_t v) { unsigned_le(v, 2); }
  void u32(std::uint32_t v) { unsigned_le(v, 4); }
  void u64(std::uint64_t v) { unsigned_le(v, 8); }
  void i32(std::int32_t v) { u32(static_cast<std::uint32_t>(v)); }
  void i64(std::int64_t v) { u64(static_cast<std::uint64_t>(v)); }
  void f64(double v);
  //! Throws MessageError for text longer than kMaxTextBytes.
  void text(std::string_view v, std::string_view field);
  const std::vector<std::byte>& bytes() const noexcept { return bytes_; }
  std::vector<std::byte> take() noexcept { return std::move(bytes_); }

 private:
  void unsigned_le(std::uint64_t v, int n);
  std::vector<std::byte> bytes_;
};

//! Reads fields from a byte buffer in order; every read names its field, and one that would run
//! past the end throws MessageError saying where.
class WireReader {
 public:
  explicit WireReader(std::span<const std::byte> bytes) : bytes_(bytes) {}
  std::uint8_t u8(std::string_view field) {
    return static_cast<std::uint8_t>(unsigned_le(1, field));
  }
  std::uint16_t u16(std::string_view field) {
    return static_cast<std::uint16_t>(unsigned_le(2, field));
  }
  std::uint32_t u32(std::string_view field) {
    return static_cast<std::uint32_t>(unsigned_le(4, field));
  }
  std::uint64_t u64(std::string_view field) { return unsigned_le(8, field); }
  std::int32_t i32(std::string_view field) { return static_cast<std::int32_t>(u32(field)); }
  std::int64_t i64(std::string_view field) { return static_cast<std::int64_t>(u64(field)); }
  double f64(std::string_view field);
  std::string text(std::string_view field);
  //! 0 or 1; anything else is refused.
  bool flag(std::string_view field);
  std::size_t offset() const noexcept { return at_; }
  std::size_t left() const noexcept { return bytes_.size() - at_; }
  //! Throws MessageError when bytes are left after the last field.
  void expect_end(std::string_view what) const;

 private:
  void need(std::size_t n, std::string_view field) const;
  std::uint64_t unsigned_le(int n, std::string_view field);
  std::span<const std::byte> bytes_;
  std::size_t at_ = 0;
};

}  // namespace graspctl::cluster
