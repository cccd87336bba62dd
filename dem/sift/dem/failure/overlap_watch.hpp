#pragma once
// The overlap half of the engine's failure detector (Engine, "Failure detector"): it sees the
// largest overlap of each step, relative to the smaller diameter, and tells a soft contact from
// a broken one. A linear spring-dashpot collision's overlap grows for t_c/2 and then falls,
// whatever the impact speed; soft contacts in a dense flow reach 8-12% of d_s (the paper's
// t_c = 4e-4 s). Broken physics is an overlap beyond `limit`, where no contact law is valid, or
// one above `watch` that grows at every step for longer than a contact lasts.
#include <algorithm>

namespace sift::dem {

struct OverlapWatch {
  enum class Verdict { ok, above_limit, keeps_growing };

  double limit = 0.5;           // of the smaller diameter
  double watch = 0.2;           // growth above this is counted
  long long growth_limit = 50;  // steps: t_c / dt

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
  void reset_peak() { peak = 0.0; }
  void clear() { last = peak = 0.0, growth = 0; }
};

}  // namespace sift::dem
