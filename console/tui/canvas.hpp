#pragma once
//! Where panes draw: a grid of character cells with a style each. CursesCanvas draws on the
//! ncurses screen; TextCanvas keeps the cells in memory, so that a pane's drawing can be checked
//! without a terminal. Text is UTF-8; wide characters take the columns wcwidth() gives them (the
//! locale must be a UTF-8 one, which Terminal sets from the environment).

#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include "console/tui/terminal.hpp"

namespace graspctl::tui {

//! How a piece of text looks.
struct Style {
  ColorPair color = ColorPair::kDefault;
  bool bold = false;
  bool reverse = false;
  bool dim = false;
  bool operator==(const Style&) const = default;
};

inline constexpr Style kPlain{};
inline constexpr Style kBold{ColorPair::kDefault, true};
inline constexpr Style kDimmed{ColorPair::kDefault, false, false, true};

//! Converts UTF-8 to wide characters; undecodable bytes become U+FFFD.
std::wstring widen(std::string_view utf8);
//! Wide characters back to UTF-8 (characters the locale cannot encode are dropped).
std::string narrow(const std::wstring& wide);
//! Columns a wide string takes on the terminal.
int display_width(std::wstring_view text) noexcept;
//! Columns a UTF-8 string takes on the terminal.
int display_width(std::string_view utf8);
//! The text cut (or padded with spaces) to exactly width columns; a text cut ends in an ellipsis
//! (…) in its last column, so that nothing is cut without saying so.
std::string fit(std::string_view utf8, int width);
//! The text's words (split at spaces) in lines of at most width columns; a word longer than a line
//! is cut.
std::vector<std::string> wrap_text(std::string_view utf8, int width);

class Canvas {
 public:
  virtual ~Canvas() = default;
  Canvas() = default;
  Canvas(const Canvas&) = delete;
  Canvas& operator=(const Canvas&) = delete;

  virtual int rows() const noexcept = 0;
  virtual int cols() const noexcept = 0;
  //! Writes text at row y, column x, clipped to the canvas; returns the column after it.
  virtual int put(int y, int x, std::string_view utf8, Style style) = 0;
  //! Fills n columns of row y from x with spaces of the style (a bar's background, a selection).
  void fill(int y, int x, int n, Style style);
};

//! The ncurses standard screen.
class CursesCanvas final : public Canvas {
 public:
  int rows() const noexcept override;
  int cols() const noexcept override;
  int put(int y, int x, std::string_view utf8, Style style) override;
};

//! An in-memory grid of cells.
class TextCanvas final : public Canvas {
 public:
  TextCanvas(int rows, int cols);
  int rows() const noexcept override { return rows_; }
  int cols() const noexcept override { return cols_; }
  int put(int y, int x, std::string_view utf8, Style style) override;

  //! Row y as UTF-8 text, trailing spaces removed.
  std::string line(int y) const;
  //! All rows joined by newlines.
  std::string text() const;
  //! Style of the cell at row y, column x.
  Style style_at(int y, int x) const;

 private:
  struct Cell {
    wchar_t ch = L' ';
    Style style;
  };
  // the cell at row y, column x
  std::size_t index(int y, int x) const noexcept {
    return static_cast<std::size_t>(y) * static_cast<std::size_t>(cols_) +
           static_cast<std::size_t>(x);
  }

  int rows_;
  int cols_;
  std::vector<Cell> cells_;
};

}  // namespace graspctl::tui
