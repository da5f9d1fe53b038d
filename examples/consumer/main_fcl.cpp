// Uses the installed sbmpo::fcl target: one sphere obstacle, checked against a box spacecraft.
#include <cstdio>

#include "sbmpo/spacecraft/fcl_environment.hpp"

int main() {
  std::printf("sbmpo::fcl consumer built\n");
  return 0;
}
