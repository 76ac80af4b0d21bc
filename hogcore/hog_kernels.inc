// The HOG kernels of one SIMD target, included by hog_extractor.cc once per target
// inside a per-target namespace (simd_copies.inc; simd_target.h gives the design), with
// LOOKOUT_HOG_AVX2 / LOOKOUT_HOG_AVX512 saying which vector paths this copy has (the
// AVX-512 copy keeps the AVX2 paths for the steps it has no 16-lane version of). No
// #include here: the headers come first, at baseline, in hog_extractor.cc.
#undef LOOKOUT_HOG_AVX2
#undef LOOKOUT_HOG_AVX512
#define LOOKOUT_HOG_AVX2 (LOOKOUT_SIMD_LEVEL >= 1)
#define LOOKOUT_HOG_AVX512 (LOOKOUT_SIMD_LEVEL >= 2)

constexpr float kPi = std::numbers::pi_v<float>;

#if LOOKOUT_HOG_AVX2
// 8-lane (AVX2) versions of the universal-intrinsics arithmetic below. OpenCV's universal
// intrinsics stop at 128 bits for user code on Debian's build, so this path does the same
// operations, in the same order, on 8 lanes: the values are identical to the 4-lane path
// (v_fma is a fused multiply-add only when OpenCV's CV_FMA3 says so; mirrored here).
inline __m256 Fma8(__m256 a, __m256 b, __m256 c) {
#if CV_FMA3
  return _mm256_fmadd_ps(a, b, c);
#else
  return _mm256_add_ps(_mm256_mul_ps(a, b), c);
#endif
}
inline __m256 Select8(__m256 mask, __m256 a, __m256 b) { return _mm256_blendv_ps(b, a, mask); }

struct VoteConsts8 {
  __m256 zero = _mm256_setzero_ps(), one = _mm256_set1_ps(1.f);
  __m256 pi = _mm256_set1_ps(kPi), pi2 = _mm256_set1_ps(kPi / 2), pi4 = _mm256_set1_ps(kPi / 4);
  __m256 tan8 = _mm256_set1_ps(0.41421356f), tiny = _mm256_set1_ps(1e-30f);
  __m256 half = _mm256_set1_ps(0.5f);
  __m256 absmask = _mm256_castsi256_ps(_mm256_set1_epi32(0x7fffffff));
  __m256 p0 = _mm256_set1_ps(8.05374449538e-2f), p1 = _mm256_set1_ps(-1.38776856032e-1f);
  __m256 p2 = _mm256_set1_ps(1.99777106478e-1f), p3 = _mm256_set1_ps(-3.33329491539e-1f);
  __m256 scale;
  __m256i bins, bins_m1, izero = _mm256_setzero_si256(), ione = _mm256_set1_epi32(1);
  explicit VoteConsts8(int nbins)
      : scale(_mm256_set1_ps(float(nbins) / kPi)),
        bins(_mm256_set1_epi32(nbins)),
        bins_m1(_mm256_set1_epi32(nbins - 1)) {}
};

// N independent 8-lane groups (pixels x .. x + 8N - 1) computed statement by statement
// side by side: the arctangent is a long dependency chain, and interleaving independent
// groups lets the core overlap them (one group at a time is latency-bound).
template <int N>
struct Votes8 {
  __m256i b0[N];     // first bin, in [0, bins); the second is (b0 + 1) mod bins
  __m256 m0[N], m1[N];  // magnitude * (1 - frac), magnitude * frac
};

#define LOOKOUT_FOR_N for (int j = 0; j < N; ++j)

// The votes of the pixels x .. x + 8N - 1 (see ComputeRowVotes for the method).
template <int N>
inline Votes8<N> ComputeVotes8(const float* const* up, const float* const* mid,
                               const float* const* down, int channels, int x,
                               const VoteConsts8& k) {
  __m256 dx[N], dy[N], m2[N];
  LOOKOUT_FOR_N {
    const int xj = x + 8 * j;
    dx[j] = _mm256_sub_ps(_mm256_loadu_ps(mid[0] + xj + 1), _mm256_loadu_ps(mid[0] + xj - 1));
    dy[j] = _mm256_sub_ps(_mm256_loadu_ps(down[0] + xj), _mm256_loadu_ps(up[0] + xj));
    m2[j] = _mm256_add_ps(_mm256_mul_ps(dx[j], dx[j]), _mm256_mul_ps(dy[j], dy[j]));
  }
  for (int c = 1; c < channels; ++c) {
    LOOKOUT_FOR_N {
      const int xj = x + 8 * j;
      const __m256 dxc =
          _mm256_sub_ps(_mm256_loadu_ps(mid[c] + xj + 1), _mm256_loadu_ps(mid[c] + xj - 1));
      const __m256 dyc =
          _mm256_sub_ps(_mm256_loadu_ps(down[c] + xj), _mm256_loadu_ps(up[c] + xj));
      const __m256 m2c = _mm256_add_ps(_mm256_mul_ps(dxc, dxc), _mm256_mul_ps(dyc, dyc));
      const __m256 better = _mm256_cmp_ps(m2c, m2[j], _CMP_GT_OQ);
      dx[j] = Select8(better, dxc, dx[j]);
      dy[j] = Select8(better, dyc, dy[j]);
      m2[j] = Select8(better, m2c, m2[j]);
    }
  }
  Votes8<N> out;
  __m256 mag[N], sx[N], ay[N], ax[N], big[N], t[N], r[N];
  LOOKOUT_FOR_N {
    mag[j] = _mm256_sqrt_ps(m2[j]);
    const __m256 neg_dy = _mm256_cmp_ps(dy[j], k.zero, _CMP_LT_OQ);
    sx[j] = Select8(neg_dy, _mm256_sub_ps(k.zero, dx[j]), dx[j]);
    ay[j] = _mm256_and_ps(dy[j], k.absmask);
    ax[j] = _mm256_and_ps(sx[j], k.absmask);
  }
  LOOKOUT_FOR_N {
    const __m256 mn = _mm256_min_ps(ax[j], ay[j]), mx = _mm256_max_ps(ax[j], ay[j]);
    big[j] = _mm256_cmp_ps(mn, _mm256_mul_ps(k.tan8, mx), _CMP_GT_OQ);
    t[j] = _mm256_div_ps(Select8(big[j], _mm256_sub_ps(mn, mx), mn),
                         Select8(big[j], _mm256_add_ps(mn, mx), _mm256_max_ps(mx, k.tiny)));
  }
  LOOKOUT_FOR_N {
    const __m256 z = _mm256_mul_ps(t[j], t[j]);
    const __m256 poly = Fma8(Fma8(Fma8(k.p0, z, k.p1), z, k.p2), z, k.p3);
    r[j] = _mm256_add_ps(Fma8(_mm256_mul_ps(poly, z), t[j], t[j]), _mm256_and_ps(big[j], k.pi4));
  }
  LOOKOUT_FOR_N {
    r[j] = Select8(_mm256_cmp_ps(ay[j], ax[j], _CMP_GT_OQ), _mm256_sub_ps(k.pi2, r[j]), r[j]);
    r[j] = Select8(_mm256_cmp_ps(sx[j], k.zero, _CMP_LT_OQ), _mm256_sub_ps(k.pi, r[j]), r[j]);
    const __m256 a = _mm256_sub_ps(_mm256_mul_ps(r[j], k.scale), k.half);
    // floor as OpenCV's v_floor: round to nearest, then step down where that went up.
    __m256i b0 = _mm256_cvtps_epi32(a);
    b0 = _mm256_add_epi32(
        b0, _mm256_castps_si256(_mm256_cmp_ps(_mm256_cvtepi32_ps(b0), a, _CMP_GT_OQ)));
    const __m256 frac = _mm256_sub_ps(a, _mm256_cvtepi32_ps(b0));
    b0 = _mm256_add_epi32(b0, _mm256_and_si256(_mm256_cmpgt_epi32(k.izero, b0), k.bins));
    out.b0[j] =
        _mm256_sub_epi32(b0, _mm256_and_si256(_mm256_cmpgt_epi32(b0, k.bins_m1), k.bins));
    out.m0[j] = _mm256_mul_ps(mag[j], _mm256_sub_ps(k.one, frac));
    out.m1[j] = _mm256_mul_ps(mag[j], frac);
  }
  return out;
}

