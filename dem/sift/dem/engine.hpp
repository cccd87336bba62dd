#pragma once
// The DEM engine: spheres with rotation under tilted gravity in a box periodic in x and y, on a
// base of fixed particles and a flat floor wall at z = 0 (DESIGN §2). Built from DemParams
// (the chute scene, deterministic from the seed) or from an explicit Scene (tests).
//
// Public particle indices ("ids") are those of the Scene: flowing small, flowing large, base.
// Internally the flowing particles are re-sorted by cell at each neighbour-list rebuild; every
// accessor below speaks ids. Results are bitwise deterministic for a given thread count.
//
// Failures throw sift::SimulationError{t, step, particle id, what} (t in the engine's scaled time)
// when the physics is broken, not when contacts are merely soft (see "Failure detector" below):
// a non-finite state, an overlap beyond OverlapWatch::limit, an overlap that keeps growing step after
// step for longer than a contact lasts, mechanical energy that rises without a source, or a
// flowing particle below the floor.
#include "sift/dem/contact/linear_spring_dashpot.hpp"
#include "sift/dem/contact/pair_table.hpp"
#include "sift/dem/dem_params.hpp"
#include "sift/dem/failure/overlap_watch.hpp"
#include "sift/dem/force/force_accumulator.hpp"
#include "sift/dem/force/packed_positions.hpp"
#include "sift/dem/neighbor/flow_reference.hpp"
#include "sift/dem/neighbor/neighbor_list.hpp"
#include "sift/dem/neighbor/spring_store.hpp"
#include "sift/dem/parallel/chunk_claims.hpp"
#include "sift/dem/particles.hpp"
#include "sift/dem/rng.hpp"
#include "sift/dem/scene/scene.hpp"
#include "sift/dem/state.hpp"
#include "sift/error.hpp"

#include <Eigen/Core>
#include <exception>
#include <stdexcept>
#include <string>
#include <vector>

namespace sift::dem {

// The settling phase before t = 0 (Engine::settle): how a loose packing is brought to rest.
struct SettleOptions {
  double max_speed = 1.0;   // speeds capped at this (sqrt(g d_s)) while settling
  double rest_speed = 0.05; // at rest: the rms speed of the flowing particles below this ...
  double rest_time = 1.0;   // ... for this long (sqrt(d_s/g)) without a break
  double max_time = 200.0;  // give up settling after this long (converged = false)
};

struct SettleResult {
  double time = 0.0;        // settling time spent before t = 0
  long long steps = 0;
  double final_rms_speed = 0.0;
  double peak_overlap = 0.0;  // largest overlap while settling, of the smaller diameter
  bool converged = false;
};

// Mechanical energy in scaled units (small-particle mass, d_s, sqrt(d_s/g)): kinetic
// (translation + rotation), gravitational potential -sum m g.r with r unwrapped across the
// periodic sides, and the energy stored in the normal and tangential springs.
struct Energy {
  double kinetic = 0.0, potential = 0.0, elastic = 0.0;
  double total() const { return kinetic + potential + elastic; }
};

class Engine {
 public:
  using Law = LinearSpringDashpot;
  static constexpr int floor_wall_id = sift::floor_wall;  // sift/species.hpp

  // Failure detector. Soft contacts overlap: the paper's t_c = 4e-4 s reaches 8-12% of d_s in
  // flow, a binary collision at speed v about v t_c / (pi d). None of that stops a run. A run
  // stops when
  //   - an overlap exceeds OverlapWatch::limit of the smaller diameter (no contact law is valid),
  //   - the largest overlap is above OverlapWatch::watch and has grown at every step for longer than
  //     any contact keeps closing (OverlapWatch::growth_limit_steps: max(t_c, 2 sqrt(d_s/g))/dt;
  //     a collision closes for t_c/2, an enduring contact as long as the flow loads it),
  //   - the mechanical energy (Energy::total, which only dissipation may lower) rose between two
  //     checks (every energy_check_contact_times contact times) by more than
  //     energy_rise_tolerance of the kinetic + elastic energy: a source that is not there,
  //   - or the state is not finite, or a flowing particle is below the floor.
  static constexpr double energy_check_contact_times = 10.0;
  static constexpr double energy_rise_tolerance = 0.1;
  // Bin height (d_s) of the reference flow that decides when the neighbour list is rebuilt
  // (FlowReference): fine enough to follow the shear, coarse enough for well-filled bins.
  static constexpr double flow_bin = 1.0;

  explicit Engine(const DemParams& params);
  Engine(const DemParams& params, const Scene& scene);

  void step();
  void advance(long long n);

  double time() const { return t_; }
  long long step_count() const { return step_; }
  double dt() const { return dt_; }
  long long rebuild_count() const { return rebuilds_; }
  double skin() const { return skin_; }  // of the present list (DemParams::adaptive_skin)

  // Largest overlap of the last step, and the largest since reset_peak_overlap(), relative to
  // the smaller diameter of each pair.
  double last_overlap() const { return watch_.last; }
  double peak_overlap() const { return watch_.peak; }
  void reset_peak_overlap() { watch_.reset_peak(); }
  Energy energy() const;

