// Fuzzes the case reader with arbitrary bytes as a case file and as a --set override: any input
// must either give a Case or a sift::ConfigError, never a crash, a hang or another exception.
#include <cstddef>
#include <cstdint>
#include <string>

#include "sift/coupling/case/case_reader.hpp"
#include "sift/error.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  // The first line, if it looks like key=value, is also tried as an override.
  std::vector<std::string> sets;
  if (auto nl = text.find('\n'); nl != std::string::npos && text.find('=') < nl)
    sets.push_back(text.substr(0, nl));
  for (const auto& overrides : {std::vector<std::string>{}, sets}) {
    sift::coupling::Case c;
    try {
      c = sift::coupling::read_case_text(text, "fuzz.toml", overrides);
    } catch (const sift::ConfigError&) {
      continue;
    }
    // A valid case must print and read back to the same text; anything else is a bug.
    const std::string printed = sift::coupling::format_case(c);
    try {
      if (sift::coupling::format_case(sift::coupling::read_case_text(printed, "fuzz.toml")) != printed)
        __builtin_trap();
    } catch (const sift::ConfigError&) {
      __builtin_trap();
    }
  }
  return 0;
}
