#include "detect/grid/hit_history.h"

#include <algorithm>
#include <bit>

namespace lookout::grid {

HitHistory::HitHistory() { Rehash(4096, 0, false); }

size_t HitHistory::Find(uint32_t key) const {
  // Fibonacci hashing: neighbouring cells (consecutive keys) land far apart.
  size_t i = (static_cast<uint64_t>(key) * 0x9E3779B97F4A7C15ull >> 20) & mask_;
  while (slots_[i].key != kEmpty && slots_[i].key != key) i = (i + 1) & mask_;
  return i;
}

void HitHistory::Record(uint32_t key, int64_t scan) {
  size_t i = Find(key);
  Slot& s = slots_[i];
  if (s.key == key) {
    const int64_t age = Age(scan, s.last);
    s.bits = static_cast<uint16_t>(age >= 16 ? 1u : (static_cast<uint32_t>(s.bits) << age) | 1u);
    s.last = static_cast<uint16_t>(scan);
    return;
  }
  s = {key, 1, static_cast<uint16_t>(scan)};
  // Keep the load under one half so that probes stay short.
  if (++size_ * 2 > slots_.size()) Rehash(slots_.size() * 2, scan, false);
}

uint16_t HitHistory::Bits(uint32_t key, int64_t now) const {
  const Slot& s = slots_[Find(key)];
  if (s.key != key) return 0;
  const int64_t age = Age(now, s.last);
  return age >= 16 ? 0 : static_cast<uint16_t>(static_cast<uint32_t>(s.bits) << age);
}

size_t HitHistory::Survivors(int64_t now) const {
  size_t n = 0;
  for (const Slot& s : slots_) n += s.key != kEmpty && Age(now, s.last) < 16;
  return n;
}

void HitHistory::Prune(int64_t now) {
  // Shrinks as well as grows: a load of about a quarter after the prune.
  Rehash(std::max<size_t>(4096, std::bit_ceil(Survivors(now) * 4 + 1)), now, true);
}

void HitHistory::Rehash(size_t capacity, int64_t now, bool prune) {
  std::vector<Slot> old;
  old.swap(slots_);
  slots_.assign(capacity, Slot{});
  mask_ = capacity - 1;
  size_ = 0;
  for (const Slot& s : old) {
    if (s.key == kEmpty || (prune && Age(now, s.last) >= 16)) continue;
    slots_[Find(s.key)] = s;
    ++size_;
  }
}

}  // namespace lookout::grid
