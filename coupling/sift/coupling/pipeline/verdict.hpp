#pragma once
// Analysis step 5: the verdict on a seeded comparison, from the case's [verify] thresholds.
#include <string>
#include <vector>

#include "sift/coupling/case/case.hpp"

namespace sift::coupling {

// What the verdict reads from the comparison of the seeded PDE with the DEM.
struct ComparisonMeasures {
  double mean_l1 = 0;        // window-mean L1 distance of the phi_l profiles
  double max_com_error = 0;  // largest centre-of-mass difference, in units of h
  double rise_dem = 0, rise_pde = 0;  // centre-of-mass rise from t_e to the last window
};

struct Verdict {
  bool pass = false;
  std::string reason;  // the thresholds met, or every one that failed ("; "-separated)
};

// units: the case's, for the lengths the reason names (metres in an SI case).
Verdict judge(const ComparisonMeasures& m, const VerifyParams& v, const Units& units = {});

}  // namespace sift::coupling
