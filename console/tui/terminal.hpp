#pragma once
//! The ncurses session of the console: the one owner of initscr/endwin. It sets up wide
//! characters (the locale, ncursesw), colours and the keyboard, and restores the terminal however
//! the program ends: on destruction (normal exit or an exception), on SIGINT, SIGTERM and SIGHUP
//! (they only set a flag that the main loop reads, so the loop ends and the destructor runs), and
//! on a crash (SIGSEGV, SIGBUS, SIGFPE, SIGILL, SIGABRT: the handler leaves curses mode and
//! re-raises the signal, so the process still dies of it and leaves its core). SIGWINCH is left to
//! ncurses, which resizes its screens and reports Key::kResize; the console then redraws from its
//! state.

#include <csignal>
#include <cstdint>

namespace graspctl::tui {

//! One key press, decoded from ncurses.
struct Key {
  enum class Kind : std::uint8_t {
    kNone,  //!< no key within the timeout
    kChar,  //!< a printable character, in ch
    kTab,
    kBackTab,  //!< Shift-Tab
    kEnter,
    kEscape,
    kBackspace,
    kDelete,
    kCtrlU,  //!< delete the line typed
    kCtrlW,  //!< delete the last word typed
    kUp,
    kDown,
    kLeft,
    kRight,
    kPageUp,
    kPageDown,
    kHome,
    kEnd,
    kF1,
    kF3,      //!< search, as in htop: a new filter, like /
    kF4,      //!< filter, as in htop: like /
    kF6,      //!< sort, as in htop: like o where a pane sorts
    kF10,     //!< quit, as in htop: like q
    kF12,     //!< the emergency stop
    kResize,  //!< the terminal changed size
    kOther,   //!< a key the console does not use
  };
  Kind kind = Kind::kNone;
  char32_t ch = 0;  //!< the character, for kChar

  static Key of(Kind kind) { return Key{kind, 0}; }
  static Key character(char32_t c) { return Key{Kind::kChar, c}; }
  bool is(char32_t c) const noexcept { return kind == Kind::kChar && ch == c; }
  bool operator==(const Key&) const = default;
};

//! The colour pairs the console uses; Terminal defines them, Canvas implementations map styles to
//! them. One meaning per colour: green success, red failure, error and alarm, yellow work that
//! runs, cyan the bars of the live view; the map's classes have the PNG maps' colours (green both,
//! red only adaptive, blue only non-adaptive, the paper's legend) and shapes too, so that nothing
//! is told by colour alone.
enum class ColorPair : short {
  kDefault = 0,
  kHeader = 1,       //!< title bar and key names in the key bar
  kKeyLabel,         //!< labels in the key bar
  kSelected,         //!< the cursor line
  kGood,             //!< success, green
  kBad,              //!< failure, red
  kWarn,             //!< work running, yellow
  kInfo,             //!< cyan
  kCellBoth,         //!< map cell where both strategies succeed: green
  kCellAdaptive,     //!< map cell where only the adaptive strategy succeeds: red, as in the PNG
  kCellNonAdaptive,  //!< map cell where only the non-adaptive strategy succeeds: blue
  kCellNone,         //!< map cell where neither succeeds
  kAlert,            //!< dialogs and the emergency stop
};

//! The terminal session. Only one may exist at a time.
class Terminal {
 public:
  //! Sets the locale from the environment, starts curses on the controlling terminal and installs
  //! the signal handlers. Throws ConfigError when standard input or output is not a terminal, when
  //! the terminal type is unknown, or when another Terminal is active.
  Terminal();
  ~Terminal();
  Terminal(const Terminal&) = delete;
  Terminal& operator=(const Terminal&) = delete;

  //! Waits up to timeout_ms for a key [ms]; Kind::kNone when none came (or a signal arrived).
  Key read_key(int timeout_ms) noexcept;
  //! Sends what was drawn on the standard screen to the terminal (only the changes).
  void present() noexcept;
  //! The termination signal received (SIGINT, SIGTERM, SIGHUP), or 0.
  static int pending_signal() noexcept;
  //! True when the terminal can show colours.
  bool has_colors() const noexcept { return colors_; }

 private:
  void install_handlers() noexcept;
  void restore_handlers() noexcept;

  bool colors_ = false;
  struct sigaction old_actions_[8]{};
};

//! Leaves curses mode and restores the terminal modes; async-signal tolerant (used by the crash
//! handlers). Safe to call when curses is not active.
void emergency_restore_terminal() noexcept;

}  // namespace graspctl::tui
