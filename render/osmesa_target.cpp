// The OSMesa back end of RenderTarget: a software (llvmpipe) OpenGL 4.5 compatibility context
// rendering into a buffer in memory.
#include <GL/gl.h>
#include <GL/osmesa.h>
#include <fmt/format.h>

#include <cstdint>
#include <memory>
#include <vector>

#include "render/render_target.hpp"

namespace graspctl::render {
namespace {

// a thread renders through at most one context at a time; OSMesa's current context is per thread
thread_local bool t_has_target = false;

struct ContextDeleter {
  void operator()(osmesa_context* ctx) const noexcept { OSMesaDestroyContext(ctx); }
};
using ContextPtr = std::unique_ptr<osmesa_context, ContextDeleter>;

class OsMesaTarget final : public RenderTarget {
 public:
  OsMesaTarget(int width, int height) : width_(width), height_(height) {
    if (t_has_target) {
      throw RenderError(
          "this thread already has an off-screen render target; render one picture "
          "at a time per thread");
    }
    // RGBA, 24-bit depth, no stencil, no accumulation buffer, no sharing
    context_.reset(OSMesaCreateContextExt(OSMESA_RGBA, 24, 0, 0, nullptr));
    if (!context_) throw RenderError("OSMesa could not create an off-screen OpenGL context");
    buffer_.assign(static_cast<std::size_t>(width) * static_cast<std::size_t>(height) * 4, 0);
    if (!OSMesaMakeCurrent(context_.get(), buffer_.data(), GL_UNSIGNED_BYTE, width, height)) {
      throw RenderError(
          fmt::format("OSMesa could not bind a {}x{} buffer to its context", width, height));
    }
    GLint max_w = 0;
    GLint max_h = 0;
    OSMesaGetIntegerv(OSMESA_MAX_WIDTH, &max_w);
    OSMesaGetIntegerv(OSMESA_MAX_HEIGHT, &max_h);
    if (width > max_w || height > max_h) {
      OSMesaMakeCurrent(nullptr, nullptr, GL_UNSIGNED_BYTE, 0, 0);
      throw RenderError(fmt::format("image size {}x{} exceeds OSMesa's largest buffer {}x{}", width,
                                    height, max_w, max_h));
    }
    glViewport(0, 0, width, height);
    t_has_target = true;
  }

  ~OsMesaTarget() override {
    glFinish();
    OSMesaMakeCurrent(nullptr, nullptr, GL_UNSIGNED_BYTE, 0, 0);
    t_has_target = false;
  }

  int width() const noexcept override { return width_; }
  int height() const noexcept override { return height_; }

  Image capture() const override {
    glFinish();
    // OSMesa rows are bottom-up (OSMESA_Y_UP is 1 by default)
    return Image::from_bottom_up(width_, height_, buffer_.data());
  }

 private:
  int width_;
  int height_;
  std::vector<std::uint8_t> buffer_;
  ContextPtr context_;
};

}  // namespace

std::unique_ptr<RenderTarget> make_render_target(int width, int height) {
  if (width < kMinImageSide || height < kMinImageSide || width > kMaxImageSide ||
      height > kMaxImageSide) {
    throw RenderError(fmt::format("image size {}x{}: each side must be {} to {} pixels", width,
                                  height, kMinImageSide, kMaxImageSide));
  }
  return std::make_unique<OsMesaTarget>(width, height);
}

}  // namespace graspctl::render
