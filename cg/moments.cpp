// Moments of one frame on a z-profile grid (DESIGN §3): how the deposits of deposits.hpp (what a
// particle or a contact line adds, the physics) are deposited, fast and in parallel.
//
// The contact stress is evaluated through the antiderivative L of the kernel. For a contact line
// from a particle centre at height z_a to a point at z_b (branch vector b, b_z = z_a - z_b) carrying
// the force f (already divided by the area A),
//   f (x) b psi(z) = f (x) b (L(z - z_b) - L(z - z_a)) / b_z,
// a difference of two smoothed steps, one per end point. So every line becomes a coefficient
// tensor T = f (x) b / b_z added at its end point and subtracted at its start point; the particle
// centre collects the coefficients of all its lines and each contact point those of the lines
// ending there. The alpha-z column of T is f itself (no division, exact for any b_z); the x and y
// columns carry b_x / b_z, which is well conditioned only for lines that are not too flat: lines
// with |b_z| < steep_threshold * cutoff are integrated directly (line_integral.hpp) instead.
// For two particles of one constituent whose contact point lies on the centre line, the contact
// point coefficients of the two lines cancel (f - f in the alpha-z column exactly, the directions
// b / b_z agree in the others) and the contact point costs nothing; what remains per frame is one
// kernel evaluation per particle and node, plus one per interspecies or wall contact and node.
// A coefficient C at point z_p contributes C L(z - z_p): evaluated on the nodes inside the
// support, and as a step (C at every node above z_p + cutoff, where L = 1 exactly) through one
// prefix sum per channel at the end. For kernels with polynomial halves on a grid with a whole
// number of nodes per cutoff (Lucy's default), the point terms are binned by cell instead and
// evaluated once per node at the end (binned_points.hpp): the same sums, a few times cheaper on
// the default grid, and quadratic in 1/dz on fine ones; sample_cost.hpp picks the cheaper route.
//
// Wall partners (base particles and the floor wall, set W) carry the extended stress: the line runs
// from r_i to c_ij and then straight down from c_ij to -infinity, so the boundary force enters the
// stress instead of an interaction term. Its alpha-z column is f (1 - L(z - z_i)), the same as the
// paper's psi^inf = int_0^inf along b_ij whenever b_z > 0 (always for the floor wall), and it stays
// finite when b_z -> 0 (a flowing particle beside a base particle), where the paper's form diverges
// in the x and y columns.
#include "sift/cg/moments.hpp"

#include <Eigen/Core>
#include <algorithm>
#include <array>
#include <cmath>
#include <memory>
#include <string>
#include <type_traits>
#ifdef _OPENMP
#include <omp.h>
#endif

#include "sift/cg/binned_points.hpp"
#include "sift/cg/sample_cost.hpp"
#include "sift/cg/deposits.hpp"
#include "sift/cg/kernels/kernel.hpp"
#include "sift/cg/kernels/line_integral.hpp"
#include "sift/error.hpp"

