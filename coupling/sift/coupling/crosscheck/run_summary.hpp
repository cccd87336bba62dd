#pragma once
// A finished run file (`sift run`, either engine) as the quantities `sift crosscheck` compares:
// steady B, B_ls, B_kin, mean velocity and the q routes (/fit), the steady profiles u(z),
// phi_l(z), sigma_zz(z) and the large particles' stress fraction f_l = sigma^l_zz / sigma_zz
// (/cg), and the history of zbar_l - zbar_s over the transient windows (/fit com_l, com_s).
#include <string>

#include "sift/coupling/crosscheck/comparison.hpp"

namespace sift::coupling::crosscheck {

// Profile nodes count as inside the flow where the solid fraction is above this.
inline constexpr double inside_phi_min = 0.3;

RunSummary read_run_summary(const std::string& run_file);

}  // namespace sift::coupling::crosscheck
