#pragma once
// Whether this translation unit is built under AddressSanitizer or ThreadSanitizer, whichever
// compiler builds it: GCC says so with __SANITIZE_ADDRESS__ / __SANITIZE_THREAD__, Clang 14 only
// through __has_feature. A sanitizer owns malloc and reserves terabytes of shadow memory: code
// that counts heap calls or locks memory behaves differently under one.
#if defined(__SANITIZE_ADDRESS__)
#define CONTOURD_ASAN 1
#elif defined(__has_feature)
#if __has_feature(address_sanitizer)
#define CONTOURD_ASAN 1
#endif
#endif
#if defined(__SANITIZE_THREAD__)
#define CONTOURD_TSAN 1
#elif defined(__has_feature)
#if __has_feature(thread_sanitizer)
#define CONTOURD_TSAN 1
#endif
#endif