namespace sift::cg {

Moments::Moments(const ProfileGrid& g, bool with_gradients, long padding)
    : grid(g),
      gradients(with_gradients),
      stride(g.nz + padding),
      data(static_cast<std::size_t>(with_gradients ? all_channels : linear_channels) *
               static_cast<std::size_t>(g.nz + padding),
           0.0) {}

void Moments::set_zero() { std::fill(data.begin(), data.end(), 0.0); }

void Moments::add(const Moments& other) {
  for (std::size_t n = 0; n < data.size(); ++n) data[n] += other.data[n];
}

void Moments::scale(double s) {
  for (double& x : data) x *= s;
}

namespace {

// Lines flatter than this (|b_z| / cutoff) are integrated directly: the coefficient b_x / b_z of
// the endpoint form would amplify round-off by cutoff / |b_z|, here at most 1e3.
constexpr double steep_threshold = 1e-3;

using Coef = MomentWorkspace::Coef;

// Point terms loop over a fixed number of nodes from the first node of their support: at least
// the nodes strictly inside (z_p - c, z_p + c), rounded up to whole 8-wide vectors. Past the
// support L is exactly 1 and l exactly 0, so the extra nodes change nothing, and the step moves to
// the end of the span; channels carry this much padding past nz.
long fixed_span(double cutoff, double dz) {
  const long inside = static_cast<long>(std::floor(2.0 * cutoff / dz)) + 2;
  return (inside + 7) / 8 * 8;
}

double max_abs(const Coef& c) {
  double m = 0.0;
  for (double x : c) m = std::max(m, std::abs(x));
  return m;
}

template <class K>
class FrameSampler {
 public:
  // `binned`: the point terms go through the bins (sample_cost(): only where applies() holds).
  FrameSampler(const K& kernel, const Frame& frame, const CgParams& params, Moments& out,
               MomentWorkspace::Thread& w, bool binned)
      : k_(kernel),
        f_(frame),
        split_(params.split),
        g_(out.grid),
        m_(out),
        nz_(out.grid.nz),
        span_(fixed_span(kernel.cutoff(), out.grid.dz)),
        c_(kernel.cutoff()),
        inv_area_(1.0 / frame.area),
        own_(w.own),
        other_(w.other),
        has_other_(w.has_other),
        beta_at_particle_(w.beta_at_particle),
        step_(w.step),
        cross_(w.cross),
        z_(w.z),
        lbuf_(w.lbuf),
        vbuf_(w.vbuf),
        dbuf_(w.dbuf) {
    const std::size_t n = frame.size(), nz = static_cast<std::size_t>(nz_),
                      padded = static_cast<std::size_t>(nz_ + span_);
    own_.assign(n, Coef{});
    // Coefficients for the other constituent and beta at particle centres: equal split only.
    const std::size_t n_equal = split_ == StressSplit::equal ? n : 0;
    other_.assign(n_equal, Coef{});
    has_other_.assign(n, 0);
    beta_at_particle_.assign(n_equal, Eigen::Vector3d::Zero());
    step_.assign(3 * 9 * nz, 0.0);
    cross_.assign(12 * padded, 0.0);
    z_.resize(padded);
    for (std::size_t k = 0; k < padded; ++k) z_[k] = out.grid.z(static_cast<long>(k));
    lbuf_.resize(padded);
    vbuf_.resize(padded);
    dbuf_.resize(padded);
    if constexpr (PolynomialKernel<K>)
      if (binned) {
        bins_ = &w.bins;
        bins_->setup(kernel, out.grid, bin_functions());
        bins_->set_zero();
      }
  }

  // Two phases, so that threads can share a frame: contacts (point terms into this sampler's
  // moments, particle coefficients into its own arrays), then, after all threads have done
  // theirs, particles, each with the sum of the coefficients every sampler collected for it.
  void run_contacts(std::size_t begin, std::size_t end) {
    for (std::size_t n = begin; n < end; ++n) add_contact(f_.contacts[n]);
  }

  void run_particles(std::size_t begin, std::size_t end,
                     const std::vector<FrameSampler*>& all) {
    for (std::size_t i = begin; i < end; ++i) {
      if (f_.species[i] == base) continue;
      Coef own = all.front()->own_[i];
      bool has_other = all.front()->has_other_[i] != 0;
      for (std::size_t t = 1; t < all.size(); ++t) {
        for (int q = 0; q < 9; ++q) own[q] += all[t]->own_[i][q];
        has_other = has_other || all[t]->has_other_[i];
      }
      Coef other{};
      Eigen::Vector3d beta = Eigen::Vector3d::Zero();
      if (has_other)
        for (const FrameSampler* s : all)
          if (s->has_other_[i]) {
            for (int q = 0; q < 9; ++q) other[q] += s->other_[i][q];
            beta += s->beta_at_particle_[i];
          }
      add_particle(i, own, has_other ? &other : nullptr, beta);
    }
  }

