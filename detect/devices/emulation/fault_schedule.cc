#include "detect/devices/emulation/fault_schedule.h"

#include <algorithm>
#include <cmath>
#include <random>
#include <stdexcept>
#include <utility>

namespace lookout::devices {
namespace {

// SplitMix64 (Steele, Lea, Flood 2014): a well-mixed 64-bit value of (seed, k), so that
// neighbouring rounds and faults get unrelated generators.
uint64_t Mix(uint64_t x) {
  x += 0x9E3779B97F4A7C15ull;
  x = (x ^ (x >> 30)) * 0xBF58476D1CE4E5B9ull;
  x = (x ^ (x >> 27)) * 0x94D049BB133111EBull;
  return x ^ (x >> 31);
}

// Uniform in [0, 1) from the generator's raw output (53 bits), not through a
// std::uniform_real_distribution, whose algorithm the standard leaves open.
double Unit(std::mt19937_64& rng) { return static_cast<double>(rng() >> 11) * 0x1.0p-53; }

std::string Num(double v) {
  std::string s = std::to_string(v);
  while (s.size() > 1 && s.back() == '0') s.pop_back();
  if (!s.empty() && s.back() == '.') s.pop_back();
  return s;
}

}  // namespace

const char* ToString(FaultKind kind) {
  switch (kind) {
    case FaultKind::kSilence: return "silence";
    case FaultKind::kGarbage: return "garbage";
    case FaultKind::kPartial: return "partial";
    case FaultKind::kChecksum: return "checksum";
    case FaultKind::kDisconnect: return "disconnect";
    case FaultKind::kSlow: return "slow";
  }
  return "?";
}

FaultKind ParseFaultKind(const std::string& word) {
  for (FaultKind k : kAllFaultKinds)
    if (word == ToString(k)) return k;
  throw std::invalid_argument("fault kind '" + word +
                              "' is not one of silence, garbage, partial, checksum, disconnect, slow");
}

const char* ToString(FaultDevice device) { return device == FaultDevice::kLaser ? "laser" : "ptu"; }

void FaultScheduleOptions::Validate() const {
  auto bad = [](const std::string& field, const std::string& v, const char* why) {
    throw std::invalid_argument("fault schedule: " + field + " = " + v + " " + why);
  };
  if (!faults.empty()) {
    for (size_t i = 0; i < faults.size(); ++i) {
      const Fault& f = faults[i];
      const std::string at = "faults[" + std::to_string(i) + "]";
      if (!(std::isfinite(f.start_s) && f.start_s >= 0)) bad(at + ".start_s", Num(f.start_s), "must be >= 0");
      if (!(std::isfinite(f.duration_s) && f.duration_s > 0))
        bad(at + ".duration_s", Num(f.duration_s), "must be > 0");
      if (!(std::isfinite(f.delay_s) && f.delay_s >= 0)) bad(at + ".delay_s", Num(f.delay_s), "must be >= 0");
      if (i > 0 && f.start_s < faults[i - 1].start_s)
        bad(at + ".start_s", Num(f.start_s), "must not precede the fault before it (sorted by start)");
      for (size_t j = 0; j < i; ++j)
        if (faults[j].device == f.device && faults[j].end_s() > f.start_s)
          bad(at + ".start_s", Num(f.start_s),
              "overlaps an earlier fault on the same device (one fault at a time per device)");
    }
    return;
  }
  if (!(std::isfinite(every_s) && every_s > 0)) bad("every_s", Num(every_s), "must be > 0");
  if (!(std::isfinite(first_s) && first_s >= 0)) bad("first_s", Num(first_s), "must be >= 0");
  if (!(min_duration_s > 0)) bad("min_duration_s", Num(min_duration_s), "must be > 0");
  if (!(max_duration_s >= min_duration_s))
    bad("max_duration_s", Num(max_duration_s), "must be >= min_duration_s");
  if (!(max_duration_s < every_s))
    bad("max_duration_s", Num(max_duration_s), "must be below every_s (faults must not overlap)");
  if (!(min_delay_s >= 0)) bad("min_delay_s", Num(min_delay_s), "must be >= 0");
  if (!(max_delay_s >= min_delay_s && std::isfinite(max_delay_s)))
    bad("max_delay_s", Num(max_delay_s), "must be >= min_delay_s");
  if (kinds.empty()) bad("kinds", "[]", "must name at least one kind");
  if (devices.empty()) bad("devices", "[]", "must name at least one device");
}

FaultSchedule::FaultSchedule(const FaultScheduleOptions& options) : options_(options) {
  options_.Validate();
}

Fault FaultSchedule::Drawn(long k) const {
  const auto& o = options_;
  // The round's bag: every (kind, device), shuffled (Fisher-Yates on raw outputs).
  const long n = static_cast<long>(o.kinds.size() * o.devices.size());
  const long round = k / n;
  std::mt19937_64 bag(Mix(o.seed ^ Mix(static_cast<uint64_t>(round) * 2 + 1)));
  std::vector<long> order(static_cast<size_t>(n));
  for (long i = 0; i < n; ++i) order[static_cast<size_t>(i)] = i;
  for (long i = n - 1; i > 0; --i)
    std::swap(order[static_cast<size_t>(i)],
              order[static_cast<size_t>(bag() % static_cast<uint64_t>(i + 1))]);
  const long pick = order[static_cast<size_t>(k % n)];
  std::mt19937_64 rng(Mix(o.seed ^ Mix(static_cast<uint64_t>(k) * 2)));
  Fault f;
  f.start_s = o.first_s + static_cast<double>(k) * o.every_s;
  f.duration_s = o.min_duration_s + (o.max_duration_s - o.min_duration_s) * Unit(rng);
  f.kind = o.kinds[static_cast<size_t>(pick) % o.kinds.size()];
  f.device = o.devices[static_cast<size_t>(pick) / o.kinds.size()];
  f.delay_s = f.kind == FaultKind::kSlow ? o.min_delay_s + (o.max_delay_s - o.min_delay_s) * Unit(rng) : 0;
  f.seed = rng();
  return f;
}

std::optional<Fault> FaultSchedule::Active(FaultDevice device, double t) const {
  if (!options_.faults.empty()) {
    for (const Fault& f : options_.faults)
      if (f.device == device && f.start_s <= t && t < f.end_s()) return f;
    return std::nullopt;
  }
  if (!(t >= options_.first_s)) return std::nullopt;
  const double k = std::floor((t - options_.first_s) / options_.every_s);
  if (!(k < 1e15)) return std::nullopt;
  const Fault f = Drawn(static_cast<long>(k));
  if (f.device == device && f.start_s <= t && t < f.end_s()) return f;
  return std::nullopt;
}

std::vector<Fault> FaultSchedule::Between(double from_s, double to_s) const {
  std::vector<Fault> out;
  if (!options_.faults.empty()) {
    for (const Fault& f : options_.faults)
      if (f.start_s >= from_s && f.start_s < to_s) out.push_back(f);
    return out;
  }
  const double lo = std::max(0.0, std::ceil((from_s - options_.first_s) / options_.every_s));
  for (double k = lo; options_.first_s + k * options_.every_s < to_s && k < 1e15; k += 1)
    out.push_back(Drawn(static_cast<long>(k)));
  return out;
}

bool FaultSchedule::MayInject(FaultKind kind, FaultDevice device) const {
  if (!options_.faults.empty())
    return std::any_of(options_.faults.begin(), options_.faults.end(),
                       [&](const Fault& f) { return f.kind == kind && f.device == device; });
  return std::find(options_.kinds.begin(), options_.kinds.end(), kind) != options_.kinds.end() &&
         std::find(options_.devices.begin(), options_.devices.end(), device) != options_.devices.end();
}

}  // namespace lookout::devices
