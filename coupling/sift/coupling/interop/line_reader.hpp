#pragma once
// Reading another code's text output line by line, knowing the file and line of every record so
// that a bad one is reported as FILE:LINE (ConfigError, exit 2). Numbers are parsed strictly:
// a token that is not a whole number is an error, not a zero.
#include <cstdint>
#include <fstream>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace sift::coupling::interop {

class LineReader {
 public:
  static constexpr std::size_t max_line = std::size_t{1} << 20;  // longer lines are an error

  explicit LineReader(std::string path);  // ConfigError if missing, a directory or unreadable

  // The next line; false at the end of the file.
  bool next(std::string& line);
  // Puts the last line back (one line of look-ahead).
  void unread();
  long line() const { return line_; }
  // Bytes left after the current line (unknown for a pipe or a device): an upper bound on what a
  // count announced by a header can be, checked before anything is allocated from it.
  std::optional<std::uintmax_t> remaining();
  const std::string& path() const { return path_; }

  // Whitespace-separated tokens of the current line as numbers; `expected` columns exactly (or
  // any number if expected < 0). `what` names the record in messages ("particle line").
  std::vector<double> numbers(const std::string& text, int expected, const std::string& what) const;
  [[noreturn]] void fail(const std::string& problem, const std::string& allowed = "") const;

 private:
  std::string path_;
  std::ifstream in_;
  std::string last_;
  std::vector<char> buf_;
  std::optional<std::uintmax_t> size_;
  bool pushed_back_ = false;
  long line_ = 0;
};

std::vector<std::string_view> split_words(std::string_view s);
// A number that must be an integer (species, ids written as floats by some codes).
long as_integer(double v, const LineReader& r, const std::string& what);

}  // namespace sift::coupling::interop