  // Step prefix sums into this sampler's moments; the interspecies slot X is added to sigma^s
  // and subtracted from sigma^l.
  void finish() {
    if (bins_) {
      std::vector<double*> out;
      for (int ch = 0; ch < Moments::linear_channels; ++ch) out.push_back(m_.channel(ch));
      for (int q = 0; q < 9; ++q) out.push_back(stress_out(cross, q));
      if (m_.gradients) {
        for (int a = 0; a < 3; ++a) out.push_back(gradient_out(cross, a));
        for (int ch = Moments::linear_channels; ch < Moments::all_channels; ++ch)
          out.push_back(m_.channel(ch));
      }
      bins_->evaluate(out);
    }
    for (int slot = 0; slot < 3; ++slot)
      for (int q = 0; q < 9; ++q) {
        const double* __restrict s = step(slot, q);
        double* __restrict out = stress_out(slot, q);
        double acc = 0.0;
        for (long k = 0; k < nz_; ++k) {
          acc += s[k];
          out[k] += acc;
        }
      }
    for (int q = 0; q < 9 + (m_.gradients ? 3 : 0); ++q) {
      const bool grad = q >= 9;
      const double* __restrict x = grad ? gradient_out(cross, q - 9) : stress_out(cross, q);
      double* __restrict s = grad ? gradient_out(small, q - 9) : stress_out(small, q);
      double* __restrict l = grad ? gradient_out(large, q - 9) : stress_out(large, q);
      for (long k = 0; k < nz_; ++k) {
        s[k] += x[k];
        l[k] -= x[k];
      }
    }
  }

 private:
  // Contact stress goes to three slots: small, large, and the interspecies slot X (cross). The
  // two lines of a contact between species whose contact point is on the centre line have equal
  // and opposite contact-point coefficients; X holds the small line's, so such a contact updates
  // 9 stress channels instead of 18.
  static constexpr int cross = 2;

  // Binned point terms (binned_points.hpp). Bin channels: the linear Moments channels, then slot
  // X's 9 stress and (with gradients) 3 gradient channels, then the Moments gradient channels.
  // beta^s, X and X's gradients are thus adjacent, and an interspecies contact point is one
  // deposit, as is a particle (rho^v .. sigma^{c,v}, then d p^v and d sigma^{c,v} together).
  static constexpr int bin_x = Moments::linear_channels;
  static constexpr int bin_gradients = bin_x + 12;  // bin of Moments::dp(0, 0)
  static int bin_of(int channel) {
    return channel < Moments::linear_channels ? channel : channel + (bin_gradients - bin_x);
  }
  std::vector<PointFunction> bin_functions() const {
    std::vector<PointFunction> f(static_cast<std::size_t>(m_.gradients ? bin_gradients + 12 : bin_x + 9),
                                 PointFunction::value);
    auto set = [&](int bin, int n, PointFunction fn) {
      std::fill(f.begin() + bin, f.begin() + bin + n, fn);
    };
    for (int v = 0; v < 2; ++v) {
      set(Moments::sigma_c(v, 0, 0), 9, PointFunction::antiderivative);
      if (m_.gradients) set(bin_of(Moments::dp(v, 0)), 3, PointFunction::derivative);
    }
    set(bin_x, 9, PointFunction::antiderivative);
    return f;
  }
  // C L(z - z_p) into a slot's stress channels (with gradients also C_az l into its gradient
  // channels), binned.
  void bin_steps(double zp, int slot, const Coef& coef) {
    if (!m_.gradients) {
      bins_->add<9>(zp, slot == cross ? bin_x : Moments::sigma_c(slot, 0, 0), coef.data());
    } else if (slot == cross) {
      const double c[12] = {coef[0], coef[1], coef[2], coef[3], coef[4], coef[5],
                            coef[6], coef[7], coef[8], coef[2], coef[5], coef[8]};
      bins_->add<12>(zp, bin_x, c);
    } else {
      bins_->add<9>(zp, Moments::sigma_c(slot, 0, 0), coef.data());
      const double g[3] = {coef[2], coef[5], coef[8]};
      bins_->add<3>(zp, bin_of(Moments::dsigma_c(slot, 0)), g);
    }
  }
  // An interspecies contact point: beta^s and slot X, adjacent bins from beta_s(0).
  void bin_cross_point(double zp, const Coef& coef, const Eigen::Vector3d& beta) {
    const double c[15] = {beta[0], beta[1], beta[2], coef[0], coef[1], coef[2], coef[3], coef[4],
                          coef[5], coef[6], coef[7], coef[8], coef[2], coef[5], coef[8]};
    if (m_.gradients)
      bins_->add<15>(zp, Moments::beta_s(0), c);
    else
      bins_->add<12>(zp, Moments::beta_s(0), c);
  }

