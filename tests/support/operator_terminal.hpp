#pragma once
// An operator at a terminal, for integration tests of interactive commands: the program runs with
// a pseudo-terminal on its stdin, and the test types into it step by step, each step once the
// program's stderr shows the step's prompt (as a person answers what is asked, and only then).

#include <string>
#include <vector>

#include "tests/support/process.hpp"

namespace graspctl::test {

// The steps are TerminalStep (tests/support/process.hpp): once stderr shows wait_for, type text.

// Runs the graspctl binary under test with the arguments, its stdin a terminal typed into by
// steps (steps whose prompt never comes are not typed), stdout and stderr pipes.
ProcessResult run_graspctl_with_operator(const std::vector<std::string>& args,
                                         const std::vector<TerminalStep>& steps);

}  // namespace graspctl::test