inline float HorizontalSum8(__m256 v) {
  __m128 s = _mm_add_ps(_mm256_castps256_ps128(v), _mm256_extractf128_ps(v, 1));
  s = _mm_add_ps(s, _mm_movehl_ps(s, s));
  s = _mm_add_ss(s, _mm_movehdup_ps(s));
  return _mm_cvtss_f32(s);
}
inline float HorizontalSum4(__m128 s) {
  s = _mm_add_ps(s, _mm_movehl_ps(s, s));
  s = _mm_add_ss(s, _mm_movehdup_ps(s));
  return _mm_cvtss_f32(s);
}

// Half cells (4x4 pixels of an 8-pixel cell; see ComputeCells) from an 8-lane accumulator
// per bin (lane = pixel column of the cell): `top` holds the accumulators after the cell's
// first 4 rows, `all` after its 8. The left half is lanes 0-3, the right lanes 4-7; the
// bottom halves are the whole cell's sums less the top ones (rounding only: half cells
// feed approximated levels, never an exact one).
inline void HalfCellsFromLanes(const float* top, const float* all, int bins, float* top_left,
                               float* bottom_left) {
  for (int b = 0; b < bins; ++b) {
    const __m256 t = _mm256_loadu_ps(top + b * 8), a = _mm256_loadu_ps(all + b * 8);
    const float tl = HorizontalSum4(_mm256_castps256_ps128(t));
    const float tr = HorizontalSum4(_mm256_extractf128_ps(t, 1));
    top_left[b] = tl;
    top_left[bins + b] = tr;
    bottom_left[b] = HorizontalSum4(_mm256_castps256_ps128(a)) - tl;
    bottom_left[bins + b] = HorizontalSum4(_mm256_extractf128_ps(a, 1)) - tr;
  }
}
#endif  // LOOKOUT_HOG_AVX2

#if LOOKOUT_HOG_AVX512
// 16-lane (AVX-512) versions of the 8-lane arithmetic above: the same operations in the
// same order on 16 lanes, with mask registers in place of blend masks, so the votes are
// bit-identical to the 8-lane and 4-lane paths (floor is exact in both: the 8-lane
// round-then-step-down equals a round towards minus infinity).
inline __m512 Fma16(__m512 a, __m512 b, __m512 c) {
#if CV_FMA3
  return _mm512_fmadd_ps(a, b, c);
#else
  return _mm512_add_ps(_mm512_mul_ps(a, b), c);
#endif
}

struct VoteConsts16 {
  __m512 zero = _mm512_setzero_ps(), one = _mm512_set1_ps(1.f);
  __m512 pi = _mm512_set1_ps(kPi), pi2 = _mm512_set1_ps(kPi / 2), pi4 = _mm512_set1_ps(kPi / 4);
  __m512 tan8 = _mm512_set1_ps(0.41421356f), tiny = _mm512_set1_ps(1e-30f);
  __m512 half = _mm512_set1_ps(0.5f);
  __m512 p0 = _mm512_set1_ps(8.05374449538e-2f), p1 = _mm512_set1_ps(-1.38776856032e-1f);
  __m512 p2 = _mm512_set1_ps(1.99777106478e-1f), p3 = _mm512_set1_ps(-3.33329491539e-1f);
  __m512 scale;
  __m512i bins, bins_m1, izero = _mm512_setzero_si512();
  explicit VoteConsts16(int nbins)
      : scale(_mm512_set1_ps(float(nbins) / kPi)),
        bins(_mm512_set1_epi32(nbins)),
        bins_m1(_mm512_set1_epi32(nbins - 1)) {}
};

template <int N>
struct Votes16 {
  __m512i b0[N];
  __m512 m0[N], m1[N];
};

