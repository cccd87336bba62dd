// Fuzzes the profile-file parser (pde.initial.file, pde.q_file, pde.diffusivity_file): any bytes
// must give a profile (at least two points, z strictly ascending, finite values in range) or a
// sift::ConfigError, never a crash, a hang or another exception.
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <string_view>

#include "sift/coupling/case/profile_file.hpp"
#include "sift/error.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace sift::coupling;
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  Units si;
  si.si = true;
  si.d_s = 0.003;
  si.density = 2500;
  si.gravity = 9.81;
  for (const Units& u : {Units{}, si}) {
    for (const ProfileSpec spec : {ProfileSpec{Dim::none, 0.0, 1.0}, ProfileSpec{Dim::velocity, 0.0, 1e300}}) {
      try {
        const auto p = parse_profile_text(text, "fuzz.dat", "pde.initial.file", u, spec);
        if (p.z.size() < 2 || p.z.size() != p.value.size()) __builtin_trap();
        for (std::size_t k = 0; k < p.z.size(); ++k) {
          if (!std::isfinite(p.z[k]) || !std::isfinite(p.value[k])) __builtin_trap();
          if (k > 0 && !(p.z[k] > p.z[k - 1])) __builtin_trap();
        }
      } catch (const sift::ConfigError& e) {
        if (std::string_view(e.what()).find('\n') != std::string_view::npos) __builtin_trap();
      }
    }
  }
  return 0;
}
