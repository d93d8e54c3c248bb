// Whether this test binary runs under AddressSanitizer (the debug preset of CMakePresets.json,
// which scripts/test.sh runs in CI). Under ASan everything takes a few times longer and more
// stack, and it reserves terabytes of address space: timed tests and address-space caps skip
// themselves there (the release build runs them), and stack bounds grow with the frames.
#pragma once

namespace acumen_test {

#if defined(__SANITIZE_ADDRESS__)
inline constexpr bool kSanitized = true;
#elif defined(__has_feature)
#if __has_feature(address_sanitizer)
inline constexpr bool kSanitized = true;
#else
inline constexpr bool kSanitized = false;
#endif
#else
inline constexpr bool kSanitized = false;
#endif

}  // namespace acumen_test

// First statement of a test whose assertion is a wall-clock bound.
#define ACUMEN_SKIP_TIMED_UNDER_SANITIZERS()                                                  \
  if (acumen_test::kSanitized)                                                                \
  GTEST_SKIP() << "a timed test: not run under AddressSanitizer (debug preset); the release " \
                  "build runs it"
