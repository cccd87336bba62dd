#pragma once
// The overlap half of the engine's failure detector (Engine, "Failure detector"): it sees the
// largest overlap of each step, relative to the smaller diameter, and tells a soft contact from
// a broken one. A linear spring-dashpot collision's overlap grows for t_c/2 and then falls,
// whatever the impact speed; soft contacts in a dense flow reach 8-12% of d_s (the paper's
// t_c = 4e-4 s), 26% at d_l/d_s = 2. Broken physics is an overlap beyond `limit`, where no
// contact law is valid, or one above `watch` that grows at every step for longer than any
// contact keeps closing (growth_limit_steps).
#include <algorithm>
#include <cmath>

namespace sift::dem {

struct OverlapWatch {
  enum class Verdict { ok, above_limit, keeps_growing };

  double limit = 0.5;           // of the smaller diameter
  double watch = 0.2;           // growth above this is counted
  long long growth_limit = 50;  // steps: growth_limit_steps(t_c, dt)

  double last = 0.0;    // the last step's largest overlap
  double peak = 0.0;    // the largest since reset_peak()
  long long growth = 0; // consecutive steps of growth above watch

  Verdict observe(double over) {
    growth = over > watch && over > last ? growth + 1 : 0;
    last = over;
    peak = std::max(peak, over);  // a NaN never wins, and is caught below
    if (!(over <= limit)) return Verdict::above_limit;
    if (growth > growth_limit) return Verdict::keeps_growing;
    return Verdict::ok;
  }
  // How many steps of growth no contact makes. A collision's overlap closes for t_c/2 and then
  // opens, but an enduring contact's overlap follows its load, and the flow changes that load
  // on its own time scale, sqrt(d_s/g) (a grain falls its diameter in 1.4 of them), not on t_c:
  // the paper's soft d_l/d_s = 2 scene (t_c = 0.05 sqrt(d_s/g)) has the largest overlap grow
  // above 20% for up to 225 steps = 4.5 t_c in its first 3 s of flow, 0.23 sqrt(d_s/g). So growth
  // is a blow-up only past both t_c and 2 sqrt(d_s/g); lengths and times are in d_s and
  // sqrt(d_s/g) (DemParams). A real blow-up also raises the energy or reaches `limit`.
  static long long growth_limit_steps(double contact_time, double dt) {
    return std::max<long long>(2, std::llround(std::max(contact_time, 2.0) / dt));
  }
  void reset_peak() { peak = 0.0; }
  void clear() { last = peak = 0.0, growth = 0; }
};

}  // namespace sift::dem
