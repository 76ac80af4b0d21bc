// Target regions for the per-target kernel copies (simd_target.h gives the design).
// LOOKOUT_SIMD_X86 is 1 where the AVX2 and AVX-512 copies are compiled. Include after
// every other header; open a region with LOOKOUT_TARGET_AVX2_BEGIN or
// LOOKOUT_TARGET_AVX512_BEGIN and close it with LOOKOUT_TARGET_END, at file scope.
// GCC: push_options + target; clang (which ignores GCC's pragma): attribute push, which
// gives every function defined in the region the target attribute.
#pragma once

#if defined(__x86_64__) || defined(__i386__)
#define LOOKOUT_SIMD_X86 1
#include <immintrin.h>
#else
#define LOOKOUT_SIMD_X86 0
#endif

#if LOOKOUT_SIMD_X86
#if defined(__clang__)
#define LOOKOUT_TARGET_AVX2_BEGIN \
  _Pragma("clang attribute push(__attribute__((target(\"avx2,fma\"))), apply_to = function)")
// (_Pragma takes one string literal: the long line cannot be split.)
#define LOOKOUT_TARGET_AVX512_BEGIN _Pragma("clang attribute push(__attribute__((target(\"avx2,fma,avx512f,avx512bw\"))), apply_to = function)")
#define LOOKOUT_TARGET_END _Pragma("clang attribute pop")
#else
#define LOOKOUT_TARGET_AVX2_BEGIN _Pragma("GCC push_options") _Pragma("GCC target(\"avx2,fma\")")
#define LOOKOUT_TARGET_AVX512_BEGIN \
  _Pragma("GCC push_options") _Pragma("GCC target(\"avx2,fma,avx512f,avx512bw\")")
#define LOOKOUT_TARGET_END _Pragma("GCC pop_options")
#endif
#endif

// The active target's copy of `name`, a table that simd_copies.inc compiled into the
// baseline, avx2 and avx512 namespaces (used inside the enclosing namespace of the copies).
#if LOOKOUT_SIMD_X86
#define LOOKOUT_PICK_FOR_ACTIVE_TARGET(name) \
  (*::lookout::hog::PickForActiveTarget(&baseline::name, &avx2::name, &avx512::name))
#else
#define LOOKOUT_PICK_FOR_ACTIVE_TARGET(name) (baseline::name)
#endif
