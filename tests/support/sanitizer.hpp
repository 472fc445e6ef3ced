#pragma once
// RESECTION_TEST_ASAN is defined when the tests are built with AddressSanitizer (the asan
// preset): the counting operator new of test_no_malloc.cpp stays out of those builds, and the
// seeded property tests run a twentieth of their scenes there (kSceneShare), the seeded status
// tests whose swapped data make the closed-form start run all its triples a quarter
// (kSeedShare): the whole sets run in the release build of the same CI.

#if defined(__has_feature)
#if __has_feature(address_sanitizer)
#define RESECTION_TEST_ASAN 1
#endif
#endif
#if defined(__SANITIZE_ADDRESS__)
#define RESECTION_TEST_ASAN 1
#endif

namespace testdata {
#ifdef RESECTION_TEST_ASAN
inline constexpr int kSceneShare = 20;  // the property tests of thousands of scenes
inline constexpr int kSeedShare = 4;    // the seeded loops of RANSAC-heavy status tests
#else
inline constexpr int kSceneShare = 1;
inline constexpr int kSeedShare = 1;
#endif
}  // namespace testdata
