#pragma once
// The first pass of the pair loop: sweep listed partners, keep the touching ones in a batch of
// contiguous arrays for the law, and reset the springs of the others.
//
// About half of the listed pairs touch, at random, so the sweep is branch-free: every entry is
// written at position n and n advances only for a touching pair. The pass visits every listed
// pair (the law only the touching ones), which made it the largest part of a stiff flowing
// step (64% of the pair loop on the stiff paper scene, docs/performance.md). It runs over the
// slots of several rows at once (owner[k] is slot k's row), four slots per AVX2 step: each
// slot's two packed records (x, y, z, a; one 32-byte load each) give (dx, dy, dz, a_i + a_j),
// four of those are transposed into vectors, and the touching lanes are compacted to the batch
// with a permutation from a table. The arithmetic is the scalar sweep's, operation for
// operation (the same minimum image, the same fused squared distance), so both give the same
// batch bit for bit, and the scalar one finishes the slots that do not fill a vector. On
// AVX-512 hosts the same sweep runs eight slots per step first (the records transposed into
// 512-bit vectors, the touching lanes compacted by the masked compress), the AVX2 one takes a
// remaining four. (An earlier AVX-512 version with gathers of the partners' five arrays was
// 5-10% slower than the scalar sweep on AMD Zen 5; the packed records replace those gathers.)
#include "sift/dem/box.hpp"
#include "sift/dem/contact/pair_table.hpp"

#if defined(__AVX2__) && defined(__FMA__)
#include <immintrin.h>
#define SIFT_TOUCHING_AVX2 1
#endif

