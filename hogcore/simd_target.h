// SimdTarget: which instruction set the hot kernels run with (HOG, the fused resize, the
// cascade's batch evaluation), chosen at run time so that one portable binary (the
// baseline x86-64, SSE2, or arm64) is fast on every CPU.
//
// Design: each kernel file (hog_extractor.cc, linear_resize.cc, cascade_evaluator.cc)
// includes its kernel text (*.inc) once per target, inside a per-target namespace and a
// `#pragma GCC target` region (simd_pragmas.h), after every header. Why not per-file -m
// flags: inline functions of the headers (std::vector, cv::Mat) compiled with -mavx2 in
// one object are COMDAT copies the linker may pick for baseline callers, an illegal
// instruction on an older CPU; under the pragma only the functions defined in the region
// get the target, header code stays baseline. Why not GCC function multi-versioning: its
// resolver cannot be forced to a target, so the tests could not check each path. Why not
// Highway: rewriting the intrinsics kernels (and their bit-exactness arguments) in its
// API was more than this change needed; the kernels keep their tested intrinsics.
//
// The targets: kBaseline (what the compiler's baseline offers: OpenCV's 128-bit universal
// intrinsics, SSE2 on x86-64, NEON on arm64, plus scalar tails; named "neon" on arm64,
// where NEON is part of every ARMv8-A CPU and so needs no run-time test), kAvx2 (AVX2 + FMA),
// kAvx512 (AVX-512 F + BW). All give bit-identical HOG grids to one another except for the
// order of float sums of a cell (the baseline adds pixel by pixel, the vector paths lane by
// lane), which the tests bound against the scalar reference (tests/hogcore/simd_target_test).
//
// The active target is chosen once, on first use: the environment variable LOOKOUT_SIMD
// (baseline | scalar (the same) | avx2 | avx512; on arm64 neon = baseline) if set, else the best the CPU (and OS)
// supports. SetSimdTarget changes it (tests force each target in turn).
//
// Thread safety: ActiveSimdTarget may be called from any thread; SetSimdTarget must not
// run while another thread is inside a kernel (it is for tests and start-up).
#pragma once

#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace lookout::hog {

enum class SimdTarget { kBaseline = 0, kAvx2 = 1, kAvx512 = 2 };

// "baseline" ("neon" on arm64), "avx2", "avx512".
const char* SimdTargetName(SimdTarget target);
// Parses a name of SimdTargetName, or "baseline" / "scalar" (= baseline, on every CPU);
// nullopt if unknown.
std::optional<SimdTarget> ParseSimdTarget(std::string_view name);

// Whether this build has the target's kernels and this CPU can run them.
bool SimdTargetSupported(SimdTarget target);
// Every supported target, baseline first.
std::vector<SimdTarget> SupportedSimdTargets();
// The best supported target.
SimdTarget BestSimdTarget();

// The target the kernels use now. The first call reads LOOKOUT_SIMD; a bad value or one
// the CPU does not support throws std::invalid_argument naming the variable and the value
// (and throws again on the next call).
SimdTarget ActiveSimdTarget();
// Makes `target` active; throws std::invalid_argument if !SimdTargetSupported(target).
void SetSimdTarget(SimdTarget target);

// The CPU's model name ("AMD EPYC 7B13", from CPUID or /proc/cpuinfo), or "unknown".
std::string CpuModelName();
// The SIMD extensions the dispatch looks at that this CPU has, e.g. "sse2 avx2 fma"
// (x86-64), or "neon" (arm64).
std::string CpuSimdFeatures();

// One of a kernel's per-target copies (a table's address, a function pointer), by the
// active target. Where the build has no AVX2 / AVX-512 copies (arm64) those targets are
// never supported, so never active: pass the baseline for them
// (LOOKOUT_PICK_FOR_ACTIVE_TARGET in simd_pragmas.h does).
template <class T>
T PickForActiveTarget(T baseline, T avx2, T avx512) {
  switch (ActiveSimdTarget()) {
    case SimdTarget::kAvx512: return avx512;
    case SimdTarget::kAvx2: return avx2;
    case SimdTarget::kBaseline: break;
  }
  return baseline;
}

// RAII: makes a target active for a scope (tests), restoring the previous one.
class ScopedSimdTarget {
 public:
  explicit ScopedSimdTarget(SimdTarget target) : previous_(ActiveSimdTarget()) {
    SetSimdTarget(target);
  }
  ~ScopedSimdTarget() { SetSimdTarget(previous_); }
  ScopedSimdTarget(const ScopedSimdTarget&) = delete;
  ScopedSimdTarget& operator=(const ScopedSimdTarget&) = delete;

 private:
  SimdTarget previous_;
};

}  // namespace lookout::hog
