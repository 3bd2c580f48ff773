#pragma once
//! The command line of graspctl: parses the arguments, runs one subcommand, returns the exit
//! status. Exit status 0 is success, 1 a failure at run time, 2 bad input (usage, files, values).

#include <iosfwd>

namespace graspctl {

inline constexpr int kExitOk = 0;
inline constexpr int kExitFailure = 1;
inline constexpr int kExitUsage = 2;

//! Runs graspctl with the given arguments; writes normal output to out and errors to err.
int run_cli(int argc, const char* const* argv, std::ostream& out, std::ostream& err);

}  // namespace graspctl
