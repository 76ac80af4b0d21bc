// The fused resize's kernels of one SIMD target, included by linear_resize.cc once per
// target inside a per-target namespace (simd_copies.inc; simd_target.h gives the design),
// with LOOKOUT_RESIZE_AVX2 / LOOKOUT_RESIZE_AVX512 saying which vector path this copy has
// (one each: the AVX-512 copy has its own passes).
#undef LOOKOUT_RESIZE_AVX2
#undef LOOKOUT_RESIZE_AVX512
#define LOOKOUT_RESIZE_AVX2 (LOOKOUT_SIMD_LEVEL == 1)
#define LOOKOUT_RESIZE_AVX512 (LOOKOUT_SIMD_LEVEL == 2)

// (a0 * S[sx] + a1 * S[sx + 1]) >> 4 for every destination column (t.padded_width) of the
// source row p: OpenCV's horizontal pass, shifted as its vertical kernel first does.
void HorizontalPass(const detail::ResizeTables& t, const uint8_t* p, int16_t* h) {
  int dx = 0;
#if LOOKOUT_RESIZE_AVX512
  {
    // One 4-byte gather per column brings S[sx] and S[sx + 1]; a byte shuffle widens them
    // to the 16-bit pair that madd multiplies by (a0, a1).
    if (t.permute_ok) {
      for (int g = 0; dx < t.padded_width; dx += 16, ++g) {
        const uint8_t* q = p + t.group_base[g];
        const __m512i lo = _mm512_cvtepu8_epi16(_mm256_loadu_si256(reinterpret_cast<const __m256i*>(q)));
        const __m512i hi =
            _mm512_cvtepu8_epi16(_mm256_loadu_si256(reinterpret_cast<const __m256i*>(q + 32)));
        const __m512i pair =
            _mm512_permutex2var_epi16(lo, _mm512_loadu_si512(t.group_index + size_t(g) * 32), hi);
        const __m512i v =
            _mm512_srai_epi32(_mm512_madd_epi16(pair, _mm512_loadu_si512(t.alpha + dx)), 4);
        _mm256_storeu_si256(reinterpret_cast<__m256i*>(h + dx), _mm512_cvtepi32_epi16(v));
      }
    }
    const __m512i spread = _mm512_set4_epi32(int(0x800d800cu), int(0x80098008u),
                                             int(0x80058004u), int(0x80018000u));
    for (; dx < t.padded_width; dx += 16) {
      const __m512i idx = _mm512_loadu_si512(t.xofs + dx);
      const __m512i g = _mm512_i32gather_epi32(idx, p, 1);
      const __m512i pair = _mm512_shuffle_epi8(g, spread);
      const __m512i v = _mm512_srai_epi32(_mm512_madd_epi16(pair, _mm512_loadu_si512(t.alpha + dx)), 4);
      _mm256_storeu_si256(reinterpret_cast<__m256i*>(h + dx), _mm512_cvtepi32_epi16(v));
    }
  }
#elif LOOKOUT_RESIZE_AVX2
  {
    const __m256i spread = _mm256_setr_epi8(0, -128, 1, -128, 4, -128, 5, -128, 8, -128, 9, -128,
                                            12, -128, 13, -128, 0, -128, 1, -128, 4, -128, 5,
                                            -128, 8, -128, 9, -128, 12, -128, 13, -128);
    // Gathers are slow on many AVX2 cores (on this project's AMD EPYC the gather made the
    // resize cost twice the cell histograms). Where a group's taps lie close (permute_ok,
    // every pyramid level), each 128-bit lane takes its 4 columns' pairs S[sx], S[sx + 1]
    // with one byte shuffle of 16 source bytes loaded from its first tap: the same pairs
    // as the gather's, so the same values. The shuffle control comes from the AVX-512
    // path's word indices (off, off + 1 from the group's base): minus the lane's first
    // offset, or'ed with 0x8000 (the high byte zeroes the pair's upper halves). A lane
    // whose taps span more than 16 bytes (factor above about 4) takes the gather.
    const __m256i first_word = _mm256_setr_epi8(0, 1, 0, 1, 0, 1, 0, 1, 0, 1, 0, 1, 0, 1, 0, 1,
                                                0, 1, 0, 1, 0, 1, 0, 1, 0, 1, 0, 1, 0, 1, 0, 1);
    const __m256i fifteen = _mm256_set1_epi16(15), high = _mm256_set1_epi16(int16_t(0x8000));
    for (; dx < t.padded_width; dx += 8) {
      __m256i pair;
      bool shuffled = false;
      if (t.permute_ok) {
        const int16_t* idx16 = t.group_index + size_t(dx / 16) * 32 + (dx % 16) * 2;
        const __m256i w = _mm256_loadu_si256(reinterpret_cast<const __m256i*>(idx16));
        const __m256i rel = _mm256_sub_epi16(w, _mm256_shuffle_epi8(w, first_word));
        if (_mm256_movemask_epi8(_mm256_cmpgt_epi16(rel, fifteen)) == 0) {
          const uint8_t* q = p + t.group_base[dx / 16];
          const __m256i src = _mm256_inserti128_si256(
              _mm256_castsi128_si256(_mm_loadu_si128(reinterpret_cast<const __m128i*>(q + idx16[0]))),
              _mm_loadu_si128(reinterpret_cast<const __m128i*>(q + idx16[8])), 1);
          pair = _mm256_shuffle_epi8(src, _mm256_or_si256(rel, high));
          shuffled = true;
        }
      }
      if (!shuffled) {
        const __m256i idx = _mm256_loadu_si256(reinterpret_cast<const __m256i*>(t.xofs + dx));
        pair = _mm256_shuffle_epi8(_mm256_i32gather_epi32(reinterpret_cast<const int*>(p), idx, 1), spread);
      }
      const __m256i v = _mm256_srai_epi32(
          _mm256_madd_epi16(pair, _mm256_loadu_si256(reinterpret_cast<const __m256i*>(t.alpha + dx))), 4);
      const __m256i packed = _mm256_permute4x64_epi64(_mm256_packs_epi32(v, v), 0x08);
      _mm_storeu_si128(reinterpret_cast<__m128i*>(h + dx), _mm256_castsi256_si128(packed));
    }
  }
#endif
  for (; dx < t.padded_width; ++dx) {
    const int sx = t.xofs[dx];
    const int a0 = int16_t(t.alpha[dx] & 0xffff), a1 = int16_t(uint32_t(t.alpha[dx]) >> 16);
    h[dx] = int16_t((p[sx] * a0 + p[sx + 1] * a1) >> 4);
  }
}

