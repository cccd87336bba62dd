// Fuzzes `--set` strings: each input is one --set argument applied to a small valid case (the
// case reader's parse_override) and to an interop config (interop.* keys). Any bytes must give a
// valid case or a sift::ConfigError with a one-line message, never a crash or another exception.
#include <cstddef>
#include <cstdint>
#include <string>
#include <string_view>

#include "sift/coupling/case/case_reader.hpp"
#include "sift/coupling/interop/interop_config.hpp"
#include "sift/error.hpp"

namespace {
void one_line(const sift::ConfigError& e) {
  const std::string_view m(e.what());
  if (m.find('\n') != std::string_view::npos || m.size() > 4000) __builtin_trap();
}
}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string set(reinterpret_cast<const char*>(data), size);
  try {
    const auto c = sift::coupling::read_case_text("[dem]\nt_end = 2.0\n", "fuzz.toml", {set});
    // Whatever --set made valid prints and reads back the same.
    const std::string printed = sift::coupling::format_case(c);
    if (sift::coupling::format_case(sift::coupling::read_case_text(printed, "fuzz.toml")) != printed)
      __builtin_trap();
  } catch (const sift::ConfigError& e) {
    one_line(e);
  }
  try {
    sift::coupling::interop::read_interop_setup("", {"interop." + set});
  } catch (const sift::ConfigError& e) {
    one_line(e);
  }
  return 0;
}
