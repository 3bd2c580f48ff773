#pragma once
// Reading a fuzzer's input as a stream of bytes: past its end, every byte reads as zero, so that
// a target never reads beyond what it was given.

#include <cstddef>
#include <cstdint>
#include <string_view>

namespace graspctl::fuzz {

class Input {
 public:
  Input(const std::uint8_t* data, std::size_t size) noexcept : data_(data), size_(size) {}
  //! The next byte, or 0 past the end.
  std::uint8_t byte() noexcept { return at_ < size_ ? data_[at_++] : 0; }
  bool empty() const noexcept { return at_ >= size_; }
  //! What is left, as text, taking it all.
  std::string_view rest() noexcept {
    const std::string_view text(reinterpret_cast<const char*>(data_) + at_, size_ - at_);
    at_ = size_;
    return text;
  }

 private:
  const std::uint8_t* data_;
  std::size_t size_;
  std::size_t at_ = 0;
};

}  // namespace graspctl::fuzz
