#pragma once
//! Text for pictures: a TrueType font loaded through FreeType and strings rasterised into
//! coverage bitmaps, which the drawing layer blends into the picture.

#include <cstdint>
#include <filesystem>
#include <memory>
#include <string_view>
#include <vector>

namespace graspctl::render {

//! Where the fonts of the Debian package fonts-dejavu-core live (fontconfig's known path).
inline constexpr const char* kDejaVuDir = "/usr/share/fonts/truetype/dejavu";

//! The coverage of a rasterised string: one byte per pixel, 0 (none) to 255 (full), rows
//! top-down. The pen starts at x = 0 on the baseline, which lies `ascent` rows below the top.
struct TextBitmap {
  int width = 0;                       //!< [pixels]
  int height = 0;                      //!< [pixels]
  int ascent = 0;                      //!< rows from the top row to the baseline [pixels]
  std::vector<std::uint8_t> coverage;  //!< (height x width)
};

//! A TrueType font face. Not copyable; one per thread (FreeType handles are not thread-safe).
class Font {
 public:
  //! Loads the font file; throws RenderError naming the file when it cannot.
  explicit Font(const std::filesystem::path& file);
  ~Font();
  Font(const Font&) = delete;
  Font& operator=(const Font&) = delete;

  //! DejaVu Sans (bold: DejaVu Sans Bold) from fonts-dejavu-core; throws RenderError saying
  //! which package to install when it is missing.
  static std::filesystem::path default_file(bool bold = false);

  //! Rasterises a UTF-8 string at a pixel size (the em height) [pixels], with kerning.
  //! Characters the font lacks are drawn as its missing-glyph box.
  TextBitmap rasterize(std::string_view utf8, int pixel_size) const;
  //! Advance width of the string at that size [pixels].
  int text_width(std::string_view utf8, int pixel_size) const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace graspctl::render
