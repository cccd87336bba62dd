#pragma once
// Reading a case: TOML file + `--set key=value` overrides -> a validated, resolved Case.
// Every problem is a sift::ConfigError naming file:line, the key, the value and what is allowed.
#include <functional>
#include <string>
#include <string_view>
#include <toml++/toml.h>
#include <vector>

#include "sift/coupling/case/case.hpp"

namespace sift::coupling {

// overrides are "dotted.key=value" strings; the value is read as TOML (so `--set cg.kernel=gauss`
// and `--set cg.kernel="gauss"` both work) and validated like the file's.
Case read_case(const std::string& path, const std::vector<std::string>& overrides = {});
// A command line's `flag key=value` list (--set, --set-lammps) with a key given twice is refused
// (ConfigError naming both values): on the command line, as in TOML, one value per key; the
// later one would otherwise win unsaid. Workflows that add their own overrides after the
// user's (a sweep's axes, crosscheck's seeds) do so deliberately and are not checked.
void refuse_repeated_overrides(const std::vector<std::string>& overrides, const std::string& flag);
Case read_case_text(const std::string& text, const std::string& name,
                    const std::vector<std::string>& overrides = {});
// The same for the case of a run whose stored frames sift cg samples again: the bound on the
// run's own coarse-graining work (its samples every cg.sample_interval) does not apply.
Case read_stored_case_text(const std::string& text, const std::string& name,
                           const std::vector<std::string>& overrides = {});
// The same for a case that describes frames another code wrote (sift cg --from): the rules of
// running sift's own engine (its time step's stability, contact stiffness against the layer's
// weight) do not apply to them.
Case read_foreign_case_text(const std::string& text, const std::string& name,
                            const std::vector<std::string>& overrides = {});

// The resolved case as TOML (every key, defaults included, in user units): what `sift check`
// prints and what run files store as case_toml. Reading it back gives the same case.
std::string format_case(const Case& c);

// format_case's first line since pde.q, diffusivity, depth, their files and [pde.initial] are
// written only where given (2026-12-17: sift run honours them, DESIGN §6). A stored case text
// without it (a run file or checkpoint made before) wrote them as values, which sift run
// ignored: upgraded_case_text drops those lines, so that the text reads back as the run ran.
inline constexpr const char* case_text_marker = "# sift case text 2\n";
std::string upgraded_case_text(const std::string& stored);
// The text without those lines, whatever its marker.
std::string without_run_ignored_pde_keys(const std::string& text);

// A resolved case text without the lines (each with its newline) for which drop(table, line)
// holds; `table` is the [header] the line stands under ("" before the first; a header line is
// under its own table).
std::string without_case_lines(
    const std::string& text,
    const std::function<bool(std::string_view table, std::string_view line)>& drop);

// A resolved case text as a comparison of two runs needs it: without comments, without the
// `threads = N` lines (dem.threads, cg.threads: a run continued on other cores is the same run)
// and without [limits] (bounds on the work, not parameters of the result).
std::string comparable_case_text(const std::string& text);

// The whole of a text file (a case, a sweep, an interop config); ConfigError naming `what` if it
// cannot be read.
std::string read_text_file(const std::string& path, const std::string& what);

// TOML text -> table; a syntax error is a ConfigError at its line of `name`.
toml::table parse_toml(const std::string& text, const std::string& name);

// The case-file reference (every key, type, default, unit, allowed values) as a Markdown table.
std::string case_reference_markdown();

// The schema key closest to `key` (edit distance), for "did you mean" hints; "" where even the
// closest is more than a third of the name (at least 2 edits) away.
std::string nearest_key(const std::string& key);

}  // namespace sift::coupling
