// A program outside the ahqp tree, built against the installed package.
#include <ahqp/version.hpp>

#include <cstdio>

int main() {
  std::printf("ahqp %s\n", ahqp::kVersionString);
  return 0;
}