  double* step(int slot, int q) {
    return step_.data() + static_cast<std::size_t>(9 * slot + q) * nz_;
  }
  double* stress_out(int slot, int q) {
    return slot == cross ? cross_.data() + static_cast<std::size_t>(q) * (nz_ + span_)
                         : m_.channel(Moments::sigma_c(slot, q / 3, q % 3));
  }
  double* gradient_out(int slot, int a) {
    return slot == cross ? cross_.data() + static_cast<std::size_t>(9 + a) * (nz_ + span_)
                         : m_.channel(Moments::dsigma_c(slot, a));
  }

  // The span of nodes a point term loops over: [k0, k0 + span_) covers every node where
  // L(z - z_p) is neither 0 nor 1. Points below the grid give an empty span starting at 0 (their
  // whole coefficient is a step at node 0), points above it an empty span at nz.
  std::pair<long, long> support(double zp) const {
    const long k0 = g_.first_above(zp - c_);
    if (k0 >= nz_) return {nz_, nz_};
    if (g_.first_at_or_above(zp + c_) == 0) return {0, 0};
    return {k0, k0 + span_};
  }

  // A contact line (deposits.hpp): its coefficient tensor T = f (x) b / b_z is subtracted at the
  // start point and added at the end point; a line too flat for that form keeps only the alpha-z
  // column there and has its x and y columns integrated directly.
  void add_line(const ContactLine& line, Coef& start, Coef& end) {
    const int v = line.v;
    const Eigen::Vector3d &f = line.f, &b = line.b;
    const double z_a = line.z_start, z_b = line.z_end;
    // Written out: this runs twice per contact, and the straight-line form compiles to a third
    // fewer instructions than loops over (a, col) did; the values and their rounding are the
    // same, t = f_a b_col / b_z term by term.
    if (std::abs(b.z()) >= steep_threshold * c_) {
      const double inv_bz = 1.0 / b.z();
      const double t[9] = {f[0] * b[0] * inv_bz, f[0] * b[1] * inv_bz, f[0],
                           f[1] * b[0] * inv_bz, f[1] * b[1] * inv_bz, f[1],
                           f[2] * b[0] * inv_bz, f[2] * b[1] * inv_bz, f[2]};
      for (int q = 0; q < 9; ++q) {
        start[q] -= t[q];
        end[q] += t[q];
      }
    } else {
      for (int a = 0; a < 3; ++a) {
        start[3 * a + 2] -= f[a];
        end[3 * a + 2] += f[a];
      }
      add_flat_line(v, f, b, z_a, z_b);
    }
  }

