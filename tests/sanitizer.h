// ELLIPSIS_TEST_UNDER_ASAN is defined when the test program is built with AddressSanitizer
// (.ci/sanitize, docs/reliability.md): for the few assertions about the process itself (its
// peak RSS, its wall time) that the sanitizer changes and the program does not.
#pragma once

#if defined(__SANITIZE_ADDRESS__)
#define ELLIPSIS_TEST_UNDER_ASAN 1
#elif defined(__has_feature)
#if __has_feature(address_sanitizer)
#define ELLIPSIS_TEST_UNDER_ASAN 1
#endif
#endif
