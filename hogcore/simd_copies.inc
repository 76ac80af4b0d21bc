// Compiles one kernel file once per SIMD target (the design is in simd_target.h): the
// copies land in LOOKOUT_SIMD_NAMESPACE::(anonymous)::baseline, ::avx2 and ::avx512, the
// vector ones inside a target region of simd_pragmas.h. Each copy sees LOOKOUT_SIMD_LEVEL
// 0 (baseline), 1 (AVX2 + FMA) or 2 (AVX-512 F + BW, with AVX2 under it), from which the
// kernel file picks its paths. Before including this (at file scope, after every header
// and simd_pragmas.h), define
//   LOOKOUT_SIMD_KERNELS    the kernel file, a quoted path: "hogcore/hog_kernels.inc"
//   LOOKOUT_SIMD_NAMESPACE  the namespace of the copies: lookout::hog
// Both are undefined again at the end. Pick a copy's table with PickForActiveTarget
// (simd_target.h). No include guard: included once by each kernel's .cc.

#define LOOKOUT_SIMD_LEVEL 0
namespace LOOKOUT_SIMD_NAMESPACE { namespace { namespace baseline {
#include LOOKOUT_SIMD_KERNELS
}}}  // namespace LOOKOUT_SIMD_NAMESPACE::(anonymous)::baseline
#undef LOOKOUT_SIMD_LEVEL

#if LOOKOUT_SIMD_X86
LOOKOUT_TARGET_AVX2_BEGIN
#define LOOKOUT_SIMD_LEVEL 1
namespace LOOKOUT_SIMD_NAMESPACE { namespace { namespace avx2 {
#include LOOKOUT_SIMD_KERNELS
}}}  // namespace LOOKOUT_SIMD_NAMESPACE::(anonymous)::avx2
#undef LOOKOUT_SIMD_LEVEL
LOOKOUT_TARGET_END

LOOKOUT_TARGET_AVX512_BEGIN
#define LOOKOUT_SIMD_LEVEL 2
namespace LOOKOUT_SIMD_NAMESPACE { namespace { namespace avx512 {
#include LOOKOUT_SIMD_KERNELS
}}}  // namespace LOOKOUT_SIMD_NAMESPACE::(anonymous)::avx512
#undef LOOKOUT_SIMD_LEVEL
LOOKOUT_TARGET_END
#endif

#undef LOOKOUT_SIMD_KERNELS
#undef LOOKOUT_SIMD_NAMESPACE