  // Brings the packing to rest before the run: steps under the normal component of gravity only
  // (g_z; the base is level), with every speed capped at max_speed so that nothing lands harder
  // than a gentle touch, until the packing is at rest (rms speed below rest_speed for rest_time;
  // a few rattlers in their cages do not count); then velocities and spins are
  // zeroed and the clock is set to t = 0, step 0. The contact law and parameters are the run's.
  SettleResult settle(const SettleOptions& options);

  int n_particles() const { return static_cast<int>(p_.size()); }
  int n_flow() const { return p_.n_flow; }
  int n_base() const { return p_.n_base(); }
  double length() const { return box_.length; }
  double width() const { return box_.width; }
  Eigen::Vector3d gravity() const { return gravity_; }
  const DemParams& params() const { return params_; }
  const PairTable<Law::Params>& pair_table() const { return table_; }
  // Internal-order particle data (p.id[k] is the id of internal particle k), and the lists.
  const Particles& particles() const { return p_; }
  const NeighborList& neighbor_list() const { return nl_; }

  // Per-particle data in id order.
  std::vector<Eigen::Vector3d> positions() const;
  std::vector<Eigen::Vector3d> velocities() const;
  std::vector<Eigen::Vector3d> angular_velocities() const;
  std::vector<Eigen::Vector3d> forces() const;  // total: contacts + gravity
  std::vector<double> radii() const { return radius_by_id_; }
  std::vector<double> masses() const { return mass_by_id_; }
  std::vector<int> species() const { return species_by_id_; }

  // Contact listing needs the forces of the last step kept per contact. Recording is on by
  // default (it costs a few stores a contact, 1-4% of a step); switch it off for runs that never
  // list contacts. Switching it on takes effect from the next step.
  void set_record_contacts(bool on);
  bool contacts_recorded() const { return recorded_; }

  // Calls f(i, j, force_on_i_from_j, contact_point) once per touching pair of the current state,
  // ids for i and j, j == floor_wall_id for the floor wall; i is always a flowing particle.
  // Throws std::logic_error if the last force evaluation was not recorded (recording off, or no
  // step taken since restore_state).
  template <class F>
  void for_each_contact(F&& f) const;

  State save_state() const;
  void restore_state(const State& s);

 private:
  // A rebuild in phases, so that the threads of a parallel region share all but three short
  // scans: sort_for_rebuild (one thread), permute_share and save_springs (each thread its share
  // of the arrays and its own rows of the old list), reference_and_bin (one thread, while
  // another sorts the saved springs: SpringStore::finish), reference_velocities and the
  // builder's rows (chunks of the new rows, dealt out as the threads ask), assemble_lists (one
  // thread, while another runs finish_owners), restore_springs (each thread its own rows of the
  // new list).
  // rebuild() runs them all on one thread.
  void rebuild();
  // The touching pairs' springs of rows [begin, end) of the old list, kept into shard `shard`
  // by the pair's new internal indices (new_index_): the slots are about to be renumbered, and
  // restore_springs then reads the store in row order, near in memory, where ids were random.
  void save_springs(int shard, int begin, int end);
  // Wrap, skin, the new cell order (order_, new_index_) and the buffers of the phases after it,
  // for `threads` threads; `step` is the step the current positions belong to.
  void sort_for_rebuild(int threads, long long step);
  // Thread `thread`'s share of the re-sort: arrays thread, thread + threads, ... (bitwise the
  // same whatever the split: each array is copied, not summed).
  void permute_share(int thread, int threads);
  // The reference flow of the new order, and the partner search's cells (the re-sort's own
  // binning where the grids agree).
  void reference_and_bin(int ranges, long long step);
  void reference_velocities(int begin, int end);  // ur_, vr_ of flowing particles [begin, end)
  void set_reference_velocities();  // ur_, vr_ from flow_ at the reference heights
  void set_skin(double skin);       // skin_ and cutoff_
  // finish_partition, its errors as SimulationError (after the springs' sort; finish_owners
  // is the caller's, on this thread or another).
  void assemble_lists();
  void restore_springs(int begin, int end);  // rows [begin, end) of the new list
  void finish_lists();       // finish_partition, then finish_owners
  void finish_partition();   // the lists joined, partitions, ghosts; the force sums sized
  void finish_owners();      // the slots' owners, the springs sized, the positions packed
  void build_lists_and_extend();
  // The forces of the current state, outside a step (at the start, after settling): the
  // springs are not advanced, as no time passes (LAMMPS's setup does the same).
  template <bool Record>
  void compute_forces();
  template <bool Record>
  void advance_impl(long long n);
  // spring_dt: the time the tangential springs are advanced by (dt in a step, 0 outside one).
  template <bool Record>
  // set_records: set the own rows' records to the body force first (else the kick did).
  double force_phase(int thread, double spring_dt, bool set_records);
  // The ghosts onto the thread's kick range; copy: then its sums into Particles' arrays.
  void ghost_phase(int thread, bool copy = true);
  void check_state(double worst_move) const;
  // The error of a parallel region whose team has `team` threads instead of threads_.
  std::exception_ptr team_error(int team) const;
  void check_energy();
  // Throws the SimulationError of a detected blow-up, naming the pair with the largest overlap.
  [[noreturn]] void throw_overlap(OverlapWatch::Verdict why) const;

