#pragma once
// The last pass of the pair loop: the law's results of a batch back to the springs, and the
// forces and torques onto both particles' accumulator records (force/force_accumulator.hpp).
//
// Each contact adds (f, 0) and -l_i (m, 0) to its row owner's record and subtracts f and
// l_j m from its partner's (or the partner's ghost entry), where m = n x f_t. With the records
// packed, a particle's update is two 4-wide loads, an add (or a fused multiply-add) and two
// stores in one cache line; the scalar form of the same pass took 43% of the pair loop's time
// on the soft paper scene, most of it in six loads and stores per particle through six arrays.
// Four contacts' results are transposed from the batch's arrays into records at a time. The
// arithmetic is the scalar form's, component by component (a sum, or minus_product), and the
// contacts are applied in batch order, so both forms give the same sums bit for bit; the
// scalar one finishes what does not fill a vector.
#include "sift/dem/force/force_accumulator.hpp"
#include "sift/dem/force/touching_batch.hpp"

#include <cmath>

namespace sift::dem {

// t - l m as the pair loop has always summed a torque: one rounding where the target has FMA
// (GCC contracts the expression there, and the vector form uses vfnmadd), two otherwise.
inline double minus_product(double t, double l, double m) {
#ifdef __FMA__
  return std::fma(-l, m, t);
#else
  return t - l * m;
#endif
}

// Per-slot copy of the last contact forces, for listing contacts (only when recording).
struct SlotRecord {
  double *fx, *fy, *fz;
  unsigned char* on;
};

// The law's results for the contacts of a batch: force f on the row owner; m = n x f_t; the
// lever arms l_i, l_j of the torques.
struct ContactResults {
  static constexpr int capacity = ContactBatch::capacity;
  alignas(64) double fx[capacity], fy[capacity], fz[capacity];
  alignas(64) double mx[capacity], my[capacity], mz[capacity];
  alignas(64) double li[capacity], lj[capacity];
};

namespace detail {

// One contact of the pass (the scalar form).
template <bool Reaction, bool Record>
inline void scatter_contact(const ContactBatch& b, const ContactResults& o, int q,
                            const int* write, double* acc, double* xi_x, double* xi_y,
                            double* xi_z, SlotRecord rec) {
  constexpr int s = ForceAccumulator::stride, t = ForceAccumulator::torque;
  const int k = b.k[q];
  xi_x[k] = b.sx[q];
  xi_y[k] = b.sy[q];
  xi_z[k] = b.sz[q];
  double* __restrict ri = acc + s * static_cast<long>(b.i[q]);
  ri[0] += o.fx[q];
  ri[1] += o.fy[q];
  ri[2] += o.fz[q];
  ri[t] = minus_product(ri[t], o.li[q], o.mx[q]);
  ri[t + 1] = minus_product(ri[t + 1], o.li[q], o.my[q]);
  ri[t + 2] = minus_product(ri[t + 2], o.li[q], o.mz[q]);
  if constexpr (Reaction) {
    double* __restrict rj = acc + s * static_cast<long>(write[k]);
    rj[0] -= o.fx[q];
    rj[1] -= o.fy[q];
    rj[2] -= o.fz[q];
    rj[t] = minus_product(rj[t], o.lj[q], o.mx[q]);
    rj[t + 1] = minus_product(rj[t + 1], o.lj[q], o.my[q]);
    rj[t + 2] = minus_product(rj[t + 2], o.lj[q], o.mz[q]);
  }
  if constexpr (Record) {
    rec.fx[k] = o.fx[q];
    rec.fy[k] = o.fy[q];
    rec.fz[k] = o.fz[q];
  }
}

#ifdef SIFT_TOUCHING_AVX2
// Contacts [0, 4 m) of the batch four at a time, for the largest m that fits; returns the first
// contact not applied. Without Record only (the recording steps take the scalar form).
template <bool Reaction>
inline int scatter_avx2(const ContactBatch& b, const ContactResults& o, const int* write,
                        double* acc, double* xi_x, double* xi_y, double* xi_z) {
  constexpr int s = ForceAccumulator::stride, t = ForceAccumulator::torque;
  const __m256d zero = _mm256_setzero_pd();
  int q = 0;
  for (; q + 4 <= b.n; q += 4) {
    __m256d f[4], m[4];
    transpose4(_mm256_load_pd(o.fx + q), _mm256_load_pd(o.fy + q), _mm256_load_pd(o.fz + q),
               zero, f);
    transpose4(_mm256_load_pd(o.mx + q), _mm256_load_pd(o.my + q), _mm256_load_pd(o.mz + q),
               zero, m);
    for (int lane = 0; lane < 4; ++lane) {
      const int c = q + lane, k = b.k[c];
      xi_x[k] = b.sx[c];
      xi_y[k] = b.sy[c];
      xi_z[k] = b.sz[c];
      double* ri = acc + s * static_cast<long>(b.i[c]);
      _mm256_store_pd(ri, _mm256_add_pd(_mm256_load_pd(ri), f[lane]));
      _mm256_store_pd(ri + t, _mm256_fnmadd_pd(_mm256_set1_pd(o.li[c]), m[lane],
                                               _mm256_load_pd(ri + t)));
      if constexpr (Reaction) {
        double* rj = acc + s * static_cast<long>(write[k]);
        _mm256_store_pd(rj, _mm256_sub_pd(_mm256_load_pd(rj), f[lane]));
        _mm256_store_pd(rj + t, _mm256_fnmadd_pd(_mm256_set1_pd(o.lj[c]), m[lane],
                                                 _mm256_load_pd(rj + t)));
      }
    }
  }
  return q;
}
#endif

}  // namespace detail

// The whole batch, in batch order: springs to slots b.k, sums to records b.i and write[b.k]
// (Reaction), forces to rec at the slots (Record).
template <bool Reaction, bool Record>
inline void scatter_contacts(const ContactBatch& b, const ContactResults& o, const int* write,
                             double* acc, double* xi_x, double* xi_y, double* xi_z,
                             SlotRecord rec) {
  int q = 0;
#ifdef SIFT_TOUCHING_AVX2
  if constexpr (!Record) q = detail::scatter_avx2<Reaction>(b, o, write, acc, xi_x, xi_y, xi_z);
#endif
  for (; q < b.n; ++q)
    detail::scatter_contact<Reaction, Record>(b, o, q, write, acc, xi_x, xi_y, xi_z, rec);
}

}  // namespace sift::dem