  // x and y columns of a nearly horizontal line, psi from the stable line average.
  void add_flat_line(int v, const Eigen::Vector3d& f, const Eigen::Vector3d& b, double z_a,
                     double z_b) {
    const long k0 = g_.first_above(std::min(z_a, z_b) - c_);
    const long k1 = g_.first_at_or_above(std::max(z_a, z_b) + c_);
    double* __restrict psi = lbuf_.data();
    const double* __restrict z = z_.data();
    const K kernel = k_;
    // line_average(), with its flat/steep choice made once per line so that the loops vectorise.
    const double bz = z_a - z_b;
    if (std::abs(bz) < flat_threshold * c_) {
      const double mid = 0.5 * (z_a + z_b);
      for (long k = k0; k < k1; ++k) psi[k] = kernel.value(z[k] - mid);
    } else {
      const double inv_bz = 1.0 / bz;
      for (long k = k0; k < k1; ++k)
        psi[k] = (kernel.antiderivative(z[k] - z_b) - kernel.antiderivative(z[k] - z_a)) * inv_bz;
    }
    for (int a = 0; a < 3; ++a)
      for (int col = 0; col < 2; ++col) {
        const double g = f[a] * b[col];
        double* __restrict out = m_.channel(Moments::sigma_c(v, a, col));
        for (long k = k0; k < k1; ++k) out[k] += g * psi[k];
      }
  }

  // C L(z - z_p) into constituent v's contact stress.
  // (Local __restrict pointers throughout: through the members the compiler would have to assume
  // that the output channels alias the buffers, and would not vectorise.)
  void add_steps(int slot, const Coef& coef, long k0, long k1) {
    const double* __restrict L = lbuf_.data();
    for (int q = 0; q < 9; ++q) {
      const double cq = coef[q];
      if (cq == 0.0) continue;
      double* __restrict out = stress_out(slot, q);
      for (long k = k0; k < k1; ++k) out[k] += cq * L[k];
      if (k1 < nz_) step(slot, q)[k1] += cq;
    }
    if (m_.gradients) {
      const double* __restrict l = vbuf_.data();
      for (int a = 0; a < 3; ++a) {
        const double cq = coef[3 * a + 2];
        double* __restrict out = gradient_out(slot, a);
        for (long k = k0; k < k1; ++k) out[k] += cq * l[k];
      }
    }
  }

  void fill_buffers(double zp, long k0, long k1, bool values) {
    const double* __restrict z = z_.data();
    double* __restrict L = lbuf_.data();
    double* __restrict l = vbuf_.data();
    const K kernel = k_;
    for (long k = k0; k < k1; ++k) L[k] = kernel.antiderivative(z[k] - zp);
    if (values)
      for (long k = k0; k < k1; ++k) l[k] = kernel.value(z[k] - zp);
  }

  // Point term at a contact point: coefficients for up to two slots, and beta^s.
  void add_point(double zp, int slot_a, const Coef* coef_a, int slot_b, const Coef* coef_b,
                 const Eigen::Vector3d* beta) {
    if (bins_) {
      if (beta)  // only ever given with slot_a = X (interspecies contact points)
        bin_cross_point(zp, *coef_a, *beta);
      else if (coef_a)
        bin_steps(zp, slot_a, *coef_a);
      if (coef_b) bin_steps(zp, slot_b, *coef_b);
      return;
    }
    const auto [k0, k1] = support(zp);
    if (k0 >= nz_) return;
    fill_buffers(zp, k0, k1, beta != nullptr || m_.gradients);
    if (coef_a) add_steps(slot_a, *coef_a, k0, k1);
    if (coef_b) add_steps(slot_b, *coef_b, k0, k1);
    if (beta) add_beta(*beta, k0, k1);
  }

  void add_beta(const Eigen::Vector3d& b, long k0, long k1) {
    const double* __restrict l = vbuf_.data();
    for (int a = 0; a < 3; ++a) {
      const double ba = b[a];
      if (ba == 0.0) continue;
      double* __restrict out = m_.channel(Moments::beta_s(a));
      for (long k = k0; k < k1; ++k) out[k] += ba * l[k];
    }
  }

