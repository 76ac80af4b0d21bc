#include "hogcore/simd_target.h"

#include <atomic>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <stdexcept>

#if defined(__x86_64__) || defined(__i386__)
#include <cpuid.h>
#define LOOKOUT_DISPATCH_X86 1
#else
#define LOOKOUT_DISPATCH_X86 0
#endif
#if defined(__aarch64__) || defined(__ARM_NEON)
#define LOOKOUT_DISPATCH_NEON 1
#else
#define LOOKOUT_DISPATCH_NEON 0
#endif

namespace lookout::hog {
namespace {

// -1: not chosen yet.
std::atomic<int> g_active{-1};

std::string SupportedList() {
  std::string s;
  for (SimdTarget t : SupportedSimdTargets()) {
    if (!s.empty()) s += ", ";
    s += SimdTargetName(t);
  }
  return s;
}

SimdTarget InitialTarget() {
  const char* env = std::getenv("LOOKOUT_SIMD");
  if (env == nullptr || *env == '\0') return BestSimdTarget();
  const std::optional<SimdTarget> t = ParseSimdTarget(env);
  if (!t)
    throw std::invalid_argument(std::string("LOOKOUT_SIMD=") + env +
                                (LOOKOUT_DISPATCH_NEON ? ": expected neon, baseline or scalar"
                                                        : ": expected baseline, scalar, avx2 or avx512"));
  if (!SimdTargetSupported(*t))
    throw std::invalid_argument(std::string("LOOKOUT_SIMD=") + env +
                                ": this CPU or build does not support it (supported: " +
                                SupportedList() + ")");
  return *t;
}

}  // namespace

const char* SimdTargetName(SimdTarget target) {
  switch (target) {
    // On arm64 the baseline copy is the NEON path (OpenCV's 128-bit universal intrinsics
    // are NEON there, and NEON is part of every ARMv8-A CPU), so it is named for it.
    case SimdTarget::kBaseline: return LOOKOUT_DISPATCH_NEON ? "neon" : "baseline";
    case SimdTarget::kAvx2: return "avx2";
    case SimdTarget::kAvx512: return "avx512";
  }
  return "?";
}

std::optional<SimdTarget> ParseSimdTarget(std::string_view name) {
  if (name == "baseline" || name == "scalar") return SimdTarget::kBaseline;
  if (LOOKOUT_DISPATCH_NEON && name == "neon") return SimdTarget::kBaseline;
  if (name == "avx2") return SimdTarget::kAvx2;
  if (name == "avx512") return SimdTarget::kAvx512;
  return std::nullopt;
}

bool SimdTargetSupported(SimdTarget target) {
  switch (target) {
    case SimdTarget::kBaseline: return true;
#if LOOKOUT_DISPATCH_X86
    // GCC's __builtin_cpu_supports reports AVX features only where the OS saves their
    // registers (XGETBV), so a CPU with AVX-512 under an OS without it says no.
    case SimdTarget::kAvx2:
      return __builtin_cpu_supports("avx2") && __builtin_cpu_supports("fma");
    case SimdTarget::kAvx512:
      return SimdTargetSupported(SimdTarget::kAvx2) && __builtin_cpu_supports("avx512f") &&
             __builtin_cpu_supports("avx512bw");
#else
    case SimdTarget::kAvx2:
    case SimdTarget::kAvx512: return false;
#endif
  }
  return false;
}

std::vector<SimdTarget> SupportedSimdTargets() {
  std::vector<SimdTarget> out;
  for (SimdTarget t : {SimdTarget::kBaseline, SimdTarget::kAvx2, SimdTarget::kAvx512})
    if (SimdTargetSupported(t)) out.push_back(t);
  return out;
}

SimdTarget BestSimdTarget() { return SupportedSimdTargets().back(); }

SimdTarget ActiveSimdTarget() {
  int t = g_active.load(std::memory_order_acquire);
  if (t < 0) {
    int expected = -1;
    g_active.compare_exchange_strong(expected, int(InitialTarget()), std::memory_order_acq_rel);
    t = g_active.load(std::memory_order_acquire);
  }
  return SimdTarget(t);
}

void SetSimdTarget(SimdTarget target) {
  if (!SimdTargetSupported(target))
    throw std::invalid_argument(std::string("SetSimdTarget: ") + SimdTargetName(target) +
                                " is not supported by this CPU or build");
  g_active.store(int(target), std::memory_order_release);
}

std::string CpuModelName() {
  std::string name;
#if LOOKOUT_DISPATCH_X86
  unsigned regs[12] = {};
  if (static_cast<unsigned>(__get_cpuid_max(0x80000000u, nullptr)) >= 0x80000004u) {
    for (unsigned i = 0; i < 3; ++i)
      __get_cpuid(0x80000002u + i, &regs[4 * i], &regs[4 * i + 1], &regs[4 * i + 2],
                  &regs[4 * i + 3]);
    char brand[49] = {};
    std::memcpy(brand, regs, 48);
    name = brand;
  }
#endif
  if (name.find_first_not_of(' ') == std::string::npos) {
    std::ifstream in("/proc/cpuinfo");
    for (std::string line; std::getline(in, line);) {
      if (line.rfind("model name", 0) == 0 || line.rfind("Model", 0) == 0) {
        const size_t colon = line.find(':');
        if (colon != std::string::npos) name = line.substr(colon + 1);
        break;
      }
    }
  }
  const size_t b = name.find_first_not_of(' '), e = name.find_last_not_of(' ');
  return b == std::string::npos ? "unknown" : name.substr(b, e - b + 1);
}

std::string CpuSimdFeatures() {
  std::string s;
  auto add = [&](bool has, const char* f) {
    if (!has) return;
    if (!s.empty()) s += ' ';
    s += f;
  };
#if LOOKOUT_DISPATCH_X86
  add(__builtin_cpu_supports("sse2"), "sse2");
  add(__builtin_cpu_supports("sse4.2"), "sse4.2");
  add(__builtin_cpu_supports("avx"), "avx");
  add(__builtin_cpu_supports("avx2"), "avx2");
  add(__builtin_cpu_supports("fma"), "fma");
  add(__builtin_cpu_supports("avx512f"), "avx512f");
  add(__builtin_cpu_supports("avx512bw"), "avx512bw");
#elif LOOKOUT_DISPATCH_NEON
  add(true, "neon");
#endif
  return s.empty() ? "none" : s;
}

}  // namespace lookout::hog
