// Invariant checks in the style of Box2D's B2_ASSERT / B2_VALIDATE.
//   MMRL_ASSERT(cond): always on; a broken invariant of our own code (not of user input) aborts
//     with file and line. Cheap checks only.
//   MMRL_VALIDATE(cond): costly checks (rows sum to 1, V finite, cells in range), compiled in when
//     MMRL_VALIDATION is defined (CMake option MMRL_VALIDATE: on in the debug and sanitizer
//     presets, which is how the test suite runs them in CI), and free otherwise.
#pragma once

#include <cstdio>
#include <cstdlib>

namespace mmrl {

/// Prints the failed invariant with its place and aborts.
[[noreturn]] inline void AssertFailed(const char* what, const char* file, int line) {
  std::fprintf(stderr, "%s:%d: invariant violated: %s\n", file, line, what);
  std::abort();
}

}  // namespace mmrl

#define MMRL_ASSERT(cond) ((cond) ? (void)0 : ::mmrl::AssertFailed(#cond, __FILE__, __LINE__))

#ifdef MMRL_VALIDATION
#define MMRL_VALIDATE(cond) MMRL_ASSERT(cond)
inline constexpr bool kMmrlValidation = true;
#else
#define MMRL_VALIDATE(cond) ((void)0)
inline constexpr bool kMmrlValidation = false;
#endif
