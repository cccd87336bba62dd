#pragma once
// `sift crosscheck`: one case on two DEM engines, compared as statistics (chaotic trajectories
// differ; their averages must not). Each engine's runs (one per seed) are first combined into
// one measurement per quantity, then the two sides are compared against their combined
// uncertainty:
//   side value    = mean over seeds;
//   side error    = max(sqrt(sum se_k^2) / N, sd / sqrt(N))  (the block errors of the runs, or
//                   the seed spread when it is larger; sd only for N >= 2);
//   z             = (a - b) / sqrt(err_a^2 + err_b^2);
//   scalars agree when |z| <= scalar_z_max; profiles and histories when the root mean square of
//   z over their points (inside the flow) is <= profile_rms_z_max.
// When both sides have N >= 2 seeds their errors are estimated from few runs, and z follows
// Student's t rather than a normal law: the scalar bound becomes t's two-sided 99.73% quantile
// (19.2 at 2 degrees of freedom, 6.6 at 4, 3.3 at 30) at the Welch-Satterthwaite degrees of
// freedom of the two errors, and the profile bound grows by t's standard deviation,
// sqrt(dof / (dof - 2)) at N_a + N_b - 2. A scalar measured on one side only (no run of the
// other reached a steady fit) is reported, not judged: the profiles, always compared, show an
// arrested or faster flow. A comparison that judged nothing is no agreement.
// Quantities whose error is a fit residual rather than a sampling error (the centre-of-mass
// slope, the PDE least-squares q) are compared only with two seeds or more, from the spread.
#include <map>
#include <string>
#include <vector>

namespace sift::coupling::crosscheck {

inline constexpr double scalar_z_max = 3.0;
inline constexpr double profile_rms_z_max = 2.0;

struct Measured {
  double value = 0.0, se = 0.0;
  int n = 1;  // runs combined
};

// The bounds for a comparison of n_a against n_b runs (the rule above; scalar_bound at the
// pooled N_a + N_b - 2 degrees of freedom, t_bound at any).
double t_bound(double dof);
double scalar_bound(int n_a, int n_b);
double profile_bound(int n_a, int n_b);

// A profile over z (steady window) or a history over t, with its pointwise errors.
struct Series {
  std::vector<double> x, value, se;
  std::vector<bool> inside;  // points that count (inside the flow; all for histories)
  int n = 1;                 // runs combined
};

// What one run file says, in the case's units.
struct RunSummary {
  std::map<std::string, Measured> scalars;
  std::map<std::string, bool> spread_only;  // scalars judged only from the seed spread
  std::map<std::string, Series> series;
};

struct SideSummary {
  int runs = 0;
  std::map<std::string, Measured> scalars;
  std::map<std::string, bool> spread_only;
  std::map<std::string, Series> series;
};

// The seeds of one engine combined (see above). Series are combined point by point on the
// first run's points (the same case gives the same grid and windows on every seed).
SideSummary combine(const std::vector<RunSummary>& runs);

struct Row {
  std::string name;
  bool judged = true;     // false: reported only (a fit residual with one seed)
  bool agree = true;
  double a = 0, a_se = 0, b = 0, b_se = 0;
  double z = 0;           // scalars: z; series: rms z over the points inside
  double bound = 0;       // the |z| (rms z) it is judged against
  bool series = false;    // a profile or history (z is then the rms z)
  int points = 0;         // series: points inside
};

struct Verdict {
  std::vector<Row> rows;
  bool agree = true;
};

Verdict compare(const SideSummary& a, const SideSummary& b);

// The table of the report (Markdown), with the rule that decided it.
std::string markdown(const Verdict& v, const std::string& name_a, const std::string& name_b);

}  // namespace sift::coupling::crosscheck
