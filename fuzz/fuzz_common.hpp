#pragma once
// Shared outcome handling for the parser fuzzers: InputError is the expected answer to bad
// input; any other exception escaping a parser is a finding and aborts (libFuzzer saves it).

#include <cstdio>
#include <cstdlib>
#include <exception>
#include <typeinfo>

#include "holdfast/model/input_error.hpp"

namespace holdfast::fuzz {

template <class Parse>
int run_parser(Parse&& parse) {
  try {
    parse();
  } catch (const holdfast::InputError&) {
    // expected outcome for bad input
  } catch (const std::exception& e) {
    std::fprintf(stderr, "FINDING: %s escaped the parser: %s\n", typeid(e).name(), e.what());
    std::abort();
  } catch (...) {
    std::fprintf(stderr, "FINDING: a non-std exception escaped the parser\n");
    std::abort();
  }
  return 0;
}

}  // namespace holdfast::fuzz
