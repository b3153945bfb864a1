#pragma once
// What every fuzz target asserts besides "no crash, no sanitizer report": a bad input ends in
// biped7::Error with one line of text (docs/conventions.md, errors), and a property that fails
// aborts, so that libFuzzer keeps the input that broke it.
#include <cstdio>
#include <cstdlib>
#include <cstring>

#include "biped7/core/error.hpp"

namespace biped7::fuzz {

[[noreturn]] inline void fail(const char* what, const char* detail) {
  std::fprintf(stderr, "fuzz property broken: %s: %s\n", what, detail);
  std::abort();
}

/// An error's text must be one non-empty line.
inline void check_one_line(const biped7::Error& e) {
  const char* text = e.what();
  if (*text == '\0') fail("error text is empty", text);
  if (std::strchr(text, '\n') != nullptr) fail("error text is more than one line", text);
}

}  // namespace biped7::fuzz
