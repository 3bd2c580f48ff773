#include <iostream>

#include "console/cli.hpp"

int main(int argc, char** argv) { return graspctl::run_cli(argc, argv, std::cout, std::cerr); }
