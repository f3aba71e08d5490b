#pragma once
// The x86 SIMD intrinsics for the kernels chosen at run time (target attributes, so the rest of
// the build stays baseline x86-64). HANDSEG_X86_SIMD is defined where they are available.

#if defined(__x86_64__) && (defined(__GNUC__) || defined(__clang__))
#define HANDSEG_X86_SIMD 1
// GCC 12's AVX-512 headers start some intrinsics from an undefined register and warn about it
// (GCC bug 105593, fixed in 13); the warning is about the header, not this code.
#if defined(__clang__)
#include <immintrin.h>
#else
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
#include <immintrin.h>
#pragma GCC diagnostic pop
#endif
#endif
