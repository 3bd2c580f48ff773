#pragma once
//! RGBA images and their PNG files. Rows are stored top-down (row 0 is the top of the picture),
//! the way PNG stores them; a renderer whose rows come out bottom-up flips them on capture.

#include <cstdint>
#include <filesystem>
#include <vector>

#include "controller/errors.hpp"

namespace graspctl::render {

//! A picture could not be rendered, encoded, written or read; the message names the file or the
//! value and what was expected.
class RenderError : public Error {
 public:
  using Error::Error;
};

//! One pixel, 8 bits per channel, not premultiplied.
struct Rgba8 {
  std::uint8_t r = 0;
  std::uint8_t g = 0;
  std::uint8_t b = 0;
  std::uint8_t a = 0;
  friend bool operator==(const Rgba8&, const Rgba8&) = default;
};

//! An RGBA image of width x height pixels, rows top-down, 4 bytes per pixel.
class Image {
 public:
  Image() = default;
  //! A transparent black image; throws RenderError for a size that is not positive.
  Image(int width, int height);
  //! Copies a buffer whose rows are bottom-up (as OpenGL and OSMesa deliver them), flipping it.
  static Image from_bottom_up(int width, int height, const std::uint8_t* rgba);

  int width() const noexcept { return width_; }
  int height() const noexcept { return height_; }
  //! The pixel in column x, row y (row 0 at the top).
  Rgba8 pixel(int x, int y) const;
  void set_pixel(int x, int y, Rgba8 value);
  //! All pixels, rows top-down (height x width x 4 bytes).
  const std::vector<std::uint8_t>& bytes() const noexcept { return bytes_; }

 private:
  int width_ = 0;
  int height_ = 0;
  std::vector<std::uint8_t> bytes_;
};

//! Encodes an image as PNG bytes through libpng. The encoding holds no time or other varying
//! chunk, so that the same image always gives the same bytes.
std::vector<std::uint8_t> encode_png(const Image& image);

//! Writes an image as a PNG file (write_output_file: a regular file or a new one named *.png,
//! whole or not at all). Throws ConfigError for a path that may not take it and Error naming the
//! path when the write fails.
void write_png(const Image& image, const std::filesystem::path& path);

//! Reads a PNG file into an RGBA image; throws RenderError naming the file when it cannot.
Image read_png(const std::filesystem::path& path);

}  // namespace graspctl::render
