#pragma once
// Profile files (`pde.initial.file`, `pde.q_file`, `pde.diffusivity_file`): two columns `z value`
// per line, read relative to the case file. Blank lines and `#` comments (whole lines or the rest
// of a line) are skipped; every other line must hold exactly two finite numbers, z strictly
// ascending, values in the allowed range. A leading UTF-8 byte-order mark and CR line ends are
// accepted. Every problem is a ConfigError naming FILE:LINE and the offending token.
#include <string>
#include <string_view>
#include <vector>

#include "sift/continuum/pde_params.hpp"
#include "sift/coupling/case/case.hpp"
#include "sift/coupling/case/case_schema.hpp"

namespace sift::coupling {

struct ProfileSpec {
  Dim value_dim;
  double lo, hi;  // allowed values, in the file's (user) units
};

// The largest profile file read (a profile of a few thousand points is some 100 kB).
inline constexpr std::size_t max_profile_file_bytes = std::size_t{16} << 20;

// The text of a profile file -> the profile in scaled units. `file` and `key` name it in messages.
continuum::Profile parse_profile_text(std::string_view text, const std::string& file,
                                      const std::string& key, const Units& units,
                                      const ProfileSpec& spec);

// A file the case names, `rel` relative to the case file's folder.
std::string case_relative_path(const Case& c, const std::string& rel);

// The files a case reads: the case file itself (where it has one) and its profile files.
std::vector<std::string> case_input_files(const Case& c);

// The file `rel` given by case key `key` at `src` (relative to the case file's folder).
continuum::Profile read_profile_file(const Case& c, const std::string& key, const std::string& rel,
                                     const SourceRef& src, ProfileSpec spec);

}  // namespace sift::coupling
