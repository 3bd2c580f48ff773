#pragma once
//! Reading an input text file (a campaign, a hand model, an object catalogue) whole, refusing
//! what is not one: a missing file, a folder, a pipe or a device (never opened, so a FIFO cannot
//! block), a file larger than any input graspctl needs.

#include <cstdint>
#include <filesystem>
#include <string>

namespace graspctl {

//! The largest input text file graspctl reads [bytes] (the shipped ones are below 20 KiB).
inline constexpr std::uintmax_t kMaxTextFileBytes = 4U << 20U;

//! A file's text, or why it could not be read.
struct TextFile {
  std::string text;
  std::string error;  //!< empty when text holds the whole file, else a phrase ("is a folder...")
};

//! Reads the regular file at path whole. Allocates at most kMaxTextFileBytes + 1.
TextFile read_text_file(const std::filesystem::path& path);

}  // namespace graspctl