  // How a contact's lines (deposits.hpp) are deposited: each line's coefficients go to its
  // start and end points; an end at a particle centre joins that particle's coefficients (own_
  // for its own constituent, other_ for the other one), an end at the contact point becomes a
  // point term there, unless the two lines' contact-point terms cancel.
  void add_contact(const Contact& ct) {
    using Kind = ContactDeposit::Kind;
    const ContactDeposit d = contact_deposit(ct, f_, split_, inv_area_);
    const double zc = d.z_contact;
    switch (d.kind) {
      case Kind::none:
        return;
      case Kind::wall: {
        // Extended line: segment r_i -> c_ij, then from c_ij straight down. The downward part
        // adds f (1 - L(z - c_z)) to the alpha-z column, which cancels the segment's end term and
        // leaves f as a constant (a step at the first node) minus f L(z - z_i) at the centre.
        const ContactLine& l = d.line[0];
        Coef end{};
        add_line(l, own_[l.start], end);
        for (int a = 0; a < 3; ++a) {
          end[3 * a + 2] -= l.f[a];
          step(l.v, 3 * a + 2)[0] += l.f[a];
        }
        if (max_abs(end) > 0.0) add_point(zc, l.v, &end, 0, nullptr, nullptr);
        return;
      }
      case Kind::interspecies_equal: {
        // Both lines end at the other centre; beta^s at the average of the two centres' kernels,
        // so the partial balances stay exact.
        const ContactLine &li = d.line[0], &lj = d.line[1];
        add_line(li, own_[li.start], other_[li.end]);
        add_line(lj, other_[li.start], own_[li.end]);
        has_other_[li.start] = has_other_[li.end] = 1;
        beta_at_particle_[li.start] += d.beta_s;
        beta_at_particle_[li.end] += d.beta_s;
        return;
      }
      case Kind::same_species:
      case Kind::interspecies:
        break;
    }

    // Contact-point coefficients of the two lines. Their sum vanishes when c_ij is on the
    // centre line: exactly in the alpha-z column (f - f), to round-off in the others, and below
    // 1e-12 of the lines' own coefficients it is dropped.
    const ContactLine &li = d.line[0], &lj = d.line[1];
    Coef at_i{}, at_j{}, sum{};
    add_line(li, own_[li.start], at_i);
    add_line(lj, own_[lj.start], at_j);
    for (int q = 0; q < 9; ++q) sum[q] = at_i[q] + at_j[q];
    const Eigen::Vector3d &bi = li.b, &bj = lj.b;
    const double scale_i = std::abs(bi.z()) >= steep_threshold * c_ ? 1.0 / std::abs(bi.z()) : 0;
    const double scale_j = std::abs(bj.z()) >= steep_threshold * c_ ? 1.0 / std::abs(bj.z()) : 0;
    const double ref = li.f.cwiseAbs().maxCoeff() * (bi.head<2>().cwiseAbs().maxCoeff() * scale_i +
                                                      bj.head<2>().cwiseAbs().maxCoeff() * scale_j);
    const bool on_centre_line = max_abs(sum) <= 1e-12 * ref;
    if (d.kind == Kind::same_species) {
      if (!on_centre_line) add_point(zc, li.v, &sum, 0, nullptr, nullptr);
      return;
    }
    // Between species: the small line's coefficient to X; sigma^l then holds -X, and gets the
    // sum (the large line's coefficient minus -X) only if that does not vanish.
    add_point(zc, cross, li.v == small ? &at_i : &at_j, large, on_centre_line ? nullptr : &sum,
              &d.beta_s);
  }

