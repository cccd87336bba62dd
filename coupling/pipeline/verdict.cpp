#include "sift/coupling/pipeline/verdict.hpp"

#include <fmt/core.h>

#include <cmath>

namespace sift::coupling {

Verdict judge(const ComparisonMeasures& m, const VerifyParams& v, const Units& units) {
  const char* unit = units.si ? " m" : "";
  std::vector<std::string> fails;
  if (m.mean_l1 > v.l1_max)
    fails.push_back(fmt::format("mean L1 {:.3g} > verify.l1_max {:.3g}", m.mean_l1, v.l1_max));
  if (m.max_com_error > v.com_max)
    fails.push_back(fmt::format("centre-of-mass error {:.3g} h > verify.com_max {:.3g}",
                                m.max_com_error, v.com_max));
  const double rise_error = std::abs(m.rise_pde - m.rise_dem) / std::abs(m.rise_dem);
  if (!(rise_error <= v.rise_max))
    fails.push_back(fmt::format("centre-of-mass rise {:.3g}{} (PDE) against {:.3g}{} (DEM): "
                                "relative error {:.2g} > verify.rise_max {:.3g}",
                                units.to_user(m.rise_pde, Dim::length), unit,
                                units.to_user(m.rise_dem, Dim::length), unit, rise_error,
                                v.rise_max));
  if (v.require_rise && !(m.rise_dem > 0)) fails.push_back("the large particles did not rise");
  Verdict out;
  out.pass = fails.empty();
  if (out.pass) {
    out.reason = fmt::format("mean L1 {:.3g} <= {:.3g}, centre-of-mass error {:.3g} h <= {:.3g}",
                             m.mean_l1, v.l1_max, m.max_com_error, v.com_max);
  } else {
    for (std::size_t k = 0; k < fails.size(); ++k) out.reason += (k ? "; " : "") + fails[k];
  }
  return out;
}

}  // namespace sift::coupling
