#include "sift/dem/engine.hpp"

#include "sift/dem/force/pair_loop.hpp"
#include "sift/dem/integrate/step_stability.hpp"
#include "sift/dem/integrate/velocity_verlet.hpp"
#include "sift/dem/neighbor/adaptive_skin.hpp"
#include "sift/dem/neighbor/spring_store.hpp"
#include "sift/dem/parallel/barrier.hpp"
#include "sift/dem/parallel/chunk_claims.hpp"
#include "sift/dem/scene/chute_scene.hpp"
#include "sift/error.hpp"

#include <fmt/core.h>
#include <omp.h>

#include <algorithm>
#include <cmath>
#include <exception>
#include <numeric>
#include <string>

namespace sift::dem {
namespace {

void require(bool ok, const std::string& what) {
  if (!ok) throw std::invalid_argument("dem::Engine: " + what);
}

Scene chute(const DemParams& p) {
  Rng rng(p.seed);
  return make_chute_scene(p, rng);
}

double species_radius(int s, double size_ratio) { return s == large ? 0.5 * size_ratio : 0.5; }

}  // namespace

Engine::Engine(const DemParams& params) : Engine(params, chute(params)) {}

// The engine's own random stream (nothing draws from it yet; it is part of the State so that a
// future stochastic ingredient restarts exactly) is seeded apart from the scene's.
Engine::Engine(const DemParams& params, const Scene& scene)
    : params_(params), rng_(params.seed ^ 0x5eed5eed5eed5eedULL) {
  require(params.contact_time > 0.0, "contact_time must be > 0");
  require(params.time_step > 0.0, "time_step must be > 0");
  require(params.time_step <= params.contact_time / 10.0 || params.allow_large_time_step,
          "time_step " + std::to_string(params.time_step) + " > contact_time/10 = " +
              std::to_string(params.contact_time / 10.0) +
              " (set allow_large_time_step to run anyway)");
  if (!params.allow_large_time_step) {
    const StepStability s = packing_step_stability(params);
    require(s.stable,
            fmt::format("time_step {} is unstable for a dense packing's {} contact modes (growth "
                        "{:.3g}x per step; {}; set allow_large_time_step to run anyway)",
                        params.time_step, s.part, s.radius,
                        s.max_step_fraction > 0.0
                            ? fmt::format("stable up to contact_time/{:.4g}", 1.0 / s.max_step_fraction)
                            : std::string("no time step is stable with these contact parameters")));
  }
  require(params.size_ratio >= 1.0, "size_ratio must be >= 1");
  require(params.skin > 0.0, "skin must be > 0");
  require(params.threads >= 1, "threads must be >= 1");
  require(params.friction >= 0.0, "friction must be >= 0");
  const std::size_t n = scene.position.size();
  require(scene.velocity.size() == n && scene.omega.size() == n && scene.species.size() == n,
          "scene arrays must have equal sizes");

  dt_ = params.time_step;
  skin_ = params.skin;
  threads_ = params.threads;
  box_ = Box{scene.length, scene.width};
  gravity_ = scene.gravity;
  floor_wall_ = scene.floor_wall;
  cutoff_ = params.size_ratio + skin_;
  // The conditional minimum image in the loops needs every listed pair, up to the next build,
  // closer than half the box.
  require(box_.length > 2.0 * (cutoff_ + skin_) && box_.width > 2.0 * (cutoff_ + skin_),
          "box length and width must exceed 2 (d_l + 2 skin) = " +
              std::to_string(2.0 * (cutoff_ + skin_)));

  // Masses in units of the small-particle mass: density 6/pi, so m = (2a)^3.
  const double m_s = 1.0, m_l = std::pow(params.size_ratio, 3);
  const double mass[3] = {m_s, m_l, m_s};
  const double radius[3] = {species_radius(small, params.size_ratio),
                            species_radius(large, params.size_ratio),
                            species_radius(base, params.size_ratio)};
  // Two flowing particles: reduced mass and radius; a flowing particle against a fixed base
  // particle: its own mass, the pair's radius; against the wall: its own mass and radius.
  auto pp = [&](int a, int b) {
    const double r_eff = b == wall ? radius[a] : radius[a] * radius[b] / (radius[a] + radius[b]);
    const double m_ij = b >= base ? mass[a] : mass[a] * mass[b] / (mass[a] + mass[b]);
    return Law::pair_params(ContactPair{m_ij, r_eff}, params);
  };
  for (int a = 0; a < 2; ++a) {
    for (int b = a; b < 2; ++b) table_.set(a, b, pp(a, b));
    table_.set(a, base, pp(a, base));
    table_.set(a, wall, pp(a, wall));
  }
  table_.set(base, base, pp(small, base));  // never used: base-base pairs are never searched

  // Particles: flowing first (small, then large), then base, as the scene lists them.
  int n_flow = 0;
  for (std::size_t k = 0; k < n; ++k) {
    const int s = scene.species[k];
    require(s == small || s == large || s == base, "species must be 0, 1 or 2");
    if (s != base) {
      require(n_flow == static_cast<int>(k), "flowing particles must precede base particles");
      ++n_flow;
    }
    if (k > 0 && s == small) require(scene.species[k - 1] == small, "small must precede large");
  }
  p_.resize(n);
  p_.n_flow = n_flow;
  radius_by_id_.resize(n);
  mass_by_id_.resize(n);
  species_by_id_ = scene.species;
  for (std::size_t k = 0; k < n; ++k) {
    const int s = scene.species[k];
    const double a = species_radius(s, params.size_ratio), m = mass[s];
    p_.x[k] = scene.position[k].x() - box_.length * std::floor(scene.position[k].x() / box_.length);
    p_.y[k] = scene.position[k].y() - box_.width * std::floor(scene.position[k].y() / box_.width);
    p_.z[k] = scene.position[k].z();
    p_.vx[k] = s == base ? 0.0 : scene.velocity[k].x();
    p_.vy[k] = s == base ? 0.0 : scene.velocity[k].y();
    p_.vz[k] = s == base ? 0.0 : scene.velocity[k].z();
    p_.wx[k] = s == base ? 0.0 : scene.omega[k].x();
    p_.wy[k] = s == base ? 0.0 : scene.omega[k].y();
    p_.wz[k] = s == base ? 0.0 : scene.omega[k].z();
    p_.radius[k] = a;
    p_.mass[k] = m;
    p_.inv_mass[k] = s == base ? 0.0 : 1.0 / m;
    p_.inv_inertia[k] = s == base ? 0.0 : 1.0 / (0.4 * m * a * a);
    p_.species[k] = s;
    p_.id[k] = static_cast<int>(k);
    radius_by_id_[k] = a;
    mass_by_id_[k] = m;
    if (floor_wall_ && s != base && p_.z[k] < 0.0)
      throw SimulationError(0.0, 0, static_cast<long long>(k), "particle starts below the floor");
  }
  // The base never moves: sort it by cell once, so its partners are read in memory order.
  {
    const CellGrid g = CellGrid::fit(box_.length, box_.width, -1.0, 1.0, cutoff_);
    std::vector<int> order(n - n_flow);
    std::iota(order.begin(), order.end(), n_flow);
    std::stable_sort(order.begin(), order.end(), [&](int a, int b) {
      return g.cell(p_.x[a], p_.y[a], p_.z[a]) < g.cell(p_.x[b], p_.y[b], p_.z[b]);
    });
    std::vector<int> perm(n);
    std::iota(perm.begin(), perm.begin() + n_flow, 0);
    std::copy(order.begin(), order.end(), perm.begin() + n_flow);
    p_.permute_prefix(perm);
  }
  pending_springs_.reset(threads_);
  wxi_x_.assign(n_flow, 0.0);
  wxi_y_.assign(n_flow, 0.0);
  wxi_z_.assign(n_flow, 0.0);
  energy_check_steps_ = std::max<long long>(
      1, std::llround(energy_check_contact_times * params.contact_time / dt_));
  watch_.growth_limit = OverlapWatch::growth_limit_steps(params.contact_time, dt_);
  rebuild();
  compute_forces<true>();
}

void Engine::set_record_contacts(bool on) {
  record_ = on;
  if (on) {
    rec_fx_.resize(nl_.n_slots()), rec_fy_.resize(nl_.n_slots()), rec_fz_.resize(nl_.n_slots());
    rec_on_.resize(nl_.n_slots());
    const std::size_t nb = nl_.base_j.size(), nw = nl_.wall.size();
    brec_fx_.resize(nb), brec_fy_.resize(nb), brec_fz_.resize(nb), brec_on_.resize(nb);
    wrec_fx_.resize(nw), wrec_fy_.resize(nw), wrec_fz_.resize(nw), wrec_on_.resize(nw);
  }
}

void Engine::finish_lists() {
  finish_partition();
  finish_owners();
}

void Engine::finish_partition() {
  builder_.finish(floor_wall_, threads_, nl_);
  const std::size_t ext = p_.size() + nl_.n_ghost();
  acc_.resize(ext);
  recorded_ = false;
  set_record_contacts(record_);
}

void Engine::finish_owners() {
  builder_.finish_owners(nl_);
  packed_.resize(p_.size());
  packed_.pack(p_, 0, static_cast<int>(p_.size()));
}

void Engine::build_lists_and_extend() {
  builder_.prepare(p_, xr_.data(), yr_.data(), zr_.data(), box_, skin_, 1);
  builder_.rows(0);
  finish_lists();
}

void Engine::rebuild() {
  const int old_rows = static_cast<int>(nl_.row.size()) - 1;  // -1: the first build
  const int nf = p_.n_flow;
  pending_springs_.reset(threads_);
  sort_for_rebuild(1, step_);
  permute_share(0, 1);
  save_springs(0, 0, old_rows);
  reference_and_bin(1, step_);
  reference_velocities(0, nf);
  builder_.rows(0);
  pending_springs_.finish(static_cast<int>(p_.size()));
  assemble_lists();
  finish_owners();
  restore_springs(0, nf);
}

void Engine::save_springs(int shard, int begin, int end) {
  if (nl_.row.empty()) return;  // the first build
  SpringStore& springs = pending_springs_;
  const int* __restrict next = new_index_.data();
  // Room for every slot of the rows: the springs are saved without a branch per slot.
  springs.reserve(shard, static_cast<std::size_t>(nl_.row[end] - nl_.row[begin]) +
                             (nl_.base_row[end] - nl_.base_row[begin]));
  const double *xi_x = nl_.xi_x.data(), *xi_y = nl_.xi_y.data(), *xi_z = nl_.xi_z.data();
  const double *bxi_x = nl_.bxi_x.data(), *bxi_y = nl_.bxi_y.data(), *bxi_z = nl_.bxi_z.data();
  for (int i = begin; i < end; ++i) {
    for (int k = nl_.row[i]; k < nl_.row[i + 1]; ++k)
      springs.add_if(shard, xi_x[k] != 0.0 || xi_y[k] != 0.0 || xi_z[k] != 0.0, next[i],
                     next[nl_.j[k]], xi_x[k], xi_y[k], xi_z[k]);
    // Base particles are never re-sorted.
    for (int k = nl_.base_row[i]; k < nl_.base_row[i + 1]; ++k)
      springs.add_if(shard, bxi_x[k] != 0.0 || bxi_y[k] != 0.0 || bxi_z[k] != 0.0, next[i],
                     nl_.base_j[k], bxi_x[k], bxi_y[k], bxi_z[k]);
  }
}

void Engine::sort_for_rebuild(int threads, long long step) {
  const int nf = p_.n_flow;
  const std::size_t n = p_.size();

  // Wrap into the box, then sort the flowing particles by cell (locality in the loops). The
  // wraps' share of the potential energy is kept so that Energy sees unwrapped positions. Few
  // particles wrap between two builds and adding a zero changes no sum, so the shifts are
  // found a block at a time (a loop that vectorises) and only the wraps are added to the sum
  // (a serial chain of adds over every particle was 24 us a build on the soft paper scene).
  {
    constexpr int block = 64;
    double* __restrict x = p_.x.data();
    double* __restrict y = p_.y.data();
    const double length = box_.length, width = box_.width;
    for (int b = 0; b < nf; b += block) {
      const int m = std::min(block, nf - b);
      double kx[block], ky[block];
#pragma omp simd
      for (int q = 0; q < m; ++q) {
        kx[q] = std::floor(x[b + q] / length), ky[q] = std::floor(y[b + q] / width);
        x[b + q] -= length * kx[q];
        y[b + q] -= width * ky[q];
      }
      for (int q = 0; q < m; ++q)
        if (kx[q] != 0.0 || ky[q] != 0.0)
          unwrap_potential_ -= p_.mass[b + q] * (gravity_.x() * length * kx[q] +
                                                 gravity_.y() * width * ky[q]);
    }
  }
  // The skin of this build, from how long the last list lasted (flow_ is still the last build's).
  if (params_.adaptive_skin && step > flow_.bound.step)
    set_skin(AdaptiveSkin{params_.skin}.next(skin_, step - flow_.bound.step));
  cell_order(p_, box_, cutoff_, order_);
  new_index_.resize(nf);
  for (int k = 0; k < nf; ++k) new_index_[order_.order[k]] = k;

  // What permute_share needs, allocated here so that nothing allocates in the shared phase.
  permuted_.clear();
  // The forces and torques are not permuted: inside advance() the kicks read them from the
  // pair loop's records, which the force loop rewrites in the new order, and the arrays are
  // set from those after the last step (every rebuild is followed by a force evaluation).
  for (auto* v : p_.doubles())
    if (v != &p_.fx && v != &p_.fy && v != &p_.fz && v != &p_.tx && v != &p_.ty && v != &p_.tz)
      permuted_.push_back(v);
  for (auto* v : {&wxi_x_, &wxi_y_, &wxi_z_}) permuted_.push_back(v);
  permute_scratch_.resize(threads);
  for (auto& w : permute_scratch_) w.resize(nf);
  permute_int_scratch_.resize(nf);
  xr_.resize(n);
  yr_.resize(n);
  zr_.resize(n);
  ur_.resize(nf);
  vr_.resize(nf);
}

// Array a of the re-sort goes to thread a % threads; the positions also become the reference
// positions (xr_, yr_, zr_), by the thread that permuted them. The integer arrays are the last
// thread's: it has one double array fewer wherever the count does not divide.
void Engine::permute_share(int thread, int threads) {
  const int nf = p_.n_flow;
  const int* __restrict perm = order_.order.data();
  double* __restrict tmp = permute_scratch_[thread].data();
  for (std::size_t a = thread; a < permuted_.size(); a += threads) {
    std::vector<double>& v = *permuted_[a];
    for (int k = 0; k < nf; ++k) tmp[k] = v[perm[k]];
    std::copy(tmp, tmp + nf, v.begin());
    std::vector<double>* ref = &v == &p_.x ? &xr_ : &v == &p_.y ? &yr_ : &v == &p_.z ? &zr_ : nullptr;
    if (ref) std::copy(v.begin(), v.end(), ref->begin());
  }
  if (thread == threads - 1) {
    int* __restrict itmp = permute_int_scratch_.data();
    for (auto* v : {&p_.species, &p_.id}) {
      for (int k = 0; k < nf; ++k) itmp[k] = (*v)[perm[k]];
      std::copy(itmp, itmp + nf, v->begin());
    }
  }
}

void Engine::reference_and_bin(int ranges, long long step) {
  flow_ = FlowReference::measure(p_, flow_bin, step);
  flow_.finish(p_);
  builder_.prepare(p_, xr_.data(), yr_.data(), zr_.data(), box_, skin_, ranges, &order_);
}

void Engine::reference_velocities(int begin, int end) {
  for (int i = begin; i < end; ++i) flow_.at(zr_[i], ur_[i], vr_[i]);
}

void Engine::set_skin(double skin) {
  skin_ = skin;
  cutoff_ = params_.size_ratio + skin_;
}

void Engine::set_reference_velocities() {
  const int nf = p_.n_flow;
  flow_.finish(p_);
  ur_.resize(nf);
  vr_.resize(nf);
  reference_velocities(0, nf);
}

void Engine::assemble_lists() {
  try {
    finish_partition();
  } catch (const SimulationError&) {
    throw;
  } catch (const std::runtime_error& e) {
    throw SimulationError(t_, step_, -1, e.what());
  }
  ++rebuilds_;
}

// Every slot of the rows zeroed, then each saved spring of a row put into its slot. A row's
// springs are its touching pairs, a few of its slots: searching a slot for each spring takes
// fewer (and better predicted) branches than searching the springs for each slot. The rows'
// keys are the lower ones of their pairs (half list j > i; base particles come after the
// flowing ones), so every spring is found as saved, oriented for the row.
void Engine::restore_springs(int begin, int end) {
  const SpringStore& springs = pending_springs_;
  const int nf = p_.n_flow;
  double *xi_x = nl_.xi_x.data(), *xi_y = nl_.xi_y.data(), *xi_z = nl_.xi_z.data();
  double *bxi_x = nl_.bxi_x.data(), *bxi_y = nl_.bxi_y.data(), *bxi_z = nl_.bxi_z.data();
  const int *j = nl_.j.data(), *base_j = nl_.base_j.data();
  for (int i = begin; i < end; ++i) {
    const int k0 = nl_.row[i], k1 = nl_.row[i + 1];
    const int b0 = nl_.base_row[i], b1 = nl_.base_row[i + 1];
    for (int k = k0; k < k1; ++k) xi_x[k] = xi_y[k] = xi_z[k] = 0.0;
    for (int k = b0; k < b1; ++k) bxi_x[k] = bxi_y[k] = bxi_z[k] = 0.0;
    for (const SpringStore::Record& s : springs.of(i)) {
      if (s.hi < nf) {
        int k = k0;
        while (k < k1 && j[k] != s.hi) ++k;
        if (k < k1) xi_x[k] = s.x, xi_y[k] = s.y, xi_z[k] = s.z;
      } else {
        int k = b0;
        while (k < b1 && base_j[k] != s.hi) ++k;
        if (k < b1) bxi_x[k] = s.x, bxi_y[k] = s.y, bxi_z[k] = s.z;
      }
    }
  }
}

template <bool Record>
double Engine::force_phase(int t, double spring_dt, bool set_records) {
  const int n = static_cast<int>(p_.size());
  ForceView<Law> v{p_.x.data(),  p_.y.data(),  p_.z.data(),  p_.vx.data(), p_.vy.data(),
              p_.vz.data(), p_.wx.data(), p_.wy.data(), p_.wz.data(), p_.radius.data(),
              p_.species.data(), acc_.data(), packed_.data(), box_.length, box_.width, spring_dt,
              &table_, params_.lever_arm == LeverArm::lammps ? 0.0 : 1.0};
  SlotRecord rec{rec_fx_.data(), rec_fy_.data(), rec_fz_.data(), rec_on_.data()};
  SlotRecord brec{brec_fx_.data(), brec_fy_.data(), brec_fz_.data(), brec_on_.data()};
  SlotRecord wrec{wrec_fx_.data(), wrec_fy_.data(), wrec_fz_.data(), wrec_on_.data()};
  const double gx = gravity_.x(), gy = gravity_.y(), gz = gravity_.z();
  const int b = nl_.part[t], e = nl_.part[t + 1];
  if (set_records)
    for (int i = b; i < e; ++i)
      ForceAccumulator::set_body_force(acc_.record(i), p_.mass[i], gx, gy, gz);
  for (int g = n + nl_.ghost_part[t]; g < n + nl_.ghost_part[t + 1]; ++g)
    std::fill_n(acc_.record(g), ForceAccumulator::stride, 0.0);
  double w = contact_rows<Law, Record, true>(v, b, e, nl_.row.data(), nl_.owner.data(),
                                             nl_.j.data(), nl_.write.data(), nl_.xi_x.data(),
                                             nl_.xi_y.data(), nl_.xi_z.data(), rec);
  w = std::max(w, contact_rows<Law, Record, false>(v, b, e, nl_.base_row.data(),
                                                   nl_.base_owner.data(), nl_.base_j.data(),
                                                   nullptr, nl_.bxi_x.data(), nl_.bxi_y.data(),
                                                   nl_.bxi_z.data(), brec));
  w = std::max(w, wall_contacts<Law, Record>(v, nl_.wall.data(), nl_.wall_part[t],
                                             nl_.wall_part[t + 1], wxi_x_.data(), wxi_y_.data(),
                                             wxi_z_.data(), wrec));
  return w;
}

// After the barrier that ends the force loops: the ghosts onto the own kick range, in ghost
// order, then (copy) that range's sums into Particles' arrays.
void Engine::ghost_phase(int t, bool copy) {
  const int n = static_cast<int>(p_.size());
  for (int q = nl_.ghost_apply_part[t]; q < nl_.ghost_apply_part[t + 1]; ++q) {
    const int g = nl_.ghost_apply[q];
    double* r = acc_.record(nl_.ghost_target[g]);
    const double* h = acc_.record(n + g);
    for (int c : {0, 1, 2, 4, 5, 6}) r[c] += h[c];
  }
  if (!copy) return;
  double* __restrict fx = p_.fx.data();
  double* __restrict fy = p_.fy.data();
  double* __restrict fz = p_.fz.data();
  double* __restrict tx = p_.tx.data();
  double* __restrict ty = p_.ty.data();
  double* __restrict tz = p_.tz.data();
  const double* __restrict r = acc_.data();
  constexpr int s = ForceAccumulator::stride;
  for (int i = nl_.kick_part[t]; i < nl_.kick_part[t + 1]; ++i) {
    fx[i] = r[s * i], fy[i] = r[s * i + 1], fz[i] = r[s * i + 2];
    tx[i] = r[s * i + 4], ty[i] = r[s * i + 5], tz[i] = r[s * i + 6];
  }
}

template <bool Record>
void Engine::compute_forces() {
  double worst = -HUGE_VAL;
  int team = threads_;
#pragma omp parallel num_threads(threads_) if (threads_ > 1) reduction(max : worst)
  {
    const int t = omp_get_thread_num();
    if (t == 0) team = omp_get_num_threads();
    if (omp_get_num_threads() == threads_) {
      worst = std::max(worst, force_phase<Record>(t, 0.0, true));
#pragma omp barrier
      ghost_phase(t);
    }
  }
  if (team != threads_) std::rethrow_exception(team_error(team));
  recorded_ = Record;
  watch_.growth = 0;  // a lone evaluation continues no growth
  if (watch_.observe(worst) == OverlapWatch::Verdict::above_limit)
    throw_overlap(OverlapWatch::Verdict::above_limit);
}

// The row ranges and the barrier need the team that was asked for; OpenMP may start fewer
// (OMP_DYNAMIC, OMP_THREAD_LIMIT, a nested region). Every thread of a region sees the same team
// size, so all skip the work alike and the region ends with this error.
std::exception_ptr Engine::team_error(int team) const {
  return std::make_exception_ptr(std::runtime_error(fmt::format(
      "dem::Engine: OpenMP started {} of the {} threads asked (OMP_DYNAMIC, OMP_THREAD_LIMIT or "
      "a nested parallel region?)", team, threads_)));
}

void Engine::throw_overlap(OverlapWatch::Verdict why) const {
  const std::string cause =
      why == OverlapWatch::Verdict::keeps_growing
          ? fmt::format("it grew at each of the last {} steps, longer than any contact keeps "
                        "closing (max(t_c, 2 sqrt(d_s/g))/dt = {} steps): a blow-up, not a soft "
                        "contact (is dem.time_step too large for dem.contact_time?)",
                        watch_.growth, watch_.growth_limit)
          : fmt::format("above {:.0f}% of the smaller diameter, where no contact law holds: a "
                        "blow-up, not a soft contact (is dem.time_step too large for "
                        "dem.contact_time?)",
                        100 * watch_.limit);
  double worst = -1.0;
  int wi = -1, wj = -2;  // wj: a partner's internal index, or -1 for the floor wall
  for (int i = 0; i < p_.n_flow; ++i) {
    auto check = [&](int j) {
      const double dx = box_.nearest_x(p_.x[i] - p_.x[j]), dy = box_.nearest_y(p_.y[i] - p_.y[j]);
      const double dz = p_.z[i] - p_.z[j];
      const double delta = p_.radius[i] + p_.radius[j] - std::sqrt(dx * dx + dy * dy + dz * dz);
      const double rel = delta / (2.0 * std::min(p_.radius[i], p_.radius[j]));
      if (!(rel <= worst)) worst = rel, wi = i, wj = j;
    };
    for (int k = nl_.row[i]; k < nl_.row[i + 1]; ++k) check(nl_.j[k]);
    for (int k = nl_.base_row[i]; k < nl_.base_row[i + 1]; ++k) check(nl_.base_j[k]);
    if (floor_wall_) {
      const double rel = (p_.radius[i] - p_.z[i]) / (2.0 * p_.radius[i]);
      if (!(rel <= worst)) worst = rel, wi = i, wj = -1;
    }
  }
  if (wi < 0) throw SimulationError(t_, step_, -1, "overlap " + cause);
  const std::string partner =
      wj == -1 ? std::string("the floor wall") : fmt::format("particle {}", p_.id[wj]);
  throw SimulationError(t_, step_, p_.id[wi],
                        fmt::format("overlap {:.3g}% of the smaller diameter with {}: {}",
                                    100 * worst, partner, cause));
}

Energy Engine::energy() const {
  Energy e;
  const int nf = p_.n_flow;
  const double gx = gravity_.x(), gy = gravity_.y(), gz = gravity_.z();
  for (int i = 0; i < nf; ++i) {
    const double m = p_.mass[i], inertia = 1.0 / p_.inv_inertia[i];
    e.kinetic += 0.5 * m * (p_.vx[i] * p_.vx[i] + p_.vy[i] * p_.vy[i] + p_.vz[i] * p_.vz[i]) +
                 0.5 * inertia * (p_.wx[i] * p_.wx[i] + p_.wy[i] * p_.wy[i] + p_.wz[i] * p_.wz[i]);
    e.potential -= m * (gx * p_.x[i] + gy * p_.y[i] + gz * p_.z[i]);
  }
  e.potential += unwrap_potential_;
  auto spring = [&](int i, int j, double xx, double xy, double xz) {
    const double dx = box_.nearest_x(p_.x[i] - p_.x[j]), dy = box_.nearest_y(p_.y[i] - p_.y[j]);
    const double dz = p_.z[i] - p_.z[j];
    const double delta = p_.radius[i] + p_.radius[j] - std::sqrt(dx * dx + dy * dy + dz * dz);
    if (delta <= 0.0) return 0.0;
    return Law::elastic_energy(table_(p_.species[i], p_.species[j]), delta, {xx, xy, xz});
  };
  for (int i = 0; i < nf && !nl_.row.empty(); ++i) {
    for (int k = nl_.row[i]; k < nl_.row[i + 1]; ++k)
      e.elastic += spring(i, nl_.j[k], nl_.xi_x[k], nl_.xi_y[k], nl_.xi_z[k]);
    for (int k = nl_.base_row[i]; k < nl_.base_row[i + 1]; ++k)
      e.elastic += spring(i, nl_.base_j[k], nl_.bxi_x[k], nl_.bxi_y[k], nl_.bxi_z[k]);
    const double delta = p_.radius[i] - p_.z[i];
    if (floor_wall_ && delta > 0.0) {
      e.elastic += Law::elastic_energy(table_(p_.species[i], wall), delta,
                                       {wxi_x_[i], wxi_y_[i], wxi_z_[i]});
    }
  }
  return e;
}

// Only dissipation (dashpots, sliding) may lower the mechanical energy; velocity Verlet's error
// is a bounded oscillation of a fraction of the contacts' energy. The reference is the lowest
// energy seen, so a slow creep is caught as surely as an exponential blow-up.
void Engine::check_energy() {
  const Energy e = energy();
  const double total = e.total();
  if (!std::isfinite(total)) throw SimulationError(t_, step_, -1, "non-finite mechanical energy");
  if (energy_ref_valid_) {
    const double rise = total - energy_ref_;
    const double allowed = energy_rise_tolerance * (e.kinetic + e.elastic) + 1e-9 * p_.n_flow;
    if (rise > allowed)
      throw SimulationError(
          t_, step_, -1,
          fmt::format("mechanical energy rose by {:.3g} (kinetic {:.3g}, elastic {:.3g}; "
                      "m_s g d_s units) over {} steps with no source: a blow-up, not soft "
                      "contacts (is dem.time_step too large for dem.contact_time?)",
                      rise, e.kinetic, e.elastic, step_ - energy_ref_step_));
    energy_ref_ = std::min(energy_ref_, total);
  } else {
    energy_ref_ = total;
    energy_ref_valid_ = true;
  }
  energy_ref_step_ = step_;
}

void Engine::step() { advance(1); }

// In chunks of at most one energy-check interval: the check needs full-step velocities, which
// exist between regions.
void Engine::advance(long long n) {
  if (!energy_ref_valid_) check_energy();  // the first reference
  while (n > 0) {
    const long long chunk =
        std::clamp<long long>(energy_ref_step_ + energy_check_steps_ - step_, 1, n);
    if (record_) advance_impl<true>(chunk); else advance_impl<false>(chunk);
    n -= chunk;
    if (step_ - energy_ref_step_ >= energy_check_steps_) check_energy();
  }
}

// One parallel region for all n steps (a region per phase would cost a fork and join each).
// Per step, two barriers: kick + drift of the own kick range; barrier; rebuild once the list may
// miss a pair (FlowReference::holds; the partner search shared); forces of the own rows;
// barrier; overlap check, ghosts onto the own kick range and the closing kick (but for the last
// step done in the next step's kick + drift pass, bit for bit the same). The next step's kick +
// drift touches only the own kick range, so it needs no barrier before it. Every thread takes
// the same branches from the same shared values, so the barriers always match.
template <bool Record>
void Engine::advance_impl(long long n) {
  if (n <= 0) return;
  const double h = 0.5 * dt_;
  const double gravity[3] = {gravity_.x(), gravity_.y(), gravity_.z()};
  const long long step0 = step_;  // read before the region: thread 0 writes step_ inside it
  std::vector<double> moved(threads_, 0.0), overlap(threads_, 0.0);
  std::exception_ptr error;
  std::vector<std::exception_ptr> save_error(threads_);  // each thread's own, read by thread 0
  // The last thread's shares of the serial phases; read after the barrier that ends them.
  std::exception_ptr sort_error, owners_error;
  Barrier barrier(threads_);
#pragma omp parallel num_threads(threads_) if (threads_ > 1)
  {
    const int t = omp_get_thread_num();
    // A smaller team than asked skips the steps (team_error).
    const int team = omp_get_num_threads();
    if (team != threads_ && t == 0) error = team_error(team);
    // Every thread keeps the detector's state from the same shared values, so all take the
    // same branch; thread 0 writes it back.
    OverlapWatch watch = watch_;
    for (long long s = 0; s < n && team == threads_; ++s) {
      const long long step = step0 + s + 1;  // the step the drifted positions belong to
      // Read before the first barrier: thread 0 may rebuild below, changing them, while
      // another thread still decides whether to rebuild.
      const FlowReference::Bound bound = flow_.bound;
      const double skin = skin_, cutoff = cutoff_;
      const double tau = static_cast<double>(step - bound.step) * dt_;
      moved[t] = kick_drift(p_, xr_.data(), yr_.data(), zr_.data(), ur_.data(), vr_.data(), tau,
                            nl_.kick_part[t], nl_.kick_part[t + 1], h, dt_, packed_.data(),
                            s > 0, s > 0 ? acc_.data() : nullptr, gravity);
      barrier.arrive_and_wait();
      double worst = 0.0;
      for (double m : moved) worst = std::max(worst, m);  // +inf: a non-finite state
      const bool rebuilt =
          !std::isfinite(worst) || !bound.holds(std::sqrt(worst), tau, skin, cutoff, box_);
      if (rebuilt) {
        // The rebuild, in six phases between barriers: thread 0 wraps and finds the new
        // order; every thread permutes its share of the arrays and saves the springs of its
        // own rows of the old list (by the particles' new indices); thread 0 measures the
        // reference flow and bins while the last thread sorts the saved springs; every thread
        // sets its share of the reference velocities and finds the partners of the chunks of
        // new rows it claims; thread 0 assembles the lists while the last thread fills the
        // slots' owners and packs the positions; every thread restores the springs of its own
        // new rows (which only it reads in the force loop, so no barrier follows). One thread
        // works alone only where the work is a scan that cannot be split without changing its
        // order.
        auto alone = [&](auto&& work) {
          if (t == 0 && !error) {
            try {
              work();
            } catch (...) {
              error = std::current_exception();
            }
          }
          barrier.arrive_and_wait();
        };
        alone([&] {
          check_state(worst);
          sort_for_rebuild(threads_, step);
        });
        if (!error) {
          permute_share(t, threads_);
          try {
            pending_springs_.clear(t);
            save_springs(t, nl_.part[t], nl_.part[t + 1]);
          } catch (...) {
            save_error[t] = std::current_exception();  // std::bad_alloc
          }
        }
        barrier.arrive_and_wait();
        // Where thread 0 works alone, the last thread takes what does not depend on it (with
        // one thread, thread 0 does both): here the saved springs' sort. It does not read
        // `error`, which thread 0 may be writing meanwhile: its work is safe after a failed
        // phase too (it reads only what exists either way), and the region ends after it.
        const int helper = threads_ - 1;
        auto help = [&](std::exception_ptr& failure, auto&& work) {
          if (t == helper && helper > 0) {
            try {
              work();
            } catch (...) {
              failure = std::current_exception();  // std::bad_alloc
            }
          }
        };
        auto sort_springs = [&] { pending_springs_.finish(static_cast<int>(p_.size())); };
        help(sort_error, sort_springs);
        alone([&] {
          for (const auto& e : save_error)
            if (e) std::rethrow_exception(e);
          reference_and_bin(threads_ > 1 ? threads_ * search_chunks_per_thread : 1, step);
          search_claims_.reset(builder_.ranges(), threads_);
          if (helper == 0) sort_springs();
        });
        if (!error) {
          const int nf = p_.n_flow;
          reference_velocities(static_cast<int>(static_cast<long long>(nf) * t / threads_),
                               static_cast<int>(static_cast<long long>(nf) * (t + 1) / threads_));
          for (int r; (r = search_claims_.claim(t)) >= 0;) builder_.rows(r);
        }
        barrier.arrive_and_wait();
        // The slots' owners and the packed positions, while thread 0 joins the lists.
        help(owners_error, [&] { finish_owners(); });
        alone([&] {
          if (sort_error) std::rethrow_exception(sort_error);
          assemble_lists();
          if (helper == 0) finish_owners();
        });
        if (error || owners_error) break;
        restore_springs(nl_.part[t], nl_.part[t + 1]);
      }
      // The kick set the particles' records (kick_drift), but for the first step's (it read
      // the arrays) and after a rebuild (the records are in the old order).
      overlap[t] = force_phase<Record>(t, dt_, s == 0 || rebuilt);
      barrier.arrive_and_wait();
      if (t == 0) {
        step_ = step;
        t_ = static_cast<double>(step) * dt_;
      }
      double over = -HUGE_VAL;
      for (double o : overlap) over = std::max(over, o);  // NaN-safe: NaN never wins a max
      for (double o : overlap) if (o != o) over = o;
      const OverlapWatch::Verdict verdict = watch.observe(over);
      if (verdict != OverlapWatch::Verdict::ok) {
        barrier.arrive_and_wait();  // step_ and t_ are set
        if (t == 0) {
          watch_ = watch;
          try {
            throw_overlap(verdict);
          } catch (...) {
            error = std::current_exception();
          }
        }
        break;
      }
      // The sums go into Particles' arrays after the last step only: until then the next
      // step's kick reads them from the records.
      ghost_phase(t, s + 1 == n);
      // The closing kick; inside the region it is the next step's opening pass (kick_drift).
      if (s + 1 == n) kick(p_, nl_.kick_part[t], nl_.kick_part[t + 1], h);
    }
    if (t == 0) watch_ = watch;
  }
  recorded_ = Record;
  if (error) std::rethrow_exception(error);
  if (owners_error) std::rethrow_exception(owners_error);
}

// Called before a rebuild: a non-finite state or a flowing particle below the floor is fatal.
void Engine::check_state(double worst_move) const {
  const int nf = p_.n_flow;
  if (!std::isfinite(worst_move)) {
    for (int i = 0; i < nf; ++i)
      if (!std::isfinite(p_.x[i] + p_.y[i] + p_.z[i] + p_.vx[i] + p_.vy[i] + p_.vz[i]))
        throw SimulationError(t_ + dt_, step_ + 1, p_.id[i], "non-finite position or velocity");
    throw SimulationError(t_ + dt_, step_ + 1, -1, "non-finite state");
  }
  if (floor_wall_)
    for (int i = 0; i < nf; ++i)
      if (p_.z[i] < 0.0)
        throw SimulationError(t_ + dt_, step_ + 1, p_.id[i],
                              fmt::format("centre below the floor wall, by {:.3g}% of its diameter",
                                          -100 * p_.z[i] / (2 * p_.radius[i])));
}

namespace {
std::vector<Eigen::Vector3d> by_id(const Particles& p, const std::vector<double>& x,
                                   const std::vector<double>& y, const std::vector<double>& z) {
  std::vector<Eigen::Vector3d> out(p.size());
  for (std::size_t k = 0; k < p.size(); ++k) out[p.id[k]] = Eigen::Vector3d(x[k], y[k], z[k]);
  return out;
}
}  // namespace

std::vector<Eigen::Vector3d> Engine::positions() const { return by_id(p_, p_.x, p_.y, p_.z); }
std::vector<Eigen::Vector3d> Engine::velocities() const { return by_id(p_, p_.vx, p_.vy, p_.vz); }
std::vector<Eigen::Vector3d> Engine::angular_velocities() const {
  return by_id(p_, p_.wx, p_.wy, p_.wz);
}
std::vector<Eigen::Vector3d> Engine::forces() const { return by_id(p_, p_.fx, p_.fy, p_.fz); }

}  // namespace sift::dem

namespace sift::dem {
// settle.cpp recomputes the forces of the settled state.
template void Engine::compute_forces<true>();
}  // namespace sift::dem
