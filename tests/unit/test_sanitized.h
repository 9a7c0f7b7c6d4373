/* test_sanitized.h - AMB_TEST_SANITIZED: 1 in the AddressSanitizer build (GCC's
 * __SANITIZE_ADDRESS__ or Clang's address_sanitizer feature), else 0. Tests that are
 * many times slower under the sanitizers use it to run smaller sizes there. */
#ifndef AMB_TEST_SANITIZED_H
#define AMB_TEST_SANITIZED_H

#if defined(__SANITIZE_ADDRESS__)
#define AMB_TEST_SANITIZED 1
#elif defined(__has_feature)
#if __has_feature(address_sanitizer)
#define AMB_TEST_SANITIZED 1
#endif
#endif
#ifndef AMB_TEST_SANITIZED
#define AMB_TEST_SANITIZED 0
#endif

#endif
