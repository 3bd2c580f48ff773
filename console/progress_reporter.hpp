#pragma once
//! The progress of `graspctl campaign run` on stderr: a bar with the rate and the time left on a
//! terminal, plain lines (every 5% or 10 s) otherwise.

#include <ostream>
#include <string>

#include "trials/runner.hpp"

namespace graspctl {

//! "m:ss", or "h:mm:ss" from an hour on; "?" for a time not known.
std::string duration_text(double seconds);

//! A bar with the rate and the time left on a terminal; plain lines (every 5% or 10 s) otherwise.
class ProgressReporter {
 public:
  ProgressReporter(std::ostream& err, bool terminal) : err_(err), terminal_(terminal) {}

  //! After every stored trial; detail (when not empty) ends the bar or the line.
  void update(const RunProgress& p, const std::string& detail = {});
  //! A line of its own between the updates.
  void note(const std::string& line);
  //! Ends the bar's line, if one is drawn.
  void finish();

 private:
  std::ostream& err_;
  bool terminal_;
  bool drawn_ = false;
  int last_step_ = -1;
  double last_time_ = 0.0;
};

}  // namespace graspctl