  void add_particle(std::size_t i, const Coef& own, const Coef* other,
                    const Eigen::Vector3d& beta) {
    const int v = f_.species[i];
    const double zi = f_.position[i].z();
    const std::array<double, 10> w = particle_deposit(f_.mass[i] * inv_area_, f_.velocity[i]);
    if (bins_) {
      // rho, p, M2 and the contact stress of v are channels rho(v) .. rho(v) + 18: one deposit.
      double c[19];
      std::copy(w.begin(), w.end(), c);
      std::copy(own.begin(), own.end(), c + 10);
      bins_->add<19>(zi, Moments::rho(v), c);
      if (m_.gradients) {  // d p^v and d sigma^{c,v}_az are adjacent
        const double g[6] = {w[1], w[2], w[3], own[2], own[5], own[8]};
        bins_->add<6>(zi, bin_of(Moments::dp(v, 0)), g);
      }
      if (other) {
        bin_steps(zi, 1 - v, *other);
        bins_->add<3>(zi, Moments::beta_s(0), beta.data());
      }
      return;
    }
    const auto [k0, k1] = support(zi);
    fill_buffers(zi, k0, k1, true);
    if (m_.gradients)
      for (long k = k0; k < k1; ++k) dbuf_[k] = k_.derivative(z_[k] - zi);
    const double* __restrict l = vbuf_.data();
    const double* __restrict dl = dbuf_.data();
    for (int q = 0; q < 10; ++q) {
      double* __restrict out = m_.channel(Moments::rho(v) + q);
      const double wq = w[q];
      for (long k = k0; k < k1; ++k) out[k] += wq * l[k];
    }
    if (m_.gradients)
      for (int a = 0; a < 3; ++a) {
        double* __restrict out = m_.channel(Moments::dp(v, a));
        const double wq = w[1 + a];
        for (long k = k0; k < k1; ++k) out[k] += wq * dl[k];
      }
    add_steps(v, own, k0, k1);
    if (other) {
      add_steps(1 - v, *other, k0, k1);
      add_beta(beta, k0, k1);
    }
  }

