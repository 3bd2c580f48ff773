#include "render/image.hpp"

#include <fmt/format.h>
#include <png.h>

#include <string_view>

#include "controller/output_file.hpp"

namespace graspctl::render {
namespace {

// owns a png_image's internal state (freed on every path, also when a call fails)
class PngImage {
 public:
  PngImage() : image_{} { image_.version = PNG_IMAGE_VERSION; }
  ~PngImage() { png_image_free(&image_); }
  PngImage(const PngImage&) = delete;
  PngImage& operator=(const PngImage&) = delete;
  png_image* get() noexcept { return &image_; }
  png_image* operator->() noexcept { return &image_; }

 private:
  png_image image_;
};

}  // namespace

Image::Image(int width, int height) : width_(width), height_(height) {
  if (width <= 0 || height <= 0) {
    throw RenderError(
        fmt::format("image size {}x{}: width and height must be positive", width, height));
  }
  bytes_.assign(static_cast<std::size_t>(width) * static_cast<std::size_t>(height) * 4, 0);
}

Image Image::from_bottom_up(int width, int height, const std::uint8_t* rgba) {
  Image image(width, height);
  const std::size_t row = static_cast<std::size_t>(width) * 4;
  for (int y = 0; y < height; ++y) {
    const std::uint8_t* src = rgba + static_cast<std::size_t>(height - 1 - y) * row;
    std::memcpy(image.bytes_.data() + static_cast<std::size_t>(y) * row, src, row);
  }
  return image;
}

Rgba8 Image::pixel(int x, int y) const {
  if (x < 0 || y < 0 || x >= width_ || y >= height_) {
    throw RenderError(
        fmt::format("pixel ({}, {}) is outside the {}x{} image", x, y, width_, height_));
  }
  const std::size_t i = (static_cast<std::size_t>(y) * width_ + x) * 4;
  return {bytes_[i], bytes_[i + 1], bytes_[i + 2], bytes_[i + 3]};
}

void Image::set_pixel(int x, int y, Rgba8 value) {
  if (x < 0 || y < 0 || x >= width_ || y >= height_) {
    throw RenderError(
        fmt::format("pixel ({}, {}) is outside the {}x{} image", x, y, width_, height_));
  }
  const std::size_t i = (static_cast<std::size_t>(y) * width_ + x) * 4;
  bytes_[i] = value.r;
  bytes_[i + 1] = value.g;
  bytes_[i + 2] = value.b;
  bytes_[i + 3] = value.a;
}

std::vector<std::uint8_t> encode_png(const Image& image) {
  if (image.width() <= 0 || image.height() <= 0) throw RenderError("cannot encode an empty image");
  PngImage png;
  png->width = static_cast<png_uint_32>(image.width());
  png->height = static_cast<png_uint_32>(image.height());
  png->format = PNG_FORMAT_RGBA;
  // first ask for the size, then encode into a buffer of that size
  png_alloc_size_t size = 0;
  if (!png_image_write_to_memory(png.get(), nullptr, &size, 0, image.bytes().data(), 0, nullptr)) {
    throw RenderError(fmt::format("PNG encoding failed: {}", png->message));
  }
  std::vector<std::uint8_t> out(size);
  if (!png_image_write_to_memory(png.get(), out.data(), &size, 0, image.bytes().data(), 0,
                                 nullptr)) {
    throw RenderError(fmt::format("PNG encoding failed: {}", png->message));
  }
  out.resize(size);
  return out;
}

void write_png(const Image& image, const std::filesystem::path& path) {
  const std::vector<std::uint8_t> bytes = encode_png(image);
  write_output_file(path,
                    std::string_view(reinterpret_cast<const char*>(bytes.data()), bytes.size()),
                    OutputFormat::kPng);
}

Image read_png(const std::filesystem::path& path) {
  PngImage png;
  if (!png_image_begin_read_from_file(png.get(), path.c_str())) {
    throw RenderError(fmt::format("cannot read the PNG file {}: {}", path.string(), png->message));
  }
  png->format = PNG_FORMAT_RGBA;
  Image image(static_cast<int>(png->width), static_cast<int>(png->height));
  std::vector<std::uint8_t> buffer(PNG_IMAGE_SIZE(*png.get()));
  if (!png_image_finish_read(png.get(), nullptr, buffer.data(), 0, nullptr)) {
    throw RenderError(fmt::format("cannot read the PNG file {}: {}", path.string(), png->message));
  }
  for (int y = 0; y < image.height(); ++y) {
    for (int x = 0; x < image.width(); ++x) {
      const std::size_t i = (static_cast<std::size_t>(y) * image.width() + x) * 4;
      image.set_pixel(x, y, {buffer[i], buffer[i + 1], buffer[i + 2], buffer[i + 3]});
    }
  }
  return image;
}

}  // namespace graspctl::render