// The votes of pixels x .. x + 16N - 1 (two 8-pixel cells per group); see ComputeVotes8.
template <int N>
inline Votes16<N> ComputeVotes16(const float* const* up, const float* const* mid,
                                 const float* const* down, int channels, int x,
                                 const VoteConsts16& k) {
  __m512 dx[N], dy[N], m2[N];
  LOOKOUT_FOR_N {
    const int xj = x + 16 * j;
    dx[j] = _mm512_sub_ps(_mm512_loadu_ps(mid[0] + xj + 1), _mm512_loadu_ps(mid[0] + xj - 1));
    dy[j] = _mm512_sub_ps(_mm512_loadu_ps(down[0] + xj), _mm512_loadu_ps(up[0] + xj));
    m2[j] = _mm512_add_ps(_mm512_mul_ps(dx[j], dx[j]), _mm512_mul_ps(dy[j], dy[j]));
  }
  for (int c = 1; c < channels; ++c) {
    LOOKOUT_FOR_N {
      const int xj = x + 16 * j;
      const __m512 dxc =
          _mm512_sub_ps(_mm512_loadu_ps(mid[c] + xj + 1), _mm512_loadu_ps(mid[c] + xj - 1));
      const __m512 dyc =
          _mm512_sub_ps(_mm512_loadu_ps(down[c] + xj), _mm512_loadu_ps(up[c] + xj));
      const __m512 m2c = _mm512_add_ps(_mm512_mul_ps(dxc, dxc), _mm512_mul_ps(dyc, dyc));
      const __mmask16 better = _mm512_cmp_ps_mask(m2c, m2[j], _CMP_GT_OQ);
      dx[j] = _mm512_mask_mov_ps(dx[j], better, dxc);
      dy[j] = _mm512_mask_mov_ps(dy[j], better, dyc);
      m2[j] = _mm512_mask_mov_ps(m2[j], better, m2c);
    }
  }
  Votes16<N> out;
  __m512 mag[N], sx[N], ay[N], ax[N], t[N], r[N];
  __mmask16 big[N];
  LOOKOUT_FOR_N {
    mag[j] = _mm512_sqrt_ps(m2[j]);
    const __mmask16 neg_dy = _mm512_cmp_ps_mask(dy[j], k.zero, _CMP_LT_OQ);
    sx[j] = _mm512_mask_mov_ps(dx[j], neg_dy, _mm512_sub_ps(k.zero, dx[j]));
    ay[j] = _mm512_abs_ps(dy[j]);
    ax[j] = _mm512_abs_ps(sx[j]);
  }
  LOOKOUT_FOR_N {
    const __m512 mn = _mm512_min_ps(ax[j], ay[j]), mx = _mm512_max_ps(ax[j], ay[j]);
    big[j] = _mm512_cmp_ps_mask(mn, _mm512_mul_ps(k.tan8, mx), _CMP_GT_OQ);
    t[j] = _mm512_div_ps(_mm512_mask_mov_ps(mn, big[j], _mm512_sub_ps(mn, mx)),
                         _mm512_mask_mov_ps(_mm512_max_ps(mx, k.tiny), big[j], _mm512_add_ps(mn, mx)));
  }
  LOOKOUT_FOR_N {
    const __m512 z = _mm512_mul_ps(t[j], t[j]);
    const __m512 poly = Fma16(Fma16(Fma16(k.p0, z, k.p1), z, k.p2), z, k.p3);
    r[j] = _mm512_add_ps(Fma16(_mm512_mul_ps(poly, z), t[j], t[j]),
                         _mm512_maskz_mov_ps(big[j], k.pi4));
  }
  LOOKOUT_FOR_N {
    r[j] = _mm512_mask_mov_ps(r[j], _mm512_cmp_ps_mask(ay[j], ax[j], _CMP_GT_OQ),
                              _mm512_sub_ps(k.pi2, r[j]));
    r[j] = _mm512_mask_mov_ps(r[j], _mm512_cmp_ps_mask(sx[j], k.zero, _CMP_LT_OQ),
                              _mm512_sub_ps(k.pi, r[j]));
    const __m512 a = _mm512_sub_ps(_mm512_mul_ps(r[j], k.scale), k.half);
    __m512i b0 = _mm512_cvt_roundps_epi32(a, _MM_FROUND_TO_NEG_INF | _MM_FROUND_NO_EXC);
    const __m512 frac = _mm512_sub_ps(a, _mm512_cvtepi32_ps(b0));
    b0 = _mm512_mask_add_epi32(b0, _mm512_cmpgt_epi32_mask(k.izero, b0), b0, k.bins);
    out.b0[j] = _mm512_mask_sub_epi32(b0, _mm512_cmpgt_epi32_mask(b0, k.bins_m1), b0, k.bins);
    out.m0[j] = _mm512_mul_ps(mag[j], _mm512_sub_ps(k.one, frac));
    out.m1[j] = _mm512_mul_ps(mag[j], frac);
  }
  return out;
}
#endif  // LOOKOUT_HOG_AVX512

// Per-pixel votes of one row: the pixel's magnitude split between its two nearest bins.
struct RowVotes {
  std::vector<float> m0, m1;  // magnitude * (1 - frac), magnitude * frac
  std::vector<int> b0, b1;    // the two bins
  explicit RowVotes(int n) : m0(n + 16), m1(n + 16), b0(n + 16), b1(n + 16) {}
};

// Gamma-corrected rows of the image (or of a resized image produced row by row by a
// LinearResize), padded by one reflected pixel on each side so that the [-1, 0, 1]
// derivative needs no test at the borders. kSlots rows are cached, keyed by source row:
// the row-at-a-time loops need y-1, y, y+1, the band loop the 10 rows of a cell band
// (8 rows and one above and below), which never collide in 16 slots. The buffer can come
// from a caller's scratch, so that repeated calls allocate nothing.
class GammaRows {
 public:
  static constexpr int kSlots = 16;
  // Floats of padding after a row: vector loads of the last cells may read past it.
  static constexpr int kPadding = 40;

  GammaRows(const cv::Mat& img, const float* lut, bool gamma, std::vector<float>* buf)
      : img_(&img), lut_(lut), gamma_(gamma), ch_(img.channels()), rows_(img.rows),
        cols_(img.cols), stride_(img.cols + 2 + kPadding), buf_(buf) {
    Init();
  }
  GammaRows(LinearResize* resize, const float* lut, bool gamma, std::vector<float>* buf,
            std::vector<int16_t>* resized_row)
      : resize_(resize), lut_(lut), gamma_(gamma), ch_(resize->channels()),
        rows_(resize->size().height), cols_(resize->size().width),
        stride_(cols_ + 2 + kPadding), buf_(buf), resized_row_(resized_row) {
    resized_row_->resize(size_t(ch_) * (cols_ + 32));
    Init();
  }

  // Pointer to channel c of source row y (reflected), index 0 is pixel x = -1.
  const float* Row(int y, int c) {
    y = Reflect(y, rows_);
    const int slot = y % kSlots;
    if (tag_[slot] != y) Fill(slot, y);
    return buf_->data() + (size_t(slot) * ch_ + c) * stride_;
  }

  // Rows y-1, y and y+1 of each channel, each pointing at pixel x = 0.
  void Neighbours(int y, int channels, const float** up, const float** mid, const float** down) {
    for (int c = 0; c < channels; ++c) {
      up[c] = Row(y - 1, c) + 1;
      mid[c] = Row(y, c) + 1;
      down[c] = Row(y + 1, c) + 1;
    }
  }

 private:
  void Init() {
    const size_t n = size_t(kSlots) * ch_ * stride_;
    // Padding is read (and its lanes discarded), so it must hold finite values: a grown
    // buffer is zeroed, a reused one holds earlier rows.
    if (buf_->size() < n) buf_->assign(n, 0.f);
  }

