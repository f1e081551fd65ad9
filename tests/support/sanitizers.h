#pragma once

namespace stripeslam::testing {

// True in an AddressSanitizer build: accuracy checks on whole runs or
// large data sets skip there (too slow); other tests still run the same
// code under ASan.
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

}  // namespace stripeslam::testing
