#pragma once
// What a test may do less of in a sanitizer build (-DGUIDESIM_SANITIZE=ON, scripts/test.sh
// stage 2), where a simulated second costs 10 to 20 times more. The Release stage runs every
// test in full; the sanitized stage is there for memory errors and undefined behaviour, which
// a part of the same cases finds as well. Each use says what it leaves to the Release stage.
namespace guidesim::test {

inline constexpr bool kSanitized = GUIDESIM_SANITIZED != 0;

// n in a Release build, n / divisor (at least 1) in a sanitizer build.
inline constexpr int SanitizedShare(int n, int divisor) {
  return kSanitized ? (n / divisor > 0 ? n / divisor : 1) : n;
}

}  // namespace guidesim::test