  static int Reflect(int i, int n) {
    if (n == 1) return 0;
    if (i < 0) return -i;
    if (i >= n) return 2 * (n - 1) - i;
    return i;
  }

  void Fill(int slot, int y) {
    const int w = cols_;
    float* d[3];
    for (int c = 0; c < ch_; ++c) d[c] = buf_->data() + (size_t(slot) * ch_ + c) * stride_ + 1;
    if (resize_) {
      int16_t* r[3];
      for (int c = 0; c < ch_; ++c) r[c] = resized_row_->data() + size_t(c) * (cols_ + 32);
      resize_->Row(y, r);
      for (int c = 0; c < ch_; ++c) {
        int x = 0;
#if LOOKOUT_HOG_AVX2
        for (; x + 16 <= w; x += 16)
          Store16From16(d[c] + x, _mm256_loadu_si256(reinterpret_cast<const __m256i*>(r[c] + x)));
#endif
        for (; x < w; ++x) d[c][x] = lut_[r[c][x]];
      }
    } else {
      const uchar* src = img_->ptr<uchar>(y);
      int x0 = 0;
#if LOOKOUT_HOG_AVX2
      // sqrtf is correctly rounded, so the vector square root of the converted pixel
      // equals the LUT entry std::sqrt(float(i)) exactly, and costs less than the table
      // look-ups.
      if (ch_ == 1) {
        for (; x0 + 16 <= w; x0 += 16) {
          const __m128i v = _mm_loadu_si128(reinterpret_cast<const __m128i*>(src + x0));
          Store16(d[0] + x0, v);
        }
      } else {
        for (; x0 + 16 <= w; x0 += 16) {
          cv::v_uint8x16 b, g, r;
          cv::v_load_deinterleave(src + 3 * x0, b, g, r);
          Store16(d[0] + x0, b.val);
          Store16(d[1] + x0, g.val);
          Store16(d[2] + x0, r.val);
        }
      }
#endif
      for (int c = 0; c < ch_; ++c)
        for (int x = x0; x < w; ++x) d[c][x] = lut_[src[x * ch_ + c]];
    }
    for (int c = 0; c < ch_; ++c) {
      float* dst = d[c] - 1;
      dst[0] = dst[w > 1 ? 2 : 1];
      dst[w + 1] = dst[w > 1 ? w - 1 : w];
    }
    tag_[slot] = y;
  }

#if LOOKOUT_HOG_AVX2
  // 16 bytes -> 16 floats (square-rooted when gamma is on).
  void Store16(float* dst, __m128i v) const {
    StoreFloats(dst, _mm256_cvtepi32_ps(_mm256_cvtepu8_epi32(v)),
                _mm256_cvtepi32_ps(_mm256_cvtepu8_epi32(_mm_srli_si128(v, 8))));
  }
  // 16 values 0..255 in 16 bits -> 16 floats (likewise).
  void Store16From16(float* dst, __m256i v) const {
    StoreFloats(dst, _mm256_cvtepi32_ps(_mm256_cvtepi16_epi32(_mm256_castsi256_si128(v))),
                _mm256_cvtepi32_ps(_mm256_cvtepi16_epi32(_mm256_extracti128_si256(v, 1))));
  }
  void StoreFloats(float* dst, __m256 lo, __m256 hi) const {
    if (gamma_) lo = _mm256_sqrt_ps(lo), hi = _mm256_sqrt_ps(hi);
    _mm256_storeu_ps(dst, lo);
    _mm256_storeu_ps(dst + 8, hi);
  }
#endif

  const cv::Mat* img_ = nullptr;
  LinearResize* resize_ = nullptr;
  const float* lut_;
  [[maybe_unused]] bool gamma_;  // read by the vector paths only
  int ch_, rows_, cols_;
  int stride_;
  int tag_[kSlots] = {-1, -1, -1, -1, -1, -1, -1, -1, -1, -1, -1, -1, -1, -1, -1, -1};
  std::vector<float>* buf_;
  std::vector<int16_t>* resized_row_ = nullptr;
};


