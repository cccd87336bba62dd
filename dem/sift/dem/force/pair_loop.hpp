#pragma once
// The contact loops: one templated loop over a Verlet-list row for particle-particle contacts
// (flowing partners, with reaction; base partners, fixed), and one over floor-wall candidates.
// The law is a template parameter, so there is no per-contact virtual call; pointers are hoisted
// into ForceView; the squared-distance test comes first; nothing in the loop throws: the largest
// overlap is returned and judged by the caller (Engine's failure detector). The loop measures
// the geometry and hands it to the law (contact/contact_geometry.hpp); it never names a law's
// parameter.
#include "sift/dem/contact/contact_geometry.hpp"
#include "sift/dem/contact/pair_table.hpp"
#include "sift/dem/force/contact_scatter.hpp"
#include "sift/dem/force/force_accumulator.hpp"
#include "sift/dem/force/touching_batch.hpp"
#include "sift/dem/neighbor/neighbor_list.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace sift::dem {

template <class Law>
struct ForceView {
  const double *x, *y, *z, *vx, *vy, *vz, *wx, *wy, *wz, *a;
  const int* s;
  double* acc;  // ForceAccumulator records: the particles, then the ghost entries
  const double* p4;  // x, y, z, a packed per particle
  double length, width;
  double dt;  // the time the tangential springs advance by: the step, or 0 outside a step
  const PairTable<typename Law::Params>* table;
  // The share of delta/2 taken off a radius for the lever arm in the surface velocity: 1 for
  // DESIGN §2's contact point, 0 for LAMMPS's full radius (LeverArm).
  double velocity_lever_overlap = 1.0;
};

// Contact forces of rows [begin, end) against the partners in (row, owner, j, write, xi); owner[k]
// is the row of slot k. With
// Reaction, the partner's force and torque go to write[k]; without, the partner is a fixed base
// particle (v = w = 0) and nothing is written for it. Returns the largest overlap relative to
// the smaller diameter, max delta / (2 min(a_i, a_j)) (-inf without contacts).
//
// Contacts are processed in batches in three passes: (1) a branch-free sweep of the listed
// partners picks the touching ones (about half, at random: a branch there would mispredict) and
// resets the springs of the others (force/touching_batch.hpp); (2) the law runs over the batch
// as one SIMD loop on contiguous arrays (gathers only, no stores through indices); (3) the
// springs go back and the forces and torques onto both particles' accumulator records
// (force/contact_scatter.hpp). The order of every sum is fixed.
template <class Law, bool Record, bool Reaction>
double contact_rows(const ForceView<Law>& v, int begin, int end, const int* row, const int* owner,
                    const int* pj, const int* write, double* xi_x, double* xi_y, double* xi_z,
                    SlotRecord rec) {
  const double* __restrict vx = v.vx;
  const double* __restrict vy = v.vy;
  const double* __restrict vz = v.vz;
  const double* __restrict wx = v.wx;
  const double* __restrict wy = v.wy;
  const double* __restrict wz = v.wz;
  const double* __restrict a = v.a;
  const int* __restrict s = v.s;
  // Pair type t = s_i * n_species + s_j indexes the law's parameters.
  const typename Law::Params* __restrict params = v.table->data();
  const double L = v.length, W = v.width, dt = v.dt, vlo = 0.5 * v.velocity_lever_overlap;

  const TouchingInputs in{v.p4, s, L, W};
  ContactBatch b;
  constexpr int batch = ContactBatch::capacity;
  static_assert(batch >= max_row, "a batch must hold the longest row");
  ContactResults o;
  double worst = -std::numeric_limits<double>::infinity();

  int i = begin;
  while (i < end) {
    // Pass 1: fill the batch with the touching contacts of whole rows, at most `batch` slots.
    b.n = 0;
    const int k0 = row[i];
    int last = i + 1;  // one row always fits: max_row <= batch
    while (last < end && row[last + 1] - k0 <= batch) ++last;
    append_touching(in, k0, row[last], owner, pj, xi_x, xi_y, xi_z, Record ? rec.on : nullptr, b);
    i = last;
    const int n = b.n;

    // Pass 2: the law over the batch. Its restrict-qualified views of the batch and of the
    // results live in this block only: passes 1 and 3 reach the same arrays through b and o.
    {
      const int* __restrict ci = b.i;
      const int* __restrict cj = b.j;
      const int* __restrict cp = b.type;
      const double* __restrict cdx = b.dx;
      const double* __restrict cdy = b.dy;
      const double* __restrict cdz = b.dz;
      double* __restrict sx = b.sx;
      double* __restrict sy = b.sy;
      double* __restrict sz = b.sz;
      double* __restrict ofx = o.fx;
      double* __restrict ofy = o.fy;
      double* __restrict ofz = o.fz;
      double* __restrict omx = o.mx;
      double* __restrict omy = o.my;
      double* __restrict omz = o.mz;
      double* __restrict oli = o.li;
      double* __restrict olj = o.lj;
#pragma omp simd reduction(max : worst)
      for (int q = 0; q < n; ++q) {
        const int pi = ci[q], j = cj[q];
        const double ai = a[pi], aj = a[j];
        const double r = std::sqrt(squared_distance(cdx[q], cdy[q], cdz[q])), inv = 1.0 / r;
        const double nx = cdx[q] * inv, ny = cdy[q] * inv, nz = cdz[q] * inv;
        const double delta = ai + aj - r;
        const double li = ai - 0.5 * delta, lj = aj - 0.5 * delta;  // torque
        const double ui = ai - vlo * delta, uj = aj - vlo * delta;  // surface velocity
        double ox = ui * wx[pi], oy = ui * wy[pi], oz = ui * wz[pi];
        double rvx = vx[pi], rvy = vy[pi], rvz = vz[pi];
        if constexpr (Reaction) {
          ox += uj * wx[j];
          oy += uj * wy[j];
          oz += uj * wz[j];
          rvx -= vx[j];
          rvy -= vy[j];
          rvz -= vz[j];
        }
        rvx -= oy * nz - oz * ny;
        rvy -= oz * nx - ox * nz;
        rvz -= ox * ny - oy * nx;
        TangentialSpring xi{sx[q], sy[q], sz[q]};
        const ContactForce f =
            Law::evaluate(params[cp[q]], ContactGeometry{delta, nx, ny, nz, rvx, rvy, rvz}, xi, dt);
        sx[q] = xi.x, sy[q] = xi.y, sz[q] = xi.z;
        const double fn = f.normal, ftx = f.tx, fty = f.ty, ftz = f.tz;
        ofx[q] = fn * nx + ftx;
        ofy[q] = fn * ny + fty;
        ofz[q] = fn * nz + ftz;
        omx[q] = ny * ftz - nz * fty;
        omy[q] = nz * ftx - nx * ftz;
        omz[q] = nx * fty - ny * ftx;
        oli[q] = li;
        olj[q] = lj;
        worst = std::max(worst, delta / (2.0 * std::min(ai, aj)));
      }
    }

    // Pass 3: springs back, forces and torques onto both particles.
    scatter_contacts<Reaction, Record>(b, o, write, v.acc, xi_x, xi_y, xi_z, rec);
  }
  return worst;
}

