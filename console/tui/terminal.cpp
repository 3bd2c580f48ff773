#include "console/tui/terminal.hpp"

#include <curses.h>
#include <unistd.h>

#include <atomic>
#include <clocale>

#include "controller/errors.hpp"

namespace graspctl::tui {
namespace {

// the signals that end the console cleanly, and those that are crashes
constexpr int kStopSignals[] = {SIGINT, SIGTERM, SIGHUP};
constexpr int kCrashSignals[] = {SIGSEGV, SIGBUS, SIGFPE, SIGILL, SIGABRT};
constexpr int kHandled = 8;
static_assert(std::size(kStopSignals) + std::size(kCrashSignals) == kHandled);

volatile std::sig_atomic_t g_pending_signal = 0;
std::atomic<bool> g_active{false};
std::atomic<bool> g_curses_on{false};

void on_stop_signal(int sig) {
  g_pending_signal = sig;
}

void on_crash_signal(int sig) {
  emergency_restore_terminal();
  // SA_RESETHAND put the default action back: dying of the same signal keeps the exit status and
  // the core dump a crash should have
  std::signal(sig, SIG_DFL);
  std::raise(sig);
}

int signal_at(int i) {
  return i < static_cast<int>(std::size(kStopSignals))
             ? kStopSignals[i]
             : kCrashSignals[i - static_cast<int>(std::size(kStopSignals))];
}

}  // namespace

void emergency_restore_terminal() noexcept {
  if (g_curses_on.exchange(false)) endwin();
}

Terminal::Terminal() {
  if (g_active.exchange(true)) throw ConfigError("the console is already running in this process");
  if (isatty(STDIN_FILENO) == 0 || isatty(STDOUT_FILENO) == 0) {
    g_active = false;
    throw ConfigError(
        "graspctl console needs a terminal: standard input and output must be a tty (use "
        "'graspctl campaign' and 'graspctl query' in scripts)");
  }
  std::setlocale(LC_ALL, "");
  g_pending_signal = 0;
  // ours before curses starts, so that ncurses keeps its hands off SIGINT and SIGTERM
  install_handlers();
  // newterm instead of initscr: initscr exits the process on an unknown terminal type
  if (newterm(nullptr, stdout, stdin) == nullptr) {
    restore_handlers();
    g_active = false;
    const char* term = std::getenv("TERM");
    throw ConfigError(std::string("cannot start the console on terminal type '") +
                      (term != nullptr ? term : "") + "': set TERM to a known type (e.g. xterm)");
  }
  g_curses_on = true;
  cbreak();  // not raw: Ctrl-C still raises SIGINT, which the loop turns into a clean exit
  noecho();
  nonl();
  keypad(stdscr, TRUE);
  set_escdelay(25);
  curs_set(0);
  if (::has_colors()) {
    start_color();
    use_default_colors();
    colors_ = true;
    const auto pair = [](ColorPair p, short fg, short bg) {
      init_pair(static_cast<short>(p), fg, bg);
    };
    pair(ColorPair::kHeader, COLOR_BLACK, COLOR_CYAN);
    pair(ColorPair::kKeyLabel, COLOR_BLACK, COLOR_CYAN);
    pair(ColorPair::kSelected, COLOR_BLACK, COLOR_CYAN);
    pair(ColorPair::kGood, COLOR_GREEN, -1);
    pair(ColorPair::kBad, COLOR_RED, -1);
    pair(ColorPair::kWarn, COLOR_YELLOW, -1);
    pair(ColorPair::kInfo, COLOR_CYAN, -1);
    pair(ColorPair::kCellBoth, COLOR_GREEN, -1);
    pair(ColorPair::kCellAdaptive, COLOR_RED, -1);
    pair(ColorPair::kCellNonAdaptive, COLOR_BLUE, -1);
    pair(ColorPair::kCellNone, COLOR_WHITE, -1);
    pair(ColorPair::kAlert, COLOR_WHITE, COLOR_RED);
  }
}

Terminal::~Terminal() {
  emergency_restore_terminal();
  if (SCREEN* screen = set_term(nullptr); screen != nullptr) delscreen(screen);
  restore_handlers();
  g_active = false;
}

void Terminal::install_handlers() noexcept {
  for (int i = 0; i < kHandled; ++i) {
    struct sigaction sa {};
    sigemptyset(&sa.sa_mask);
    if (i < static_cast<int>(std::size(kStopSignals))) {
      sa.sa_handler = on_stop_signal;
      sa.sa_flags = 0;  // no SA_RESTART: a blocked read returns and the loop sees the flag
    } else {
      sa.sa_handler = on_crash_signal;
      sa.sa_flags = SA_RESETHAND | SA_NODEFER;
    }
    sigaction(signal_at(i), &sa, &old_actions_[i]);
  }
}

void Terminal::restore_handlers() noexcept {
  for (int i = 0; i < kHandled; ++i)
    sigaction(signal_at(i), &old_actions_[i], nullptr);
}

void Terminal::present() noexcept {
  refresh();
}

int Terminal::pending_signal() noexcept {
  return g_pending_signal;
}

Key Terminal::read_key(int timeout_ms) noexcept {
  using K = Key::Kind;
  timeout(timeout_ms);
  wint_t ch = 0;
  const int rc = get_wch(&ch);
  if (rc == ERR) return Key::of(K::kNone);
  if (rc == KEY_CODE_YES) {
    switch (ch) {
      case KEY_UP:
        return Key::of(K::kUp);
      case KEY_DOWN:
        return Key::of(K::kDown);
      case KEY_LEFT:
        return Key::of(K::kLeft);
      case KEY_RIGHT:
        return Key::of(K::kRight);
      case KEY_PPAGE:
        return Key::of(K::kPageUp);
      case KEY_NPAGE:
        return Key::of(K::kPageDown);
      case KEY_HOME:
        return Key::of(K::kHome);
      case KEY_END:
        return Key::of(K::kEnd);
      case KEY_BTAB:
        return Key::of(K::kBackTab);
      case KEY_ENTER:
        return Key::of(K::kEnter);
      case KEY_BACKSPACE:
        return Key::of(K::kBackspace);
      case KEY_DC:
        return Key::of(K::kDelete);
      case KEY_F(1):
        return Key::of(K::kF1);
      case KEY_F(3):
        return Key::of(K::kF3);
      case KEY_F(4):
        return Key::of(K::kF4);
      case KEY_F(6):
        return Key::of(K::kF6);
      case KEY_F(10):
        return Key::of(K::kF10);
      case KEY_F(12):
        return Key::of(K::kF12);
      case KEY_RESIZE:
        return Key::of(K::kResize);
      default:
        return Key::of(K::kOther);
    }
  }
  switch (ch) {
    case L'\t':
      return Key::of(K::kTab);
    case L'\n':
    case L'\r':
      return Key::of(K::kEnter);
    case 27:
      return Key::of(K::kEscape);
    case 127:
    case 8:
      return Key::of(K::kBackspace);
    case 21:
      return Key::of(K::kCtrlU);
    case 23:
      return Key::of(K::kCtrlW);
    default:
      break;
  }
  if (ch < 32) return Key::of(K::kOther);
  return Key::character(static_cast<char32_t>(ch));
}

}  // namespace graspctl::tui