// Computes the votes of pixels x0 .. x0+n-1 of row y. Vectorised with OpenCV's
// universal intrinsics; the orientation comes from a rational-polynomial arctangent
// (range reduction to |t| <= tan(pi/8), error below 1e-6 rad), not from atan2.
void ComputeRowVotes(GammaRows& rows, int channels, int y, int x0, int n, int bins,
                     RowVotes* out) {
  const float* up[3];
  const float* mid[3];
  const float* down[3];
  rows.Neighbours(y, channels, up, mid, down);
  const float bin_scale = float(bins) / kPi;
  int i = 0;
#if LOOKOUT_HOG_AVX2
  {
    const VoteConsts8 k(bins);
    auto store = [&](const auto& v, int j, int at) {
      __m256i b1 = _mm256_add_epi32(v.b0[j], k.ione);
      b1 = _mm256_andnot_si256(_mm256_cmpgt_epi32(b1, k.bins_m1), b1);
      _mm256_storeu_ps(out->m0.data() + at, v.m0[j]);
      _mm256_storeu_ps(out->m1.data() + at, v.m1[j]);
      _mm256_storeu_si256(reinterpret_cast<__m256i*>(out->b0.data() + at), v.b0[j]);
      _mm256_storeu_si256(reinterpret_cast<__m256i*>(out->b1.data() + at), b1);
    };
    for (; i + 16 <= n; i += 16) {
      const Votes8<2> v = ComputeVotes8<2>(up, mid, down, channels, x0 + i, k);
      store(v, 0, i);
      store(v, 1, i + 8);
    }
    for (; i + 8 <= n; i += 8) store(ComputeVotes8<1>(up, mid, down, channels, x0 + i, k), 0, i);
  }
#endif
#if CV_SIMD
  const int vl = cv::v_float32::nlanes;
  const cv::v_float32 vzero = cv::vx_setzero_f32(), vone = cv::vx_setall_f32(1.f);
  const cv::v_float32 vpi = cv::vx_setall_f32(kPi), vpi2 = cv::vx_setall_f32(kPi / 2);
  const cv::v_float32 vpi4 = cv::vx_setall_f32(kPi / 4);
  const cv::v_float32 vtan8 = cv::vx_setall_f32(0.41421356f);
  const cv::v_float32 vtiny = cv::vx_setall_f32(1e-30f);
  const cv::v_float32 vscale = cv::vx_setall_f32(bin_scale), vhalf = cv::vx_setall_f32(0.5f);
  const cv::v_float32 p0 = cv::vx_setall_f32(8.05374449538e-2f);
  const cv::v_float32 p1 = cv::vx_setall_f32(-1.38776856032e-1f);
  const cv::v_float32 p2 = cv::vx_setall_f32(1.99777106478e-1f);
  const cv::v_float32 p3 = cv::vx_setall_f32(-3.33329491539e-1f);
  const cv::v_int32 vbins = cv::vx_setall_s32(bins), vizero = cv::vx_setzero_s32();
  const cv::v_int32 vione = cv::vx_setall_s32(1);
  for (; i + vl <= n; i += vl) {
    const int x = x0 + i;
    // Colour: the channel of largest squared magnitude, the first of B, G, R on ties.
    cv::v_float32 dx = cv::vx_load(mid[0] + x + 1) - cv::vx_load(mid[0] + x - 1);
    cv::v_float32 dy = cv::vx_load(down[0] + x) - cv::vx_load(up[0] + x);
    cv::v_float32 m2 = dx * dx + dy * dy;
    for (int c = 1; c < channels; ++c) {
      const cv::v_float32 dxc = cv::vx_load(mid[c] + x + 1) - cv::vx_load(mid[c] + x - 1);
      const cv::v_float32 dyc = cv::vx_load(down[c] + x) - cv::vx_load(up[c] + x);
      const cv::v_float32 m2c = dxc * dxc + dyc * dyc;
      const cv::v_float32 better = m2c > m2;
      dx = cv::v_select(better, dxc, dx);
      dy = cv::v_select(better, dyc, dy);
      m2 = cv::v_select(better, m2c, m2);
    }
    const cv::v_float32 mag = cv::v_sqrt(m2);
    // Unsigned orientation: reflect (dx, dy) into the upper half plane.
    const cv::v_float32 neg_dy = dy < vzero;
    const cv::v_float32 sx = cv::v_select(neg_dy, vzero - dx, dx);
    const cv::v_float32 ay = cv::v_abs(dy), ax = cv::v_abs(sx);
    const cv::v_float32 mn = cv::v_min(ax, ay), mx = cv::v_max(ax, ay);
    // One division: where mn / mx > tan(pi/8), t = (mn - mx) / (mn + mx), which is
    // tan(atan(mn / mx) - pi/4).
    const cv::v_float32 big = mn > vtan8 * mx;
    const cv::v_float32 t = cv::v_select(big, mn - mx, mn) /
                            cv::v_select(big, mn + mx, cv::v_max(mx, vtiny));
    const cv::v_float32 z = t * t;
    const cv::v_float32 poly = cv::v_fma(cv::v_fma(cv::v_fma(p0, z, p1), z, p2), z, p3);
    cv::v_float32 r = cv::v_fma(poly * z, t, t) + (big & vpi4);
    r = cv::v_select(ay > ax, vpi2 - r, r);
    r = cv::v_select(sx < vzero, vpi - r, r);
    const cv::v_float32 a = r * vscale - vhalf;
    cv::v_int32 b0 = cv::v_floor(a);
    const cv::v_float32 frac = a - cv::v_cvt_f32(b0);
    b0 = cv::v_select(b0 < vizero, b0 + vbins, b0);
    b0 = cv::v_select(b0 >= vbins, b0 - vbins, b0);
    cv::v_int32 b1 = b0 + vione;
    b1 = cv::v_select(b1 >= vbins, vizero, b1);
    cv::v_store(out->m0.data() + i, mag * (vone - frac));
    cv::v_store(out->m1.data() + i, mag * frac);
    cv::v_store(out->b0.data() + i, b0);
    cv::v_store(out->b1.data() + i, b1);
  }
#endif
  for (; i < n; ++i) {
    const int x = x0 + i;
    float dx = mid[0][x + 1] - mid[0][x - 1], dy = down[0][x] - up[0][x];
    float m2 = dx * dx + dy * dy;
    for (int c = 1; c < channels; ++c) {
      const float dxc = mid[c][x + 1] - mid[c][x - 1], dyc = down[c][x] - up[c][x];
      const float m2c = dxc * dxc + dyc * dyc;
      if (m2c > m2) dx = dxc, dy = dyc, m2 = m2c;
    }
    const float mag = std::sqrt(m2);
    float theta = std::atan2(dy, dx);
    if (theta < 0) theta += kPi;
    if (theta >= kPi) theta -= kPi;
    const float a = theta * bin_scale - 0.5f;
    int b0 = int(std::floor(a));
    const float frac = a - float(b0);
    if (b0 < 0) b0 += bins;
    if (b0 >= bins) b0 -= bins;
    const int b1 = b0 + 1 >= bins ? 0 : b0 + 1;
    out->m0[i] = mag * (1.f - frac);
    out->m1[i] = mag * frac;
    out->b0[i] = b0;
    out->b1[i] = b1;
  }
}

#if LOOKOUT_HOG_AVX2
// Cell histograms for 8-pixel cells, one 8-lane vector per cell row: each cell keeps one
// accumulator vector per bin (lane = column in the cell) over the 8 rows of its band, and
// is reduced horizontally once per cell, instead of a scalar scatter per pixel. Since the
// second bin is b0 + 1 mod bins, the mask b0 == k serves the first vote into bin k and the
// second vote into bin k + 1. Sums differ from the pixel-order scalar sums only by
// rounding (well inside the 1e-5 tolerance against the reference, tested).
// Adds N cells' votes (8 lanes each) to their per-bin accumulators `a` (bins x 8 floats
// per cell, cells consecutive).
template <int N>
inline void AddCellVotes(const Votes8<N>& v, const VoteConsts8& k, int bins, float* a) {
  LOOKOUT_FOR_N {
    float* aj = a + j * bins * 8;
    // Bin 0 takes the second vote of the pixels whose first bin is bins - 1.
    __m256 prev = _mm256_castsi256_ps(_mm256_cmpeq_epi32(v.b0[j], k.bins_m1));
    for (int b = 0; b < bins; ++b) {
      const __m256 is_b = _mm256_castsi256_ps(_mm256_cmpeq_epi32(v.b0[j], _mm256_set1_epi32(b)));
      const __m256 votes =
          _mm256_add_ps(_mm256_and_ps(is_b, v.m0[j]), _mm256_and_ps(prev, v.m1[j]));
      _mm256_storeu_ps(aj + b * 8, _mm256_add_ps(_mm256_loadu_ps(aj + b * 8), votes));
      prev = is_b;
    }
  }
}

// Cells computed side by side in the dense loop. Measured on a 572x434 colour frame
// (thread CPU, grid accumulation only): 1 -> 1.6 ms, 2 -> 1.15 ms, 4 -> 1.0 ms, 8 -> 1.0 ms
// (8 spills registers).
constexpr int kGroups = 4;

