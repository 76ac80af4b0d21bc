// Whether this test program runs under AddressSanitizer (the sanitizer pass of CI,
// scripts/sanitize.sh): tests whose load (not their expectations) depends on the speed of
// the code scale it, and a resident-memory bound, which ASan's quarantine of freed
// blocks makes meaningless, is not judged there (leaks are LeakSanitizer's then).
// From the compiler's own macros, so that any sanitizer build is recognised.
#pragma once

namespace lookout::testing {

#if defined(__SANITIZE_ADDRESS__)
inline constexpr bool kUnderAddressSanitizer = true;
#elif defined(__has_feature)
#if __has_feature(address_sanitizer)
inline constexpr bool kUnderAddressSanitizer = true;
#else
inline constexpr bool kUnderAddressSanitizer = false;
#endif
#else
inline constexpr bool kUnderAddressSanitizer = false;
#endif

}  // namespace lookout::testing
