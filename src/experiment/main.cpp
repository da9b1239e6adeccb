// The `dircon` executable: experiments are compiled into it (see CMakeLists.txt).
#include <iostream>

#include "experiment/cli.h"

int main(int argc, char** argv) {
  return dircon::experiment::runCli(std::vector<std::string>(argv + 1, argv + argc),
                                    dircon::experiment::Registry::global(), std::cout, std::cerr);
}
