#pragma once
// The one table of case-file keys (DESIGN §6). Each entry knows its type, default, allowed range,
// unit and documentation, how to read a TOML value into a Case (validating it) and how to print
// it back. The reader, `--set`, `sift check` and the README's reference all come from this table.
#include <functional>
#include <string>
#include <vector>

#include "sift/coupling/case/case.hpp"

namespace toml {
inline namespace v3 {
class node;
}
}  // namespace toml

namespace sift::coupling {

// Where a value came from: the case file and line, or "--set".
struct SourceRef {
  std::string file;
  int line = 0;
};

struct KeySpec {
  std::string key;      // dotted name, e.g. "dem.angle"
  std::string type;     // "integer", "number", "string", "boolean", "list of numbers", ...
  std::string allowed;  // e.g. "> 0", "[0, 1]", "lucy | gauss | heaviside"
  std::string unit;     // e.g. "d_s (m in SI cases)"
  std::string doc;
  std::string default_override;  // default text when it is derived from other keys
  // The key's default depends on the subcommand (pde.cells: sift pde's grid, or sift run's
  // comparison grid unless given). A resolved case text (format_case) then writes the key only
  // where it was given: read back, a written default would be a given value, with the other
  // meaning.
  bool default_by_subcommand = false;
  std::function<void(Case&, const toml::node&, const SourceRef&)> set;
  std::function<std::string(const Case&)> get;  // TOML text of the value, in user units
};

const std::vector<KeySpec>& case_schema();
const KeySpec* find_key(const std::string& dotted);

// Text of a TOML value for messages ("3.5", "\"gaus\"", "[1, 2]").
std::string node_text(const toml::node& node);

}  // namespace sift::coupling
