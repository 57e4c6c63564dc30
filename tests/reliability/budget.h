// How much work a reliability test does: less under sanitizers and in Debug, more when
// PYROGRAPH_SLOW_TESTS is set.
#pragma once

#include <cstdlib>

namespace pyro::reliability {

inline bool slowTests() { return std::getenv("PYROGRAPH_SLOW_TESTS") != nullptr; }

inline constexpr bool kSanitized =
#if defined(__SANITIZE_ADDRESS__) || defined(__SANITIZE_THREAD__)
    true;
#elif defined(__has_feature)
#if __has_feature(address_sanitizer) || __has_feature(thread_sanitizer)
    true;
#else
    false;
#endif
#else
    false;
#endif

#ifdef NDEBUG
inline constexpr bool kOptimised = true;
#else
inline constexpr bool kOptimised = false;
#endif

// `fast` when sanitized or unoptimised, `normal` otherwise, `slow` with PYROGRAPH_SLOW_TESTS.
inline int budget(int fast, int normal, int slow) {
    if (slowTests()) return slow;
    return (kSanitized || !kOptimised) ? fast : normal;
}

}  // namespace pyro::reliability