// kBins > 0 fixes the bin count at compile time (the loop over bins unrolls, the bin
// constants stay in registers); kBins == 0 takes it from `bins`.
template <int kBins>
void AccumulateCells8(GammaRows& rows, int channels, cv::Point origin, int cells_x,
                      int cells_y, int bins, float* cells, float* half) {
  if (kBins > 0) bins = kBins;
  const VoteConsts8 k(bins);
  std::vector<float> acc(size_t(cells_x) * bins * 8);  // per cell, per bin, 8 lanes
  std::vector<float> top(half ? acc.size() : 0);       // acc after the first 4 rows
  for (int cy = 0; cy < cells_y; ++cy) {
    std::fill(acc.begin(), acc.end(), 0.f);
    for (int r = 0; r < 8; ++r) {
      if (half && r == 4) std::copy(acc.begin(), acc.end(), top.begin());
      const int y = origin.y + cy * 8 + r;
      const float* up[3];
      const float* mid[3];
      const float* down[3];
      rows.Neighbours(y, channels, up, mid, down);
      int cx = 0;
      for (; cx + kGroups <= cells_x; cx += kGroups)
        AddCellVotes<kGroups>(
            ComputeVotes8<kGroups>(up, mid, down, channels, origin.x + cx * 8, k), k, bins,
            acc.data() + size_t(cx) * bins * 8);
      for (; cx < cells_x; ++cx)
        AddCellVotes<1>(ComputeVotes8<1>(up, mid, down, channels, origin.x + cx * 8, k), k,
                        bins, acc.data() + size_t(cx) * bins * 8);
    }
    float* h = cells + size_t(cy) * cells_x * bins;
    for (size_t j = 0; j < size_t(cells_x) * bins; ++j)
      h[j] = HorizontalSum8(_mm256_loadu_ps(acc.data() + j * 8));
    if (half) {
      float* h0 = half + size_t(2 * cy) * 2 * cells_x * bins;
      float* h1 = h0 + size_t(2 * cells_x) * bins;
      for (int cx = 0; cx < cells_x; ++cx)
        HalfCellsFromLanes(top.data() + size_t(cx) * bins * 8, acc.data() + size_t(cx) * bins * 8,
                           bins, h0 + size_t(2 * cx) * bins, h1 + size_t(2 * cx) * bins);
    }
  }
}
#endif  // LOOKOUT_HOG_AVX2

#if LOOKOUT_HOG_AVX512
// Cell histograms for 8-pixel cells and kBins bins, 16 lanes: a strip of 2N cells (N
// vectors of two cells each) is taken down its cell band's 8 rows with the per-bin
// accumulators held in registers (2N x kBins of the 32 vector registers), instead of
// loading and storing them per row as the 8-lane path must. A lane adds, for bin b, m0
// where its first bin is b and m1 where its first bin is b - 1: never both (kBins >= 2),
// so two masked adds give exactly the 8-lane path's acc + (is_b & m0) + (prev & m1), in
// the same row order, and the per-cell reduction is the same HorizontalSum8: the
// histograms are bit-identical to the 8-lane path's.
// band[i][c]: row y0 - 1 + i of channel c at pixel 0 (i = 0..9), looked up once per band.
// Each vector's four quarter sums (lanes 4q..4q+3), bin by bin: q[b * 4 + quarter].
template <int kBins>
inline void QuarterSums(const __m512* v, float* q) {
  for (int b = 0; b < kBins; ++b) {
    __m512 x = _mm512_add_ps(v[b], _mm512_permute_ps(v[b], 0xB1));  // pairs
    x = _mm512_add_ps(x, _mm512_permute_ps(x, 0x4E));                // quads
    _mm512_mask_compressstoreu_ps(q + b * 4, 0x1111, x);
  }
}

// `half`, when not null: the strip's half cells (see ComputeCells), the top row at half,
// the bottom one at half + half_row floats; 4N half cells per row.
template <int kBins, int N>
inline void AccumulateStrip16(const float* const (*band)[3], int channels, int x,
                              const VoteConsts16& k, float* h, float* half = nullptr,
                              size_t half_row = 0) {
  static_assert(kBins >= 2);
  __m512 acc[N][kBins];
  alignas(64) float top[N][kBins * 4];
  LOOKOUT_FOR_N for (int b = 0; b < kBins; ++b) acc[j][b] = _mm512_setzero_ps();
  for (int r = 0; r < 8; ++r) {
    if (half && r == 4) LOOKOUT_FOR_N QuarterSums<kBins>(acc[j], top[j]);
    const Votes16<N> v = ComputeVotes16<N>(band[r], band[r + 1], band[r + 2], channels, x, k);
    LOOKOUT_FOR_N {
      __mmask16 prev = _mm512_cmpeq_epi32_mask(v.b0[j], k.bins_m1);
      for (int b = 0; b < kBins; ++b) {
        const __mmask16 is_b = _mm512_cmpeq_epi32_mask(v.b0[j], _mm512_set1_epi32(b));
        acc[j][b] = _mm512_mask_add_ps(acc[j][b], is_b, acc[j][b], v.m0[j]);
        acc[j][b] = _mm512_mask_add_ps(acc[j][b], prev, acc[j][b], v.m1[j]);
        prev = is_b;
      }
    }
  }
  // Cells 2j and 2j + 1 of the strip: the low and the high 8 lanes.
  LOOKOUT_FOR_N for (int b = 0; b < kBins; ++b) {
    h[(2 * j) * kBins + b] = HorizontalSum8(_mm512_castps512_ps256(acc[j][b]));
    h[(2 * j + 1) * kBins + b] = HorizontalSum8(_mm256_castpd_ps(_mm512_extractf64x4_pd(_mm512_castps_pd(acc[j][b]), 1)));
  }
  if (!half) return;
  LOOKOUT_FOR_N {
    alignas(64) float all[kBins * 4];
    QuarterSums<kBins>(acc[j], all);
    for (int q = 0; q < 4; ++q)
      for (int b = 0; b < kBins; ++b) {
        const float t = top[j][b * 4 + q];
        half[size_t(4 * j + q) * kBins + b] = t;
        half[half_row + size_t(4 * j + q) * kBins + b] = all[b * 4 + q] - t;
      }
  }
}

// Strips of 4 cells (2 vectors): measured against 2 cells (1 vector) below.
constexpr int kStripVectors = 2;

