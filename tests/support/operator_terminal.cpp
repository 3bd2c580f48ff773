#include "tests/support/operator_terminal.hpp"

namespace graspctl::test {

ProcessResult run_graspctl_with_operator(const std::vector<std::string>& args,
                                         const std::vector<TerminalStep>& steps) {
  std::vector<std::string> argv{GRASPCTL_BINARY};
  argv.insert(argv.end(), args.begin(), args.end());
  return run_process_with_operator(argv, steps);
}

}  // namespace graspctl::test
