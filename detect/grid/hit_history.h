// Which of the last 16 scans hit each recently hit cell of the occupancy grid: the
// occupied half of the J-scan counters of SPEC §3 (mu), kept only for the few thousand
// cells hit in the last scans (a scan hits at most one cell per beam) rather than in
// every cell of the map.
//
// A flat open-addressing table keyed by a cell's linear index; Prune drops the cells not
// hit in the last 16 scans so that the table stays as small as 16 scans of hits.
// Thread safety: const members may run concurrently; Record and Prune are exclusive.
#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

namespace lookout::grid {

class HitHistory {
 public:
  HitHistory();

  // Cell `key` was hit by scan `scan`. Requires scan >= every scan recorded before, and
  // at most one Record per key and scan.
  void Record(uint32_t key, int64_t scan);
  // Bit a set: the cell was hit by scan now - a (a < 16). Requires now >= the last
  // recorded scan.
  uint16_t Bits(uint32_t key, int64_t now) const;
  // Forgets the cells whose last hit is 16 or more scans before `now`. Requires a Prune at
  // least every 60000 scans (the ages are kept mod 2^16).
  void Prune(int64_t now);
  size_t size() const { return size_; }
  size_t Bytes() const { return slots_.capacity() * sizeof(Slot); }

 private:
  static constexpr uint32_t kEmpty = 0xffffffffu;
  // 8 bytes, so that the table of a few scans of hits stays in the L2 cache.
  struct Slot {
    uint32_t key = kEmpty;
    uint16_t bits = 0;  // bit a: hit a scans before `last`
    uint16_t last = 0;  // the scan of the last hit, mod 2^16 (Prune keeps ages small)
  };
  static int64_t Age(int64_t now, uint16_t last) {
    return static_cast<uint16_t>(static_cast<uint16_t>(now) - last);
  }
  size_t Find(uint32_t key) const;  // the key's slot, or the empty slot where it belongs
  void Rehash(size_t capacity, int64_t now, bool prune);
  size_t Survivors(int64_t now) const;

  std::vector<Slot> slots_;
  size_t mask_ = 0, size_ = 0;
};

}  // namespace lookout::grid