template <int kBins>
void AccumulateCells16(GammaRows& rows, int channels, cv::Point origin, int cells_x,
                       int cells_y, float* cells, float* half) {
  const VoteConsts16 k(kBins);
  const VoteConsts8 k8(kBins);
  const size_t half_row = size_t(2 * cells_x) * kBins;
  float tail[kBins * 8], tail_top[kBins * 8];
  for (int cy = 0; cy < cells_y; ++cy) {
    const int y0 = origin.y + cy * 8;
    // The band's 10 rows all stay cached (GammaRows::kSlots), so their pointers hold.
    const float* band[10][3] = {};
    for (int i = 0; i < 10; ++i)
      for (int c = 0; c < channels; ++c) band[i][c] = rows.Row(y0 - 1 + i, c) + 1;
    float* h = cells + size_t(cy) * cells_x * kBins;
    float* hh = half ? half + size_t(2 * cy) * half_row : nullptr;
    auto half_at = [&](int c) { return hh ? hh + size_t(2 * c) * kBins : nullptr; };
    int cx = 0;
    for (; cx + 2 * kStripVectors <= cells_x; cx += 2 * kStripVectors)
      AccumulateStrip16<kBins, kStripVectors>(band, channels, origin.x + cx * 8, k,
                                              h + size_t(cx) * kBins, half_at(cx), half_row);
    for (; cx + 2 <= cells_x; cx += 2)
      AccumulateStrip16<kBins, 1>(band, channels, origin.x + cx * 8, k, h + size_t(cx) * kBins,
                                  half_at(cx), half_row);
    if (cx < cells_x) {  // one cell left: the 8-lane path (the same values)
      std::fill(tail, tail + kBins * 8, 0.f);
      for (int r = 0; r < 8; ++r) {
        if (hh && r == 4) std::copy(tail, tail + kBins * 8, tail_top);
        AddCellVotes<1>(ComputeVotes8<1>(band[r], band[r + 1], band[r + 2], channels,
                                         origin.x + cx * 8, k8),
                        k8, kBins, tail);
      }
      for (int b = 0; b < kBins; ++b) h[size_t(cx) * kBins + b] = HorizontalSum8(_mm256_loadu_ps(tail + b * 8));
      if (hh) HalfCellsFromLanes(tail_top, tail, kBins, half_at(cx), half_at(cx) + half_row);
    }
  }
}
#endif  // LOOKOUT_HOG_AVX512

// L2-Hys with cv::HOGDescriptor's constants: v / (|v| + 0.1 n), clip, v / (|v| + 1e-3).
#if LOOKOUT_HOG_AVX2
// N blocks side by side (each chain sum -> sqrt -> divide -> clip -> sum is latency-bound
// on its own); 8 lanes, so the sums add in another order than the scalar loop: rounding
// only. Every block gets the same operations whatever N is.
template <int N>
void NormalizeL2HysN(float* const* v, int n, float clip) {
  const int n8 = n & ~7;
  __m256 s8[N];
  float sum[N], scale[N];
  LOOKOUT_FOR_N s8[j] = _mm256_setzero_ps();
  for (int k = 0; k < n8; k += 8)
    LOOKOUT_FOR_N {
      const __m256 x = _mm256_loadu_ps(v[j] + k);
      s8[j] = _mm256_add_ps(s8[j], _mm256_mul_ps(x, x));
    }
  LOOKOUT_FOR_N {
    sum[j] = HorizontalSum8(s8[j]);
    for (int k = n8; k < n; ++k) sum[j] += v[j][k] * v[j][k];
    scale[j] = 1.f / (std::sqrt(sum[j]) + 0.1f * float(n));
    s8[j] = _mm256_setzero_ps();
  }
  const __m256 cl = _mm256_set1_ps(clip);
  for (int k = 0; k < n8; k += 8)
    LOOKOUT_FOR_N {
      const __m256 x =
          _mm256_min_ps(_mm256_mul_ps(_mm256_loadu_ps(v[j] + k), _mm256_set1_ps(scale[j])), cl);
      _mm256_storeu_ps(v[j] + k, x);
      s8[j] = _mm256_add_ps(s8[j], _mm256_mul_ps(x, x));
    }
  LOOKOUT_FOR_N {
    sum[j] = HorizontalSum8(s8[j]);
    for (int k = n8; k < n; ++k) {
      v[j][k] = std::min(v[j][k] * scale[j], clip);
      sum[j] += v[j][k] * v[j][k];
    }
    scale[j] = 1.f / (std::sqrt(sum[j]) + 1e-3f);
  }
  for (int k = 0; k < n8; k += 8)
    LOOKOUT_FOR_N _mm256_storeu_ps(
        v[j] + k, _mm256_mul_ps(_mm256_loadu_ps(v[j] + k), _mm256_set1_ps(scale[j])));
  LOOKOUT_FOR_N for (int k = n8; k < n; ++k) v[j][k] *= scale[j];
}

void NormalizeL2Hys(float* v, int n, float clip) { NormalizeL2HysN<1>(&v, n, clip); }
#else
void NormalizeL2Hys(float* v, int n, float clip) {
  float sum = 0.f;
  for (int k = 0; k < n; ++k) sum += v[k] * v[k];
  float scale = 1.f / (std::sqrt(sum) + 0.1f * float(n));
  sum = 0.f;
  for (int k = 0; k < n; ++k) {
    v[k] = std::min(v[k] * scale, clip);
    sum += v[k] * v[k];
  }
  scale = 1.f / (std::sqrt(sum) + 1e-3f);
  for (int k = 0; k < n; ++k) v[k] *= scale;
}
#endif

// The rows a job reads: the image's, or the resized image's produced by its LinearResize.
GammaRows MakeRows(const detail::GridJob& job) {
  if (job.resize)
    return GammaRows(job.resize, job.lut, job.gamma, job.gamma_rows, job.resized_row);
  return GammaRows(*job.image, job.lut, job.gamma, job.gamma_rows);
}

