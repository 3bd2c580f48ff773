#pragma once
//! The one interface between the pictures and the OpenGL implementation that draws them: an
//! off-screen colour buffer with a current OpenGL (compatibility profile) context. The OSMesa
//! back end implements it today; an EGL back end could replace it without touching the maps, the
//! plots or the snapshots.

#include <memory>

#include "render/image.hpp"

namespace graspctl::render {

//! An off-screen OpenGL render target of a fixed size. Creating one makes its context current on
//! the calling thread; a thread has at most one at a time, and a target is never shared between
//! threads. Not copyable, not movable: it owns the context and the buffer.
class RenderTarget {
 public:
  virtual ~RenderTarget() = default;
  RenderTarget() = default;
  RenderTarget(const RenderTarget&) = delete;
  RenderTarget& operator=(const RenderTarget&) = delete;

  //! Width of the colour buffer [pixels].
  virtual int width() const noexcept = 0;
  //! Height of the colour buffer [pixels].
  virtual int height() const noexcept = 0;
  //! Finishes every pending OpenGL command and copies the colour buffer, rows top-down.
  virtual Image capture() const = 0;
};

//! Largest width or height of a picture [pixels].
inline constexpr int kMaxImageSide = 8192;
//! Smallest width or height of a picture [pixels].
inline constexpr int kMinImageSide = 16;

//! Creates the off-screen target of width x height pixels (OSMesa, RGBA, 24-bit depth buffer)
//! and makes it current on this thread. Throws RenderError for a size outside
//! [kMinImageSide, kMaxImageSide], when this thread already has a target, or when the context
//! cannot be created.
std::unique_ptr<RenderTarget> make_render_target(int width, int height);

}  // namespace graspctl::render