namespace sift::dem {

// The touching contacts of a few rows, as contiguous arrays. The pair loop fills a batch with
// whole rows of at most capacity slots in all. The squared distance is not kept: the law's loop
// recomputes it from (dx, dy, dz) with squared_distance, bit for bit, for one store less.
struct ContactBatch {
  static constexpr int capacity = 256;
  int n = 0;
  alignas(64) int i[capacity], j[capacity], k[capacity], type[capacity];
  alignas(64) double dx[capacity], dy[capacity], dz[capacity];
  alignas(64) double sx[capacity], sy[capacity], sz[capacity];  // springs, zero where just made
};

// Inputs of the sweep: positions and radii of all particles (the partner may be a base
// particle) as packed records p4[4 m .. 4 m + 3] = (x, y, z, a), 32-byte aligned; species; the
// box.
struct TouchingInputs {
  const double* p4;
  const int* s;
  double length, width;
};

namespace detail {

// One slot of the sweep (the scalar form; the vector form does the same per lane).
inline void append_touching_slot(const TouchingInputs& in, int k, int i, int j, double* xi_x,
                                 double* xi_y, double* xi_z, unsigned char* on, ContactBatch& b) {
  const double* __restrict pi = in.p4 + 4 * static_cast<long>(i);
  const double* __restrict pj = in.p4 + 4 * static_cast<long>(j);
  const double dx = Box::nearest(pi[0] - pj[0], in.length);
  const double dy = Box::nearest(pi[1] - pj[1], in.width);
  const double dz = pi[2] - pj[2];
  const double r2 = squared_distance(dx, dy, dz);
  const double sum = pi[3] + pj[3];
  const bool touch = r2 < sum * sum;
  const double keep = touch ? 1.0 : 0.0;
  const double hx = xi_x[k] * keep, hy = xi_y[k] * keep, hz = xi_z[k] * keep;
  xi_x[k] = hx;
  xi_y[k] = hy;
  xi_z[k] = hz;
  if (on) on[k] = touch;
  const int n = b.n;
  b.i[n] = i, b.j[n] = j, b.k[n] = k, b.type[n] = in.s[i] * n_species + in.s[j];
  b.dx[n] = dx, b.dy[n] = dy, b.dz[n] = dz;
  b.sx[n] = hx, b.sy[n] = hy, b.sz[n] = hz;
  b.n = n + touch;
}

#ifdef SIFT_TOUCHING_AVX2
// For each 4-bit mask of touching lanes, the permutation that moves those lanes to the front, in
// lane order: as 32-bit indices of 64-bit lanes (vpermps on doubles) and of 32-bit lanes.
struct CompressTables {
  alignas(32) int wide[16][8];
  alignas(16) int narrow[16][4];
  constexpr CompressTables() : wide{}, narrow{} {
    for (int m = 0; m < 16; ++m) {
      int n = 0;
      for (int lane = 0; lane < 4; ++lane)
        if (m & (1 << lane)) {
          wide[m][2 * n] = 2 * lane, wide[m][2 * n + 1] = 2 * lane + 1;
          narrow[m][n] = lane;
          ++n;
        }
    }
  }
};
inline constexpr CompressTables compress_tables{};

// (a_l, b_l, c_l, d_l) for each lane l of the four inputs.
inline void transpose4(__m256d a, __m256d b, __m256d c, __m256d d, __m256d out[4]) {
  const __m256d t0 = _mm256_unpacklo_pd(a, b), t1 = _mm256_unpackhi_pd(a, b);
  const __m256d t2 = _mm256_unpacklo_pd(c, d), t3 = _mm256_unpackhi_pd(c, d);
  out[0] = _mm256_permute2f128_pd(t0, t2, 0x20);
  out[1] = _mm256_permute2f128_pd(t1, t3, 0x20);
  out[2] = _mm256_permute2f128_pd(t0, t2, 0x31);
  out[3] = _mm256_permute2f128_pd(t1, t3, 0x31);
}

// The nearest image along a side, as Box::nearest: d + (d > half ? -side : (d < -half ? side : 0)).
inline __m256d nearest4(__m256d d, __m256d half, __m256d side) {
  const __m256d neg_half = _mm256_sub_pd(_mm256_setzero_pd(), half);
  const __m256d neg_side = _mm256_sub_pd(_mm256_setzero_pd(), side);
  const __m256d shift = _mm256_or_pd(_mm256_and_pd(_mm256_cmp_pd(d, half, _CMP_GT_OQ), neg_side),
                                     _mm256_and_pd(_mm256_cmp_pd(d, neg_half, _CMP_LT_OQ), side));
  return _mm256_add_pd(d, shift);
}

// Slots [k0, k0 + 4 m) four at a time, for the largest m that fits in [k0, k1); returns the
// first slot not swept.
inline int append_touching_avx2(const TouchingInputs& in, int k0, int k1, const int* owner,
                                const int* pj, double* xi_x, double* xi_y, double* xi_z,
                                ContactBatch& b) {
  const double* __restrict p4 = in.p4;
  const __m256d half_l = _mm256_set1_pd(0.5 * in.length), side_l = _mm256_set1_pd(in.length);
  const __m256d half_w = _mm256_set1_pd(0.5 * in.width), side_w = _mm256_set1_pd(in.width);
  const __m256d one = _mm256_set1_pd(1.0);
  const __m128i species = _mm_set1_epi32(n_species), lanes = _mm_setr_epi32(0, 1, 2, 3);
  int n = b.n, k = k0;
  for (; k + 4 <= k1; k += 4) {
    const __m128i oi = _mm_loadu_si128(reinterpret_cast<const __m128i*>(owner + k));
    const __m128i ji = _mm_loadu_si128(reinterpret_cast<const __m128i*>(pj + k));
    // Per slot (x_i - x_j, y_i - y_j, z_i - z_j, a_i + a_j), from the two packed records.
    __m256d d[4];
    for (int lane = 0; lane < 4; ++lane) {
      const __m256d ri = _mm256_load_pd(p4 + 4 * static_cast<long>(owner[k + lane]));
      const __m256d rj = _mm256_load_pd(p4 + 4 * static_cast<long>(pj[k + lane]));
      d[lane] = _mm256_blend_pd(_mm256_sub_pd(ri, rj), _mm256_add_pd(ri, rj), 0b1000);
    }
    __m256d c[4];
    transpose4(d[0], d[1], d[2], d[3], c);
    const __m256d dx = nearest4(c[0], half_l, side_l), dy = nearest4(c[1], half_w, side_w);
    const __m256d dz = c[2], sum = c[3];
    // squared_distance's contraction: fma(dz, dz, fma(dx, dx, dy * dy)).
    const __m256d r2 = _mm256_fmadd_pd(dz, dz, _mm256_fmadd_pd(dx, dx, _mm256_mul_pd(dy, dy)));
    const __m256d touch = _mm256_cmp_pd(r2, _mm256_mul_pd(sum, sum), _CMP_LT_OQ);
    const int mask = _mm256_movemask_pd(touch);
    const __m256d keep = _mm256_and_pd(touch, one);
    const __m256d sx = _mm256_mul_pd(_mm256_loadu_pd(xi_x + k), keep);
    const __m256d sy = _mm256_mul_pd(_mm256_loadu_pd(xi_y + k), keep);
    const __m256d sz = _mm256_mul_pd(_mm256_loadu_pd(xi_z + k), keep);
    _mm256_storeu_pd(xi_x + k, sx);
    _mm256_storeu_pd(xi_y + k, sy);
    _mm256_storeu_pd(xi_z + k, sz);
    // The touching lanes to the front, stored at n (the rest is overwritten later or unused).
    const __m256i wide =
        _mm256_load_si256(reinterpret_cast<const __m256i*>(compress_tables.wide[mask]));
    auto put = [&](double* out, __m256d v) {
      _mm256_storeu_pd(out + n, _mm256_castps_pd(_mm256_permutevar8x32_ps(_mm256_castpd_ps(v), wide)));
    };
    put(b.dx, dx), put(b.dy, dy), put(b.dz, dz), put(b.sx, sx), put(b.sy, sy), put(b.sz, sz);
    const __m128i narrow =
        _mm_load_si128(reinterpret_cast<const __m128i*>(compress_tables.narrow[mask]));
    auto put_int = [&](int* out, __m128i v) {
      _mm_storeu_si128(reinterpret_cast<__m128i*>(out + n),
                       _mm_castps_si128(_mm_permutevar_ps(_mm_castsi128_ps(v), narrow)));
    };
    const __m128i type = _mm_add_epi32(_mm_mullo_epi32(_mm_i32gather_epi32(in.s, oi, 4), species),
                                       _mm_i32gather_epi32(in.s, ji, 4));
    put_int(b.i, oi), put_int(b.j, ji), put_int(b.k, _mm_add_epi32(_mm_set1_epi32(k), lanes));
    put_int(b.type, type);
    n += __builtin_popcount(static_cast<unsigned>(mask));
  }
  b.n = n;
  return k;
}
#endif

#if defined(SIFT_TOUCHING_AVX2) && defined(__AVX512F__) && defined(__AVX512VL__)
#define SIFT_TOUCHING_AVX512 1
// nearest4 on eight lanes: the same shift (-side, +side or +0.0) added, so the same bits.
inline __m512d nearest8(__m512d d, __m512d half, __m512d side) {
  const __m512d neg_half = _mm512_sub_pd(_mm512_setzero_pd(), half);
  const __m512d neg_side = _mm512_sub_pd(_mm512_setzero_pd(), side);
  const __mmask8 above = _mm512_cmp_pd_mask(d, half, _CMP_GT_OQ);
  const __mmask8 below = _mm512_cmp_pd_mask(d, neg_half, _CMP_LT_OQ);
  const __m512d shift = _mm512_mask_mov_pd(_mm512_maskz_mov_pd(below, side), above, neg_side);
  return _mm512_add_pd(d, shift);
}

// append_touching_avx2 eight slots at a time, for AVX-512 hosts: each slot's difference record
// is formed as there (one 256-bit vector), eight of them transposed into four 512-bit vectors,
// the same arithmetic per lane, and the touching lanes compacted in lane order by the masked
// compress instead of a permutation table: the same batch bit for bit. Returns the first slot
// not swept (fewer than eight are left; the AVX2 and scalar forms finish them).
inline int append_touching_avx512(const TouchingInputs& in, int k0, int k1, const int* owner,
                                  const int* pj, double* xi_x, double* xi_y, double* xi_z,
                                  ContactBatch& b) {
  const double* __restrict p4 = in.p4;
  const __m512d half_l = _mm512_set1_pd(0.5 * in.length), side_l = _mm512_set1_pd(in.length);
  const __m512d half_w = _mm512_set1_pd(0.5 * in.width), side_w = _mm512_set1_pd(in.width);
  const __m512d one = _mm512_set1_pd(1.0);
  const __m256i species = _mm256_set1_epi32(n_species);
  const __m256i lanes = _mm256_setr_epi32(0, 1, 2, 3, 4, 5, 6, 7);
  // After the in-lane unpacks t0 = (x0, x1, z0, z1, x4, x5, z4, z5) and t2 the same of slots
  // 2, 3, 6, 7 (t1, t3: y and the radii's sum): these pick a component's eight slots in order.
  const __m512i first = _mm512_setr_epi64(0, 1, 8, 9, 4, 5, 12, 13);
  const __m512i second = _mm512_setr_epi64(2, 3, 10, 11, 6, 7, 14, 15);
  int n = b.n, k = k0;
  for (; k + 8 <= k1; k += 8) {
    const __m256i oi = _mm256_loadu_si256(reinterpret_cast<const __m256i*>(owner + k));
    const __m256i ji = _mm256_loadu_si256(reinterpret_cast<const __m256i*>(pj + k));
    __m256d d[8];
    for (int lane = 0; lane < 8; ++lane) {
      const __m256d ri = _mm256_load_pd(p4 + 4 * static_cast<long>(owner[k + lane]));
      const __m256d rj = _mm256_load_pd(p4 + 4 * static_cast<long>(pj[k + lane]));
      d[lane] = _mm256_blend_pd(_mm256_sub_pd(ri, rj), _mm256_add_pd(ri, rj), 0b1000);
    }
    // r[q] = (d[q], d[q + 4]); then the in-lane unpacks. (The masked forms with every lane set
    // are the same instructions; GCC 12's unmasked ones warn of their undefined pass-through.)
    __m512d r[4];
    for (int q = 0; q < 4; ++q)
      r[q] = _mm512_mask_broadcast_f64x4(_mm512_castpd256_pd512(d[q]), 0xF0, d[q + 4]);
    const __m512d t0 = _mm512_mask_unpacklo_pd(r[0], 0xFF, r[0], r[1]);
    const __m512d t1 = _mm512_mask_unpackhi_pd(r[0], 0xFF, r[0], r[1]);
    const __m512d t2 = _mm512_mask_unpacklo_pd(r[2], 0xFF, r[2], r[3]);
    const __m512d t3 = _mm512_mask_unpackhi_pd(r[2], 0xFF, r[2], r[3]);
    const __m512d dx = nearest8(_mm512_permutex2var_pd(t0, first, t2), half_l, side_l);
    const __m512d dy = nearest8(_mm512_permutex2var_pd(t1, first, t3), half_w, side_w);
    const __m512d dz = _mm512_permutex2var_pd(t0, second, t2);
    const __m512d sum = _mm512_permutex2var_pd(t1, second, t3);
    const __m512d r2 = _mm512_fmadd_pd(dz, dz, _mm512_fmadd_pd(dx, dx, _mm512_mul_pd(dy, dy)));
    const __mmask8 touch = _mm512_cmp_pd_mask(r2, _mm512_mul_pd(sum, sum), _CMP_LT_OQ);
    const __m512d keep = _mm512_maskz_mov_pd(touch, one);
    const __m512d sx = _mm512_mul_pd(_mm512_loadu_pd(xi_x + k), keep);
    const __m512d sy = _mm512_mul_pd(_mm512_loadu_pd(xi_y + k), keep);
    const __m512d sz = _mm512_mul_pd(_mm512_loadu_pd(xi_z + k), keep);
    _mm512_storeu_pd(xi_x + k, sx);
    _mm512_storeu_pd(xi_y + k, sy);
    _mm512_storeu_pd(xi_z + k, sz);
    // The touching lanes to the front, stored at n (the rest is overwritten later or unused).
    auto put = [&](double* out, __m512d v) {
      _mm512_storeu_pd(out + n, _mm512_maskz_compress_pd(touch, v));
    };
    put(b.dx, dx), put(b.dy, dy), put(b.dz, dz), put(b.sx, sx), put(b.sy, sy), put(b.sz, sz);
    auto put_int = [&](int* out, __m256i v) {
      _mm256_storeu_si256(reinterpret_cast<__m256i*>(out + n),
                          _mm256_maskz_compress_epi32(touch, v));
    };
    const __m256i type = _mm256_add_epi32(
        _mm256_mullo_epi32(_mm256_i32gather_epi32(in.s, oi, 4), species),
        _mm256_i32gather_epi32(in.s, ji, 4));
    put_int(b.i, oi), put_int(b.j, ji);
    put_int(b.k, _mm256_add_epi32(_mm256_set1_epi32(k), lanes));
    put_int(b.type, type);
    n += __builtin_popcount(static_cast<unsigned>(touch));
  }
  b.n = n;
  return k;
}
#endif

}  // namespace detail

// Append the touching partners among slots [k0, k1) (whole rows; slot k belongs to row
// owner[k], its partner is pj[k]) to b, in slot order, and reset the springs of the others
// (multiplied by 0 without a branch). on[k] records touch when on != nullptr. The caller keeps
// b.n + (k1 - k0) <= ContactBatch::capacity.
inline void append_touching(const TouchingInputs& in, int k0, int k1, const int* owner,
                            const int* pj, double* xi_x, double* xi_y, double* xi_z,
                            unsigned char* on, ContactBatch& b) {
  int k = k0;
#ifdef SIFT_TOUCHING_AVX512
  if (!on) k = detail::append_touching_avx512(in, k, k1, owner, pj, xi_x, xi_y, xi_z, b);
#endif
#ifdef SIFT_TOUCHING_AVX2
  if (!on) k = detail::append_touching_avx2(in, k, k1, owner, pj, xi_x, xi_y, xi_z, b);
#endif
  for (; k < k1; ++k) detail::append_touching_slot(in, k, owner[k], pj[k], xi_x, xi_y, xi_z, on, b);
}

}  // namespace sift::dem