// OpenCV's vectorised vertical pass (VResizeLinearVec_32s8u): the high halves of the
// 16-bit products, summed, then (+ 2) >> 2. Writes at least `width` values, at most
// `padded_width`.
void VerticalPass(const int16_t* h0, const int16_t* h1, int16_t b0, int16_t b1, int width,
                  int padded_width, int16_t* d) {
  int x = 0;
#if LOOKOUT_RESIZE_AVX512
  const __m512i vb0 = _mm512_set1_epi16(b0), vb1 = _mm512_set1_epi16(b1);
  const __m512i two = _mm512_set1_epi16(2);
  for (; x < padded_width; x += 32) {
    const __m512i v = _mm512_add_epi16(_mm512_mulhi_epi16(_mm512_loadu_si512(h0 + x), vb0),
                                       _mm512_mulhi_epi16(_mm512_loadu_si512(h1 + x), vb1));
    _mm512_storeu_si512(d + x, _mm512_srai_epi16(_mm512_add_epi16(v, two), 2));
  }
#elif LOOKOUT_RESIZE_AVX2
  const __m256i vb0 = _mm256_set1_epi16(b0), vb1 = _mm256_set1_epi16(b1);
  const __m256i two = _mm256_set1_epi16(2);
  for (; x < padded_width; x += 16) {
    const __m256i v = _mm256_add_epi16(
        _mm256_mulhi_epi16(_mm256_loadu_si256(reinterpret_cast<const __m256i*>(h0 + x)), vb0),
        _mm256_mulhi_epi16(_mm256_loadu_si256(reinterpret_cast<const __m256i*>(h1 + x)), vb1));
    _mm256_storeu_si256(reinterpret_cast<__m256i*>(d + x), _mm256_srai_epi16(_mm256_add_epi16(v, two), 2));
  }
#endif
  for (; x < width; ++x)
    d[x] = int16_t((((h0[x] * b0) >> 16) + ((h1[x] * b1) >> 16) + 2) >> 2);
}

constexpr detail::ResizeKernels kKernels = {&HorizontalPass, &VerticalPass};
