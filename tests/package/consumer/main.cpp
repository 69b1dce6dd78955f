// Links holdfast::plan from an installed holdfast and uses it.
#include <iostream>

#include "holdfast/model/version.hpp"

int main() {
  std::cout << "holdfast " << holdfast::version() << "\n";
  return holdfast::version().empty() ? 1 : 0;
}
