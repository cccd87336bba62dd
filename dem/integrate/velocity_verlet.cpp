#include "sift/dem/integrate/velocity_verlet.hpp"

#include "sift/dem/force/force_accumulator.hpp"

#include <algorithm>
#include <cmath>

namespace sift::dem {
namespace {

// Plain restrict-qualified arrays, so that the compiler vectorises these loops.
void kick_arrays(int n, double h, double* __restrict v, const double* __restrict f,
                 const double* __restrict inv) {
  for (int i = 0; i < n; ++i) v[i] += h * inv[i] * f[i];
}

// The forces and torques as Particles' arrays, or as the pair loop's accumulator records
// (ForceAccumulator's layout); the same values either way.
struct ForceArrays {
  const double *__restrict fx, *__restrict fy, *__restrict fz;
  const double *__restrict tx, *__restrict ty, *__restrict tz;
  double f(int c, int i) const { return (c == 0 ? fx : c == 1 ? fy : fz)[i]; }
  double t(int c, int i) const { return (c == 0 ? tx : c == 1 ? ty : tz)[i]; }
  void reset(int) const {}
};
// The records are read and then set to the start of the next step's sums: the body force
// (m_i g) and no torque.
struct ForceRecords {
  double* __restrict r;
  const double* __restrict mass;
  double gx, gy, gz;
  static constexpr int stride = ForceAccumulator::stride, torque = ForceAccumulator::torque;
  double f(int c, int i) const { return r[stride * i + c]; }
  double t(int c, int i) const { return r[stride * i + torque + c]; }
  void reset(int i) const { ForceAccumulator::set_body_force(r + stride * i, mass[i], gx, gy, gz); }
};

template <int Kicks, class Forces>
double kick_drift_arrays(int n, double h, double dt, double* __restrict x, double* __restrict y,
                         double* __restrict z, double* __restrict vx, double* __restrict vy,
                         double* __restrict vz, double* __restrict wx, double* __restrict wy,
                         double* __restrict wz, Forces F, const double* __restrict im,
                         const double* __restrict ii, const double* __restrict xr,
                         const double* __restrict yr, const double* __restrict zr,
                         const double* __restrict ur, const double* __restrict vr, double tau,
                         double* __restrict q, double& check) {
  double worst = 0.0, sum = 0.0;
#pragma omp simd reduction(max : worst) reduction(+ : sum)
  for (int i = 0; i < n; ++i) {
    // Kicks = 2: the last step's closing kick and this step's opening one, with the same forces,
    // as two updates written as kick_arrays writes one (so the same bits as two passes).
    for (int k = 0; k < Kicks; ++k) {
      vx[i] += h * im[i] * F.f(0, i);
      vy[i] += h * im[i] * F.f(1, i);
      vz[i] += h * im[i] * F.f(2, i);
      wx[i] += h * ii[i] * F.t(0, i);
      wy[i] += h * ii[i] * F.t(1, i);
      wz[i] += h * ii[i] * F.t(2, i);
    }
    F.reset(i);
    x[i] += dt * vx[i];
    y[i] += dt * vy[i];
    z[i] += dt * vz[i];
    q[4 * i] = x[i];
    q[4 * i + 1] = y[i];
    q[4 * i + 2] = z[i];
    const double dx = x[i] - (xr[i] + tau * ur[i]), dy = y[i] - (yr[i] + tau * vr[i]);
    const double dz = z[i] - zr[i];
    const double d2 = dx * dx + dy * dy + dz * dz;
    worst = std::max(worst, d2);
    sum += d2;
  }
  check = sum;
  return worst;
}

}  // namespace

double kick_drift(Particles& p, const double* xr, const double* yr, const double* zr,
                  const double* ur, const double* vr, double tau, int begin, int end, double h,
                  double dt, double* packed, bool closing_kick_first, double* force_records,
                  const double* gravity) {
  const int b = begin;
  double check = 0.0;
  auto run = [&](auto forces) {
    const auto arrays = closing_kick_first ? kick_drift_arrays<2, decltype(forces)>
                                           : kick_drift_arrays<1, decltype(forces)>;
    return arrays(end - begin, h, dt, p.x.data() + b, p.y.data() + b, p.z.data() + b,
                  p.vx.data() + b, p.vy.data() + b, p.vz.data() + b, p.wx.data() + b,
                  p.wy.data() + b, p.wz.data() + b, forces, p.inv_mass.data() + b,
                  p.inv_inertia.data() + b, xr + b, yr + b, zr + b, ur + b, vr + b, tau,
                  packed + 4 * static_cast<long>(b), check);
  };
  const double worst =
      force_records
          ? run(ForceRecords{force_records + ForceAccumulator::stride * static_cast<long>(b),
                             p.mass.data() + b,
                             gravity[0], gravity[1], gravity[2]})
          : run(ForceArrays{p.fx.data() + b, p.fy.data() + b, p.fz.data() + b, p.tx.data() + b,
                            p.ty.data() + b, p.tz.data() + b});
  // NaN or inf anywhere makes the sum non-finite.
  return std::isfinite(check) ? worst : HUGE_VAL;
}

void kick(Particles& p, int begin, int end, double h) {
  const int n = end - begin;
  kick_arrays(n, h, p.vx.data() + begin, p.fx.data() + begin, p.inv_mass.data() + begin);
  kick_arrays(n, h, p.vy.data() + begin, p.fy.data() + begin, p.inv_mass.data() + begin);
  kick_arrays(n, h, p.vz.data() + begin, p.fz.data() + begin, p.inv_mass.data() + begin);
  kick_arrays(n, h, p.wx.data() + begin, p.tx.data() + begin, p.inv_inertia.data() + begin);
  kick_arrays(n, h, p.wy.data() + begin, p.ty.data() + begin, p.inv_inertia.data() + begin);
  kick_arrays(n, h, p.wz.data() + begin, p.tz.data() + begin, p.inv_inertia.data() + begin);
}

}  // namespace sift::dem