// Contacts with the flat floor wall z = 0 (at rest) for the candidates cand[begin, end); the
// spring of candidate k is (xi_x[k], ...), indexed by particle. n = e_z, delta = a_i - z_i.
// Returns the largest overlap relative to the particle's diameter, as contact_rows does.
template <class Law, bool Record>
double wall_contacts(const ForceView<Law>& v, const int* cand, int begin, int end, double* xi_x,
                     double* xi_y, double* xi_z, SlotRecord rec) {
  const auto& table = *v.table;
  double worst = -std::numeric_limits<double>::infinity();
  for (int k = begin; k < end; ++k) {
    const int i = cand[k];
    const double ai = v.a[i], delta = ai - v.z[i];
    if (delta <= 0.0) {
      xi_x[i] = xi_y[i] = xi_z[i] = 0.0;
      if constexpr (Record) rec.on[k] = 0;
      continue;
    }
    // The same lever in the surface velocity and the torque, for both conventions.
    const double li = ai - 0.5 * v.velocity_lever_overlap * delta;
    // v = v_i - l_i w_i x e_z = v_i - l_i (w_y, -w_x, 0)
    const double rvx = v.vx[i] - li * v.wy[i], rvy = v.vy[i] + li * v.wx[i], rvz = v.vz[i];
    TangentialSpring xi{xi_x[i], xi_y[i], xi_z[i]};
    const ContactForce f =
        Law::evaluate(table(v.s[i], wall), ContactGeometry{delta, 0.0, 0.0, 1.0, rvx, rvy, rvz}, xi, v.dt);
    xi_x[i] = xi.x, xi_y[i] = xi.y, xi_z[i] = xi.z;
    const double fn = f.normal, ftx = f.tx, fty = f.ty, ftz = f.tz;
    // torque -l_i e_z x f_t = -l_i (-f_ty, f_tx, 0)
    double* r = v.acc + ForceAccumulator::stride * static_cast<long>(i);
    double* rt = r + ForceAccumulator::torque;
    r[0] += ftx;
    r[1] += fty;
    r[2] += fn + ftz;
    rt[0] += li * fty;
    rt[1] -= li * ftx;
    worst = std::max(worst, delta / (2.0 * ai));
    if constexpr (Record) {
      rec.fx[k] = ftx;
      rec.fy[k] = fty;
      rec.fz[k] = fn + ftz;
      rec.on[k] = 1;
    }
  }
  return worst;
}

}  // namespace sift::dem
