#include <csignal>
#include <iostream>

#include "console/cli.hpp"

int main(int argc, char** argv) {
  // a write beyond a file-size limit (ulimit -f) fails with EFBIG, which the storage reports as a
  // clear error, instead of killing the process in the middle of a transaction
  std::signal(SIGXFSZ, SIG_IGN);
  return graspctl::run_cli(argc, argv, std::cout, std::cerr);
}