  const K& k_;
  const Frame& f_;
  StressSplit split_;
  const ProfileGrid& g_;
  Moments& m_;
  long nz_;
  long span_;
  double c_;
  double inv_area_;
  // Scratch, kept in the caller's workspace so that a sample allocates nothing once warm.
  std::vector<Coef>& own_;    // coefficient of L(z - z_i) for particle i's own constituent
  std::vector<Coef>& other_;  // ... for the other constituent (equal split only)
  std::vector<char>& has_other_;
  std::vector<Eigen::Vector3d>& beta_at_particle_;  // equal split: beta^s coefficient of l(z - z_i)
  std::vector<double>& step_;                       // 3 slots x 9 channels of step increments
  std::vector<double>& cross_;                      // slot X: 9 stress + 3 gradient channels
  std::vector<double>& z_;
  std::vector<double>&lbuf_, &vbuf_, &dbuf_;        // L, l and l' at the nodes of one support
  BinnedPoints* bins_ = nullptr;  // point terms binned, when the kernel allows (else evaluated)
};

void check_frame(const Frame& f) {
  const std::size_t n = f.size();
  auto bad = [&](const char* what, std::size_t got) {
    throw IoError("frame t=" + std::to_string(f.t), what,
                  "has " + std::to_string(got) + " entries, position has " + std::to_string(n));
  };
  if (f.velocity.size() != n) bad("velocity", f.velocity.size());
  if (f.mass.size() != n) bad("mass", f.mass.size());
  if (f.species.size() != n) bad("species", f.species.size());
  for (int s : f.species)
    if (s < small || s > base)
      throw IoError("frame t=" + std::to_string(f.t), "species",
                    "value " + std::to_string(s) + " (allowed: 0 small, 1 large, 2 base)");
  if (!(f.area > 0.0))
    throw IoError("frame t=" + std::to_string(f.t), "area",
                  "must be positive, got " + std::to_string(f.area));
  // Checked here, before any thread starts, so that nothing throws inside the parallel region.
  for (const Contact& c : f.contacts) {
    const bool i_ok = c.i >= 0 && static_cast<std::size_t>(c.i) < n;
    const bool j_ok =
        c.j == Contact::floor_wall || (c.j >= 0 && static_cast<std::size_t>(c.j) < n);
    if (!i_ok || !j_ok)
      throw IoError("frame t=" + std::to_string(f.t), "contacts",
                    "index pair (" + std::to_string(c.i) + ", " + std::to_string(c.j) +
                        ") out of range (" + std::to_string(n) +
                        " particles; j = -1 is the floor wall)");
  }
}

int thread_count(const CgParams& p, const Frame& f) {
#ifdef _OPENMP
  const int available = omp_get_max_threads();
#else
  const int available = 1;
#endif
  if (p.threads > 0) return std::min(p.threads, std::max(available, 1));
  const long work = static_cast<long>(f.size() + f.contacts.size());
  return static_cast<int>(std::clamp(work / 2000, 1L, static_cast<long>(std::max(available, 1))));
}

}  // namespace

void sample_moments(const Frame& frame, const CgParams& params, const ProfileGrid& g, Moments& out,
                    bool with_gradients) {
  MomentWorkspace w;
  sample_moments(frame, params, g, out, w, with_gradients);
}

void sample_moments(const Frame& frame, const CgParams& params, const ProfileGrid& g, Moments& out,
                    MomentWorkspace& work, bool with_gradients) {
  check_frame(frame);
  const long padding =
      fixed_span(with_kernel(params.kernel, params.width, [](const auto& k) { return k.cutoff(); }),
                 g.dz);
  if (out.grid.nz != g.nz || out.grid.k_begin != g.k_begin || out.grid.dz != g.dz ||
      out.gradients != with_gradients || out.stride != g.nz + padding) {
    out = Moments(g, with_gradients, padding);
  } else {
    out.set_zero();
  }
  const int nt = thread_count(params, frame);
  work.threads.resize(static_cast<std::size_t>(nt));
  for (int t = 1; t < nt; ++t) {
    Moments& partial = work.threads[static_cast<std::size_t>(t)].partial;
    if (partial.data.size() != out.data.size() || partial.stride != out.stride) partial = out;
    partial.grid = out.grid;
    partial.gradients = out.gradients;
    partial.set_zero();
  }
  with_kernel(params.kernel, params.width, [&](const auto& kernel) {
    using Sampler = FrameSampler<std::decay_t<decltype(kernel)>>;
    // Binned or direct, whichever is cheaper for this frame on this grid (sample_cost.hpp).
    using Route = MomentWorkspace::Route;
    const bool binned =
        work.route == Route::cheapest
            ? sample_cost(params, static_cast<double>(frame.size() + frame.contacts.size()),
                          static_cast<double>(g.nz), g.dz, nt).binned
            : work.route == Route::binned && binnable(params.kernel, params.width, g.dz);
    std::vector<std::unique_ptr<Sampler>> samplers;
    std::vector<Sampler*> all;
    for (int t = 0; t < nt; ++t) {
      auto& w = work.threads[static_cast<std::size_t>(t)];
      samplers.push_back(std::make_unique<Sampler>(kernel, frame, params, t == 0 ? out : w.partial, w, binned));
      all.push_back(samplers.back().get());
    }
    const std::size_t nc = frame.contacts.size(), np = frame.size();
    auto chunk = [&](std::size_t n, int t) { return n * static_cast<std::size_t>(t) / static_cast<std::size_t>(nt); };
    // The team may be smaller than nt (OMP_THREAD_LIMIT, a region inside another): each thread
    // then takes every team-th chunk, so that none is left out; with a full team, chunk t.
#pragma omp parallel num_threads(nt) if (nt > 1)
    {
#ifdef _OPENMP
      const int t = omp_get_thread_num(), team = omp_get_num_threads();
#else
      const int t = 0, team = 1;
#endif
      for (int c = t; c < nt; c += team) all[c]->run_contacts(chunk(nc, c), chunk(nc, c + 1));
#pragma omp barrier
      for (int c = t; c < nt; c += team) {
        all[c]->run_particles(chunk(np, c), chunk(np, c + 1), all);
        all[c]->finish();
      }
    }
  });
  for (int t = 1; t < nt; ++t) out.add(work.threads[static_cast<std::size_t>(t)].partial);
}

}  // namespace sift::cg
