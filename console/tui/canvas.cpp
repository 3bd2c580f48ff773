#include "console/tui/canvas.hpp"

#include <curses.h>

#include <algorithm>
#include <climits>
#include <cwchar>

namespace graspctl::tui {

std::wstring widen(std::string_view utf8) {
  std::wstring out;
  out.reserve(utf8.size());
  std::mbstate_t state{};
  std::size_t i = 0;
  while (i < utf8.size()) {
    wchar_t wc = 0;
    const std::size_t n = std::mbrtowc(&wc, utf8.data() + i, utf8.size() - i, &state);
    if (n == static_cast<std::size_t>(-1) || n == static_cast<std::size_t>(-2)) {
      out.push_back(L'\uFFFD');
      state = std::mbstate_t{};
      ++i;
      continue;
    }
    out.push_back(wc);
    i += n == 0 ? 1 : n;
  }
  return out;
}

int display_width(std::wstring_view text) noexcept {
  int width = 0;
  for (wchar_t c : text) {
    const int w = wcwidth(c);
    width += w < 0 ? 1 : w;
  }
  return width;
}

int display_width(std::string_view utf8) {
  return display_width(widen(utf8));
}

std::string fit(std::string_view utf8, int width) {
  const std::wstring wide = widen(utf8);
  // a text that does not fit is never cut without saying so: its last column becomes an ellipsis
  const bool cut = display_width(wide) > width && width > 1;
  const int room = cut ? width - 1 : width;
  std::string out;
  int used = 0;
  std::mbstate_t state{};
  char buf[MB_LEN_MAX];
  for (wchar_t c : wide) {
    const int w = wcwidth(c) < 0 ? 1 : wcwidth(c);
    if (used + w > room) break;
    const std::size_t n = std::wcrtomb(buf, c, &state);
    if (n == static_cast<std::size_t>(-1)) continue;
    out.append(buf, n);
    used += w;
  }
  if (cut) {
    out += "\u2026";
    ++used;
  }
  out.append(static_cast<std::size_t>(width > used ? width - used : 0), ' ');
  return out;
}

std::vector<std::string> wrap_text(std::string_view utf8, int width) {
  std::vector<std::string> lines;
  std::string line;
  std::size_t pos = 0;
  while (pos < utf8.size()) {
    const std::size_t end = std::min(utf8.find(' ', pos), utf8.size());
    const std::string word(utf8.substr(pos, end - pos));
    pos = end + 1;
    if (word.empty()) continue;
    if (!line.empty() && display_width(line) + 1 + display_width(word) > width) {
      lines.push_back(line);
      line.clear();
    }
    line += (line.empty() ? "" : " ") + word;
    if (display_width(line) > width) line = fit(line, width);
  }
  if (!line.empty()) lines.push_back(line);
  return lines;
}

void Canvas::fill(int y, int x, int n, Style style) {
  if (n > 0) put(y, x, std::string(static_cast<std::size_t>(n), ' '), style);
}

int CursesCanvas::rows() const noexcept {
  return LINES;
}
int CursesCanvas::cols() const noexcept {
  return COLS;
}

int CursesCanvas::put(int y, int x, std::string_view utf8, Style style) {
  if (y < 0 || y >= LINES || x >= COLS) return x;
  const std::wstring wide = widen(utf8);
  // clip on the left and the right by display columns
  std::wstring shown;
  int col = x;
  for (wchar_t c : wide) {
    const int w = wcwidth(c) < 0 ? 1 : wcwidth(c);
    if (col + w > COLS) break;
    if (col >= 0) shown.push_back(c);
    col += w;
  }
  if (x < 0) x = 0;
  attr_t attrs = A_NORMAL;
  if (style.bold) attrs |= A_BOLD;
  if (style.reverse) attrs |= A_REVERSE;
  if (style.dim) attrs |= A_DIM;
  attr_set(attrs, static_cast<short>(style.color), nullptr);
  // the bottom-right cell makes addnwstr report ERR (the cursor cannot advance); the text is
  // drawn all the same
  mvaddnwstr(y, x, shown.c_str(), static_cast<int>(shown.size()));
  attr_set(A_NORMAL, 0, nullptr);
  return col;
}

TextCanvas::TextCanvas(int rows, int cols)
    : rows_(rows), cols_(cols), cells_(static_cast<std::size_t>(rows * cols)) {}

int TextCanvas::put(int y, int x, std::string_view utf8, Style style) {
  if (y < 0 || y >= rows_) return x;
  int col = x;
  for (wchar_t c : widen(utf8)) {
    const int w = wcwidth(c) < 0 ? 1 : wcwidth(c);
    if (col + w > cols_) break;
    if (col >= 0) {
      cells_[index(y, col)] = Cell{c, style};
      // the second column of a double-width character
      for (int k = 1; k < w; ++k)
        cells_[index(y, col + k)] = {L'\0', style};
    }
    col += w;
  }
  return col;
}

std::string TextCanvas::line(int y) const {
  std::wstring wide;
  for (int x = 0; x < cols_; ++x) {
    const wchar_t c = cells_[index(y, x)].ch;
    if (c != L'\0') wide.push_back(c);
  }
  while (!wide.empty() && wide.back() == L' ')
    wide.pop_back();
  return narrow(wide);
}

std::string narrow(const std::wstring& wide) {
  std::string out;
  std::mbstate_t state{};
  char buf[MB_LEN_MAX];
  for (wchar_t c : wide) {
    const std::size_t n = std::wcrtomb(buf, c, &state);
    if (n != static_cast<std::size_t>(-1)) out.append(buf, n);
  }
  return out;
}

std::string TextCanvas::text() const {
  std::string out;
  for (int y = 0; y < rows_; ++y)
    out += line(y) + "\n";
  return out;
}

Style TextCanvas::style_at(int y, int x) const {
  return cells_[index(y, x)].style;
}

}  // namespace graspctl::tui
