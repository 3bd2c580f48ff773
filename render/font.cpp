#include "render/font.hpp"

#include <fmt/format.h>
#include <ft2build.h>
#include FT_FREETYPE_H

#include <algorithm>
#include <system_error>

#include "render/image.hpp"

namespace graspctl::render {
namespace {

// decodes one UTF-8 sequence at text[i], advancing i; invalid bytes become U+FFFD
char32_t next_code_point(std::string_view text, std::size_t& i) {
  const auto byte = [&](std::size_t k) { return static_cast<unsigned char>(text[k]); };
  const unsigned char c = byte(i);
  int extra = 0;
  char32_t cp = 0;
  if (c < 0x80) {
    ++i;
    return c;
  } else if ((c & 0xE0) == 0xC0) {
    extra = 1;
    cp = c & 0x1F;
  } else if ((c & 0xF0) == 0xE0) {
    extra = 2;
    cp = c & 0x0F;
  } else if ((c & 0xF8) == 0xF0) {
    extra = 3;
    cp = c & 0x07;
  } else {
    ++i;
    return 0xFFFD;
  }
  if (i + static_cast<std::size_t>(extra) >= text.size()) {
    i = text.size();
    return 0xFFFD;
  }
  for (int k = 1; k <= extra; ++k) {
    const unsigned char cc = byte(i + static_cast<std::size_t>(k));
    if ((cc & 0xC0) != 0x80) {
      i += static_cast<std::size_t>(k);
      return 0xFFFD;
    }
    cp = (cp << 6) | (cc & 0x3F);
  }
  i += static_cast<std::size_t>(extra) + 1;
  return cp;
}

std::u32string decode(std::string_view text) {
  std::u32string out;
  for (std::size_t i = 0; i < text.size();)
    out.push_back(next_code_point(text, i));
  return out;
}

}  // namespace

struct Font::Impl {
  FT_Library library = nullptr;
  FT_Face face = nullptr;
  ~Impl() {
    if (face) FT_Done_Face(face);
    if (library) FT_Done_FreeType(library);
  }

  void set_size(int pixel_size) const {
    if (pixel_size <= 0 || pixel_size > 1000) {
      throw RenderError(fmt::format("text size {} px: expected 1 to 1000 pixels", pixel_size));
    }
    if (FT_Set_Pixel_Sizes(face, 0, static_cast<FT_UInt>(pixel_size))) {
      throw RenderError(fmt::format("the font cannot be set to {} px", pixel_size));
    }
  }
  FT_Pos kerning(FT_UInt prev, FT_UInt glyph) const {
    if (!prev || !FT_HAS_KERNING(face)) return 0;
    FT_Vector delta{};
    FT_Get_Kerning(face, prev, glyph, FT_KERNING_DEFAULT, &delta);
    return delta.x;
  }
};

Font::Font(const std::filesystem::path& file) : impl_(std::make_unique<Impl>()) {
  if (FT_Init_FreeType(&impl_->library)) throw RenderError("FreeType could not be initialised");
  if (FT_New_Face(impl_->library, file.c_str(), 0, &impl_->face)) {
    throw RenderError(
        fmt::format("cannot load the font file {}: not a readable font", file.string()));
  }
}

Font::~Font() = default;

std::filesystem::path Font::default_file(bool bold) {
  std::filesystem::path file =
      std::filesystem::path(kDejaVuDir) / (bold ? "DejaVuSans-Bold.ttf" : "DejaVuSans.ttf");
  std::error_code ec;
  if (!std::filesystem::is_regular_file(file, ec)) {
    throw RenderError(fmt::format(
        "the font {} is missing: install the Debian package fonts-dejavu-core", file.string()));
  }
  return file;
}

int Font::text_width(std::string_view utf8, int pixel_size) const {
  impl_->set_size(pixel_size);
  FT_Pos pen = 0;  // 26.6 fixed point
  FT_UInt prev = 0;
  for (char32_t cp : decode(utf8)) {
    const FT_UInt glyph = FT_Get_Char_Index(impl_->face, cp);
    pen += impl_->kerning(prev, glyph);
    if (FT_Load_Glyph(impl_->face, glyph, FT_LOAD_DEFAULT)) continue;
    pen += impl_->face->glyph->advance.x;
    prev = glyph;
  }
  return static_cast<int>((pen + 63) >> 6);
}

TextBitmap Font::rasterize(std::string_view utf8, int pixel_size) const {
  impl_->set_size(pixel_size);
  FT_Face face = impl_->face;
  TextBitmap out;
  out.ascent = static_cast<int>((face->size->metrics.ascender + 63) >> 6);
  const int descent = static_cast<int>((-face->size->metrics.descender + 63) >> 6);
  out.height = out.ascent + descent;
  out.width = std::max(1, text_width(utf8, pixel_size) + 2);
  out.coverage.assign(static_cast<std::size_t>(out.width) * static_cast<std::size_t>(out.height),
                      0);
  FT_Pos pen = 0;
  FT_UInt prev = 0;
  for (char32_t cp : decode(utf8)) {
    const FT_UInt glyph = FT_Get_Char_Index(face, cp);
    pen += impl_->kerning(prev, glyph);
    prev = glyph;
    if (FT_Load_Glyph(face, glyph, FT_LOAD_RENDER)) continue;
    const FT_GlyphSlot slot = face->glyph;
    const FT_Bitmap& bm = slot->bitmap;
    const int x0 = static_cast<int>(pen >> 6) + slot->bitmap_left;
    const int y0 = out.ascent - slot->bitmap_top;
    // blend the glyph's coverage in (glyphs may overlap by a pixel)
    for (unsigned int r = 0; r < bm.rows; ++r) {
      const int y = y0 + static_cast<int>(r);
      if (y < 0 || y >= out.height) continue;
      for (unsigned int c = 0; c < bm.width; ++c) {
        const int x = x0 + static_cast<int>(c);
        if (x < 0 || x >= out.width) continue;
        const std::uint8_t v = bm.buffer[static_cast<long>(r) * bm.pitch + c];
        std::uint8_t& dst = out.coverage[static_cast<std::size_t>(y) * out.width + x];
        dst = static_cast<std::uint8_t>(std::min(255, dst + v));
      }
    }
    pen += slot->advance.x;
  }
  return out;
}

}  // namespace graspctl::render