  DemParams params_;
  PairTable<Law::Params> table_;
  Box box_;
  Eigen::Vector3d gravity_;
  bool floor_wall_ = true;
  double dt_ = 0, skin_ = 0, cutoff_ = 0;
  int threads_ = 1;

  Particles p_;
  PackedPositions packed_;  // p_'s x, y, z, radius per particle, for the pair loop
  ForceAccumulator acc_;    // the pair loop's sums (particles, then ghosts); into p_ after advance
  NeighborList nl_;
  NeighborBuilder builder_;
  // The partner search on several threads runs in chunks of rows dealt out as it goes
  // (ChunkClaims): a split fixed in advance left one thread waiting 78-130 us a build for the
  // other (soft paper state, Zen 5), whichever core was slower that hour. The lists are the
  // same however the rows are chunked (NeighborBuilder).
  static constexpr int search_chunks_per_thread = 32;
  ChunkClaims search_claims_;
  SpringStore pending_springs_;  // springs by internal index across a rebuild
  std::vector<int> new_index_;   // flowing particle's index after the last re-sort, by old index
  CellOrder order_;               // the last re-sort
  std::vector<std::vector<double>*> permuted_;            // the arrays the re-sort permutes
  std::vector<std::vector<double>> permute_scratch_;      // one per thread
  std::vector<int> permute_int_scratch_;
  std::vector<double> xr_, yr_, zr_;        // positions at the last build, internal order
  FlowReference flow_;                      // the reference flow of the last build ...
  std::vector<double> ur_, vr_;             // ... at each flowing particle's reference height
  std::vector<double> wxi_x_, wxi_y_, wxi_z_;  // floor-wall springs, per flowing particle
  std::vector<double> radius_by_id_, mass_by_id_;
  std::vector<int> species_by_id_;

  bool record_ = true, recorded_ = false;
  std::vector<double> rec_fx_, rec_fy_, rec_fz_, brec_fx_, brec_fy_, brec_fz_, wrec_fx_,
      wrec_fy_, wrec_fz_;
  std::vector<unsigned char> rec_on_, brec_on_, wrec_on_;

  long long step_ = 0, rebuilds_ = 0;
  double t_ = 0;
  // Failure detector state (read only by it: the trajectory never depends on it).
  OverlapWatch watch_;
  double unwrap_potential_ = 0.0;   // -sum m g.(shift) of the periodic wraps so far
  bool energy_ref_valid_ = false;
  double energy_ref_ = 0.0;
  long long energy_check_steps_ = 1, energy_ref_step_ = 0;
  Rng rng_;
};

template <class F>
void Engine::for_each_contact(F&& f) const {
  if (!recorded_)
    throw std::logic_error("Engine::for_each_contact: the last step did not record contacts "
                           "(call set_record_contacts(true) before stepping)");
  auto point = [&](int i, int j) {
    const double dx = box_.nearest_x(p_.x[i] - p_.x[j]), dy = box_.nearest_y(p_.y[i] - p_.y[j]);
    const double dz = p_.z[i] - p_.z[j];
    const Eigen::Vector3d r(dx, dy, dz);
    const double d = r.norm();
    const double delta = p_.radius[i] + p_.radius[j] - d;
    return Eigen::Vector3d(Eigen::Vector3d(p_.x[i], p_.y[i], p_.z[i]) -
                           (p_.radius[i] - 0.5 * delta) * (r / d));
  };
  for (int i = 0; i < p_.n_flow; ++i) {
    for (int k = nl_.row[i]; k < nl_.row[i + 1]; ++k)
      if (rec_on_[k])
        f(p_.id[i], p_.id[nl_.j[k]], Eigen::Vector3d(rec_fx_[k], rec_fy_[k], rec_fz_[k]),
          point(i, nl_.j[k]));
    for (int k = nl_.base_row[i]; k < nl_.base_row[i + 1]; ++k)
      if (brec_on_[k])
        f(p_.id[i], p_.id[nl_.base_j[k]], Eigen::Vector3d(brec_fx_[k], brec_fy_[k], brec_fz_[k]),
          point(i, nl_.base_j[k]));
  }
  for (std::size_t k = 0; k < nl_.wall.size(); ++k) {
    if (!wrec_on_[k]) continue;
    const int i = nl_.wall[k];
    const double delta = p_.radius[i] - p_.z[i];
    f(p_.id[i], floor_wall_id, Eigen::Vector3d(wrec_fx_[k], wrec_fy_[k], wrec_fz_[k]),
      Eigen::Vector3d(p_.x[i], p_.y[i], -0.5 * delta));
  }
}

}  // namespace sift::dem