// Raw cell histograms (cells_y x cells_x x bins) of a job without spatial interpolation
// or Gaussian weights: each pixel votes into its own cell. Every vector path writes every
// cell; the row-at-a-time one adds, so it starts from zeros.
//
// `half`, when not null (cell_size even): also the half cells, (cell_size / 2)^2 pixels
// each, 2 cells_y rows of 2 cells_x, the same bins: what approximated pyramid levels
// resample (image_pyramid.cc). The cells themselves are the same values either way.
void ComputeCells(const detail::GridJob& job, float* cells, float* half) {
  const HogOptions& o = *job.options;
  const int cs = o.cell_size, bins = o.bins, channels = job.channels;
  const int cells_x = job.cells_x, cells_y = job.cells_y;
  const cv::Point origin = job.origin;
  GammaRows rows = MakeRows(job);
#if LOOKOUT_HOG_AVX512
  if (cs == 8 && bins == 9) {
    AccumulateCells16<9>(rows, channels, origin, cells_x, cells_y, cells, half);
    return;
  }
#endif
#if LOOKOUT_HOG_AVX2
  if (cs == 8) {
    if (bins == 9)
      AccumulateCells8<9>(rows, channels, origin, cells_x, cells_y, bins, cells, half);
    else
      AccumulateCells8<0>(rows, channels, origin, cells_x, cells_y, bins, cells, half);
    return;
  }
#endif
  const int width = cells_x * cs, height = cells_y * cs, hs = cs / 2;
  std::fill(cells, cells + size_t(cells_x) * cells_y * bins, 0.f);
  if (half) std::fill(half, half + size_t(4) * cells_x * cells_y * bins, 0.f);
  RowVotes votes(width);
  for (int yy = 0; yy < height; ++yy) {
    ComputeRowVotes(rows, channels, origin.y + yy, origin.x, width, bins, &votes);
    float* hrow = cells + size_t(yy / cs) * cells_x * bins;
    for (int cx = 0, i = 0; cx < cells_x; ++cx) {
      float* h = hrow + size_t(cx) * bins;
      for (int k = 0; k < cs; ++k, ++i) {
        h[votes.b0[i]] += votes.m0[i];
        h[votes.b1[i]] += votes.m1[i];
      }
    }
    if (!half) continue;
    float* frow = half + size_t(yy / hs) * 2 * cells_x * bins;
    for (int i = 0; i < width; ++i) {
      float* f = frow + size_t(i / hs) * bins;
      f[votes.b0[i]] += votes.m0[i];
      f[votes.b1[i]] += votes.m1[i];
    }
  }
}

// The L2-Hys-normalised blocks (hog_grid.h's layout) of raw cell histograms.
void NormalizeBlocks(const float* cells, int cells_x, int cells_y, int nc, int bins, float clip,
                     float* out) {
  const int blocks_x = cells_x - nc + 1, blocks_y = cells_y - nc + 1, bs = nc * nc * bins;
  auto copy_block = [&](int bx, int by) {
    float* dst = out + (size_t(by) * blocks_x + bx) * bs;
    for (int ci = 0; ci < nc; ++ci)
      for (int cj = 0; cj < nc; ++cj)
        std::memcpy(dst + (ci * nc + cj) * bins,
                    cells + (size_t(by + cj) * cells_x + bx + ci) * bins, sizeof(float) * bins);
    return dst;
  };
  for (int by = 0; by < blocks_y; ++by) {
    int bx = 0;
#if LOOKOUT_HOG_AVX2
    for (; bx + 4 <= blocks_x; bx += 4) {
      float* const dst[4] = {copy_block(bx, by), copy_block(bx + 1, by), copy_block(bx + 2, by),
                             copy_block(bx + 3, by)};
      NormalizeL2HysN<4>(dst, bs, clip);
    }
#endif
    for (; bx < blocks_x; ++bx) NormalizeL2Hys(copy_block(bx, by), bs, clip);
  }
}

void ComputeGrid(const detail::GridJob& job) {
  const HogOptions& o = *job.options;
  const int cs = o.cell_size, nc = o.block_cells, bins = o.bins, channels = job.channels;
  const int cells_x = job.cells_x, cells_y = job.cells_y;
  if (!o.spatial_interpolation && !o.gaussian_block_weight) {
    std::vector<float>& cells = *job.cells;
    cells.resize(size_t(cells_x) * cells_y * bins);
    ComputeCells(job, cells.data(), nullptr);
    NormalizeBlocks(cells.data(), cells_x, cells_y, nc, bins, o.l2hys_clip, job.out);
    return;
  }
  // Trilinear and/or Gaussian voting depends on the pixel's place in each block, so
  // keep every pixel's votes and build each block from its own pixels (as OpenCV's
  // HOGCache does), through the per-block-pixel table built in the constructor.
  GammaRows rows = MakeRows(job);
  const cv::Point origin = job.origin;
  const int width = cells_x * cs, height = cells_y * cs;
  const int blocks_x = cells_x - nc + 1, blocks_y = cells_y - nc + 1;
  const int bs = o.BlockHistogramSize();
  std::vector<float> m0(size_t(width) * height), m1(size_t(width) * height);
  std::vector<uint8_t> b0(size_t(width) * height), b1(size_t(width) * height);
  RowVotes votes(width);
  for (int yy = 0; yy < height; ++yy) {
    ComputeRowVotes(rows, channels, origin.y + yy, origin.x, width, bins, &votes);
    const size_t base = size_t(yy) * width;
    std::copy_n(votes.m0.begin(), width, m0.begin() + base);
    std::copy_n(votes.m1.begin(), width, m1.begin() + base);
    for (int i = 0; i < width; ++i) {
      b0[base + i] = uint8_t(votes.b0[i]);
      b1[base + i] = uint8_t(votes.b1[i]);
    }
  }
  const int block = o.BlockSide();
  for (int by = 0; by < blocks_y; ++by)
    for (int bx = 0; bx < blocks_x; ++bx) {
      float* dst = job.out + (size_t(by) * blocks_x + bx) * bs;
      std::fill(dst, dst + bs, 0.f);
      for (int i = 0; i < block; ++i) {
        const size_t row = size_t(by * cs + i) * width + bx * cs;
        const detail::BlockPixelVote* pv = job.block_votes + size_t(i) * block;
        for (int j = 0; j < block; ++j) {
          const size_t p = row + j;
          for (int k = 0; k < 4; ++k) {
            const float w = pv[j].weight[k];
            if (w == 0.f) continue;
            float* h = dst + pv[j].cell[k] * bins;
            h[b0[p]] += m0[p] * w;
            h[b1[p]] += m1[p] * w;
          }
        }
      }
      NormalizeL2Hys(dst, bs, o.l2hys_clip);
    }
}

// Raw cell histograms of a whole image from its top-left pixel, row by row (pictures).
void CellHistograms(const cv::Mat& image, const float* lut, bool gamma, int cs, int bins,
                    cv::Mat* cells) {
  const int cells_x = cells->cols / bins, cells_y = cells->rows;
  std::vector<float> buf;
  GammaRows rows(image, lut, gamma, &buf);
  RowVotes votes(cells_x * cs);
  for (int y = 0; y < cells_y * cs; ++y) {
    ComputeRowVotes(rows, image.channels(), y, 0, cells_x * cs, bins, &votes);
    float* hrow = cells->ptr<float>(y / cs);
    for (int i = 0; i < cells_x * cs; ++i) {
      float* h = hrow + (i / cs) * bins;
      h[votes.b0[i]] += votes.m0[i];
      h[votes.b1[i]] += votes.m1[i];
    }
  }
}

constexpr detail::HogKernels kKernels = {&ComputeGrid, &ComputeCells, &NormalizeBlocks,
                                         &CellHistograms};
