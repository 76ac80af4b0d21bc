// CascadeEvaluator's batch kernel for one SIMD target, included by cascade_evaluator.cc
// once per target (hogcore/simd_target.h gives the design): LOOKOUT_BATCH_IMPL names the
// member template, LOOKOUT_BATCH_AVX2 / LOOKOUT_BATCH_AVX512 say which vector path it has.

template <int kRule>
void CascadeEvaluator::LOOKOUT_BATCH_IMPL(const hog::HogGrid& grid,
                                          std::span<const cv::Point> cells,
                                          WindowResult* results) const {
  constexpr int kLanes = LOOKOUT_BATCH_AVX512 ? 16 : LOOKOUT_BATCH_AVX2 ? 8 : 1;
  // Windows left in the batch below which the rest run on alone (scalar): a gather of
  // mostly idle lanes costs more than the few scalar loads.
  constexpr size_t kMinBatch = kLanes >= 8 ? kLanes / 4 : 1;
  constexpr bool kSigned = kRule == kBatchSigned;
  const size_t n = cells.size();
  const float* data = grid.data();
  const int32_t bx = grid.blocks_x();
  const int L = num_stages();
  thread_local BatchScratch b;
  b.off.resize(n + kLanes);
  b.id.resize(n + kLanes);  // padded for full-width loads
  b.total.assign(n, 0.f);
  b.signed_total.assign(n, 0.f);
  for (size_t i = 0; i < n; ++i) {
    assert(cells[i].x >= 0 && cells[i].x < grid.windows_x() && cells[i].y >= 0 &&
           cells[i].y < grid.windows_y());
    b.off[i] = static_cast<int32_t>(grid.WindowBase(cells[i].x, cells[i].y));
    b.id[i] = static_cast<uint32_t>(i);
  }
  std::fill(b.off.begin() + n, b.off.end(), b.off[0]);
  b.stump_off.resize(stumps_.size());

  size_t m = n;
  int k = 0;
  for (; k < L && m >= kMinBatch; ++k) {
    const uint32_t s0 = k ? stage_end_[k - 1] : 0, s1 = stage_end_[k];
    for (uint32_t j = s0; j < s1; ++j) b.stump_off[j] = stumps_[j].row * bx + stumps_[j].col;
    const bool tree = stage_trees_[k] != 0;
    const uint32_t q0 = split_begin_[k];
    const FlatSplit* sq = splits_.data() + q0;  // the stage's splits (trees)
    if (tree) {
      b.split_off.resize(splits_.size());
      for (uint32_t t = 0; t < (s1 - s0) / 2; ++t)
        b.split_off[q0 + t] = sq[t].row * bx + sq[t].col;
    }
    // The tail's lanes read the padding or windows already handled: valid bases.
    for (size_t i = m; i < m + kLanes && i < n + kLanes; ++i) b.off[i] = b.off[0];
    size_t w = 0;  // compaction: survivors move down to w <= i
    for (size_t c = 0; c < m; c += kLanes) {
      // The stage sums of the kLanes windows off[0..kLanes): sum[] the classical sum or the
      // weighted omega, ssum[] the signed sum. Stump by stump in the stage's order, one
      // float add per stump and window as in the scalar loops: the same bits.
      alignas(64) float sum[kLanes], ssum[kLanes];
      const int32_t* off = b.off.data() + c;
      const FlatStump* st = stumps_.data();
#if LOOKOUT_BATCH_AVX512
      const __m512i vo = _mm512_loadu_si512(off);
      __m512 acc = _mm512_setzero_ps(), acc2 = _mm512_setzero_ps();
      // Trees: the split picks each lane's leaf (offset and constants by mask blends), then
      // the leaf is applied as a stump, with the same float operations as the scalar loop.
      for (uint32_t j = s0; tree && j < s1; j += 2) {
        const uint32_t t = q0 + (j - s0) / 2;
        const __m512i i0 = _mm512_add_epi32(vo, _mm512_set1_epi32(b.split_off[t]));
        const __m512 x0 = _mm512_mask_i32gather_ps(_mm512_setzero_ps(), 0xFFFF, i0, data, 4);
        const __mmask16 l0 = _mm512_cmp_ps_mask(x0, _mm512_set1_ps(sq[(j - s0) / 2].threshold), _CMP_LE_OQ);
        const FlatStump& a = st[j];      // low leaf
        const FlatStump& c2 = st[j + 1]; // high leaf
        const __m512i idx = _mm512_add_epi32(
            vo, _mm512_mask_blend_epi32(l0, _mm512_set1_epi32(b.stump_off[j + 1]), _mm512_set1_epi32(b.stump_off[j])));
        const __m512 x = _mm512_mask_i32gather_ps(_mm512_setzero_ps(), 0xFFFF, idx, data, 4);
        auto pick = [&](float lo_v, float hi_v) {
          return _mm512_mask_blend_ps(l0, _mm512_set1_ps(hi_v), _mm512_set1_ps(lo_v));
        };
        const __mmask16 low = _mm512_cmp_ps_mask(x, pick(a.threshold, c2.threshold), _CMP_LE_OQ);
        const __m512 h = _mm512_mask_blend_ps(low, pick(a.v2, c2.v2), pick(a.v1, c2.v1));
        if constexpr (kRule == kBatchClassical) {
          acc = _mm512_add_ps(acc, h);
        } else {
          const __mmask16 pwl = static_cast<__mmask16>((a.positive_when_low ? l0 : 0) |
                                                       (c2.positive_when_low ? ~l0 : 0));
          const __mmask16 pos = static_cast<__mmask16>(~(low ^ pwl));
          acc = _mm512_mask_add_ps(acc, pos, acc, pick(a.positive_value, c2.positive_value));
          if constexpr (kSigned) acc2 = _mm512_add_ps(acc2, h);
        }
      }
      for (uint32_t j = s0; !tree && j < s1; ++j) {
        const __m512i idx = _mm512_add_epi32(vo, _mm512_set1_epi32(b.stump_off[j]));
        // (The masked form: GCC 12 warns on the unmasked one's undefined source.)
        const __m512 x = _mm512_mask_i32gather_ps(_mm512_setzero_ps(), 0xFFFF, idx, data, 4);
        const __mmask16 low = _mm512_cmp_ps_mask(x, _mm512_set1_ps(st[j].threshold), _CMP_LE_OQ);
        const __m512 h = _mm512_mask_blend_ps(low, _mm512_set1_ps(st[j].v2), _mm512_set1_ps(st[j].v1));
        if constexpr (kRule == kBatchClassical) {
          acc = _mm512_add_ps(acc, h);
        } else {
          const __mmask16 pos = st[j].positive_when_low ? low : static_cast<__mmask16>(~low);
          acc = _mm512_mask_add_ps(acc, pos, acc, _mm512_set1_ps(st[j].positive_value));
          if constexpr (kSigned) acc2 = _mm512_add_ps(acc2, h);
        }
      }
      _mm512_store_ps(sum, acc);
      _mm512_store_ps(ssum, acc2);
      if (k < L - 1) {
        // Before the last stage, the decision in vector form (the same IEEE operations as
        // EndStage*: total += omega, conf = total * inv, conf < beta; or sum < alpha): the
        // rejected lanes are finished one by one, the survivors compressed down to w.
        const size_t lanes = std::min<size_t>(kLanes, m - c);
        const __mmask16 valid = lanes == 16 ? 0xFFFF : static_cast<__mmask16>((1u << lanes) - 1);
        const __m512 thr = _mm512_set1_ps(threshold_[k]);
        const __m512i vid = _mm512_loadu_si512(b.id.data() + c);
        __m512 t_new = acc, s_new = acc2;
        __mmask16 reject;
        if constexpr (kRule == kBatchClassical) {
          reject = _mm512_cmp_ps_mask(acc, thr, _CMP_LT_OQ);
        } else {
          t_new = _mm512_add_ps(_mm512_maskz_loadu_ps(valid, b.total.data() + c), acc);
          if constexpr (kSigned)
            s_new = _mm512_add_ps(_mm512_maskz_loadu_ps(valid, b.signed_total.data() + c), acc2);
          const __m512 conf = _mm512_mul_ps(t_new, _mm512_set1_ps(1.f / omega_max_));
          reject = _mm512_cmp_ps_mask(conf, thr, _CMP_LT_OQ);
        }
        reject &= valid;
        const __mmask16 keep = valid & static_cast<__mmask16>(~reject);
        for (unsigned rm = reject; rm; rm &= rm - 1) {
          const size_t i = c + static_cast<size_t>(__builtin_ctz(rm));
          const size_t l = i - c;
          WindowResult r;
          [[maybe_unused]] const bool go =
              kRule == kBatchClassical
                  ? EndStageClassical(k, sum[l], &r)
                  : EndStageWeighted<kSigned>(k, sum[l], ssum[l], &b.total[i],
                                              &b.signed_total[i], &r);
          assert(!go);
          results[b.id[i]] = r;
        }
        _mm512_mask_compressstoreu_epi32(b.off.data() + w, keep, vo);
        _mm512_mask_compressstoreu_epi32(b.id.data() + w, keep, vid);
        if constexpr (kRule != kBatchClassical) {
          _mm512_mask_compressstoreu_ps(b.total.data() + w, keep, t_new);
          if constexpr (kSigned) _mm512_mask_compressstoreu_ps(b.signed_total.data() + w, keep, s_new);
        }
        w += static_cast<size_t>(__builtin_popcount(keep));
        continue;
      }
#elif LOOKOUT_BATCH_AVX2
      const __m256i vo = _mm256_loadu_si256(reinterpret_cast<const __m256i*>(off));
      __m256 acc = _mm256_setzero_ps(), acc2 = _mm256_setzero_ps();
      const __m256 ones = _mm256_castsi256_ps(_mm256_set1_epi32(-1));
      for (uint32_t j = s0; tree && j < s1; j += 2) {
        const uint32_t t = q0 + (j - s0) / 2;
        const __m256i i0 = _mm256_add_epi32(vo, _mm256_set1_epi32(b.split_off[t]));
        const __m256 x0 = _mm256_i32gather_ps(data, i0, 4);
        const __m256 l0 = _mm256_cmp_ps(x0, _mm256_set1_ps(sq[(j - s0) / 2].threshold), _CMP_LE_OQ);
        const FlatStump& a = st[j];
        const FlatStump& c2 = st[j + 1];
        auto pick = [&](float lo_v, float hi_v) {
          return _mm256_blendv_ps(_mm256_set1_ps(hi_v), _mm256_set1_ps(lo_v), l0);
        };
        const __m256i leaf_off = _mm256_castps_si256(
            _mm256_blendv_ps(_mm256_castsi256_ps(_mm256_set1_epi32(b.stump_off[j + 1])),
                             _mm256_castsi256_ps(_mm256_set1_epi32(b.stump_off[j])), l0));
        const __m256 x = _mm256_i32gather_ps(data, _mm256_add_epi32(vo, leaf_off), 4);
        const __m256 low = _mm256_cmp_ps(x, pick(a.threshold, c2.threshold), _CMP_LE_OQ);
        const __m256 h = _mm256_blendv_ps(pick(a.v2, c2.v2), pick(a.v1, c2.v1), low);
        if constexpr (kRule == kBatchClassical) {
          acc = _mm256_add_ps(acc, h);
        } else {
          const __m256 pwl = _mm256_blendv_ps(c2.positive_when_low ? ones : _mm256_setzero_ps(),
                                              a.positive_when_low ? ones : _mm256_setzero_ps(), l0);
          const __m256 pos = _mm256_xor_ps(_mm256_xor_ps(low, pwl), ones);
          acc = _mm256_blendv_ps(acc, _mm256_add_ps(acc, pick(a.positive_value, c2.positive_value)), pos);
          if constexpr (kSigned) acc2 = _mm256_add_ps(acc2, h);
        }
      }
      for (uint32_t j = s0; !tree && j < s1; ++j) {
        const __m256i idx = _mm256_add_epi32(vo, _mm256_set1_epi32(b.stump_off[j]));
        const __m256 x = _mm256_i32gather_ps(data, idx, 4);
        const __m256 low = _mm256_cmp_ps(x, _mm256_set1_ps(st[j].threshold), _CMP_LE_OQ);
        const __m256 h = _mm256_blendv_ps(_mm256_set1_ps(st[j].v2), _mm256_set1_ps(st[j].v1), low);
        if constexpr (kRule == kBatchClassical) {
          acc = _mm256_add_ps(acc, h);
        } else {
          const __m256 pos = st[j].positive_when_low
                                 ? low
                                 : _mm256_xor_ps(low, _mm256_castsi256_ps(_mm256_set1_epi32(-1)));
          acc = _mm256_blendv_ps(acc, _mm256_add_ps(acc, _mm256_set1_ps(st[j].positive_value)), pos);
          if constexpr (kSigned) acc2 = _mm256_add_ps(acc2, h);
        }
      }
      _mm256_store_ps(sum, acc);
      _mm256_store_ps(ssum, acc2);
#else
      float a = 0.f, a2 = 0.f;
      for (uint32_t j = s0; j < s1; j += tree ? 2 : 1) {
        uint32_t u = j;  // the stump applied: itself, or the leaf its tree's split picks
        if (tree && !(data[off[0] + b.split_off[q0 + (j - s0) / 2]] <= sq[(j - s0) / 2].threshold))
          u = j + 1;
        const float x = data[off[0] + b.stump_off[u]];
        const bool low = x <= st[u].threshold;
        if constexpr (kRule == kBatchClassical) {
          a += low ? st[u].v1 : st[u].v2;
        } else {
          if (low == st[u].positive_when_low) a += st[u].positive_value;
          if constexpr (kSigned) a2 += low ? st[u].v1 : st[u].v2;
        }
      }
      sum[0] = a;
      ssum[0] = a2;
#endif
      const size_t lanes = std::min<size_t>(kLanes, m - c);
      for (size_t l = 0; l < lanes; ++l) {
        const size_t i = c + l;
        WindowResult r;
        const bool go = kRule == kBatchClassical
                            ? EndStageClassical(k, sum[l], &r)
                            : EndStageWeighted<kSigned>(k, sum[l], ssum[l], &b.total[i],
                                                        &b.signed_total[i], &r);
        if (!go) {
          results[b.id[i]] = r;
          continue;
        }
        b.off[w] = b.off[i];
        b.id[w] = b.id[i];
        b.total[w] = b.total[i];
        b.signed_total[w] = b.signed_total[i];
        ++w;
      }
    }
    m = w;
  }
  // The few windows left run on alone, from stage k with their running sums.
  for (size_t i = 0; i < m; ++i) {
    const float* base = data + b.off[i];
    results[b.id[i]] = kRule == kBatchClassical
                           ? ResumeClassical(base, bx, k)
                           : ResumeWeighted<kSigned>(base, bx, k, b.total[i], b.signed_total[i]);
  }
}
