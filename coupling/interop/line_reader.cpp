#include "sift/coupling/interop/line_reader.hpp"

#include <fmt/core.h>

#include <charconv>
#include <cmath>
#include <filesystem>

#include "sift/error.hpp"

namespace sift::coupling::interop {

LineReader::LineReader(std::string path) : path_(std::move(path)) {
  std::error_code ec;
  const auto st = std::filesystem::status(path_, ec);
  if (!std::filesystem::exists(st)) throw ConfigError(path_, 0, "", "", "no such file", "an existing file");
  if (std::filesystem::is_directory(st))
    throw ConfigError(path_, 0, "", "", "is a directory", "a text file written by the code");
  in_.open(path_, std::ios::binary);
  if (!in_) throw ConfigError(path_, 0, "", "", "cannot open", "a readable file");
  if (std::filesystem::is_regular_file(st)) size_ = std::filesystem::file_size(path_, ec);
  if (ec) size_.reset();
  buf_.resize(4096);
}

bool LineReader::next(std::string& line) {
  if (pushed_back_) {
    pushed_back_ = false;
    line = last_;
    ++line_;
    return true;
  }
  // Read in chunks, so that a line longer than max_line is refused rather than read whole (a
  // binary file, /dev/zero), without a max_line buffer per reader.
  last_.clear();
  bool any = false;
  for (;;) {
    in_.getline(buf_.data(), static_cast<std::streamsize>(buf_.size()));
    const auto got = static_cast<std::size_t>(in_.gcount());
    any = any || got > 0;
    if (in_.eof()) {
      if (!any) return false;
      last_.append(buf_.data(), got);
      break;
    }
    if (in_.fail()) {
      if (got + 1 < buf_.size()) return false;  // a read error
      last_.append(buf_.data(), got);           // a chunk of a long line
      in_.clear();
      if (last_.size() > max_line) {
        ++line_;
        fail(fmt::format("line longer than {} bytes", max_line), "a text file written by the code");
      }
      continue;
    }
    last_.append(buf_.data(), got - 1);  // gcount counts the '\n'
    break;
  }
  if (!last_.empty() && last_.back() == '\r') last_.pop_back();
  ++line_;
  line = last_;
  return true;
}

std::optional<std::uintmax_t> LineReader::remaining() {
  if (!size_) return std::nullopt;
  const auto at = in_.tellg();
  if (at < 0) return std::nullopt;
  const auto pos = static_cast<std::uintmax_t>(at);
  return pos < *size_ ? *size_ - pos : 0;
}

void LineReader::unread() {
  pushed_back_ = true;
  --line_;
}

void LineReader::fail(const std::string& problem, const std::string& allowed) const {
  throw ConfigError(path_, static_cast<int>(line_), "", "", problem, allowed);
}

std::vector<std::string_view> split_words(std::string_view s) {
  std::vector<std::string_view> out;
  std::size_t k = 0;
  while (k < s.size()) {
    while (k < s.size() && (s[k] == ' ' || s[k] == '\t')) ++k;
    const std::size_t b = k;
    while (k < s.size() && s[k] != ' ' && s[k] != '\t') ++k;
    if (k > b) out.push_back(s.substr(b, k - b));
  }
  return out;
}

std::vector<double> LineReader::numbers(const std::string& text, int expected,
                                        const std::string& what) const {
  const auto words = split_words(text);
  if (expected >= 0 && static_cast<int>(words.size()) != expected)
    fail(fmt::format("{} has {} columns", what, words.size()), fmt::format("{} columns", expected));
  std::vector<double> v(words.size());
  for (std::size_t k = 0; k < words.size(); ++k) {
    const auto w = words[k];
    const char* b = w.data() + (w[0] == '+' ? 1 : 0);
    const auto [p, ec] = std::from_chars(b, w.data() + w.size(), v[k]);
    if (ec != std::errc() || p != w.data() + w.size() || !std::isfinite(v[k]))
      fail(fmt::format("{}: column {} is '{}'", what, k + 1, quote_for_message(w, 60)),
           "finite numbers");
  }
  return v;
}

long as_integer(double v, const LineReader& r, const std::string& what) {
  if (v != std::floor(v) || std::abs(v) > 9e15)
    r.fail(fmt::format("{} {} is not an integer", what, v));
  return static_cast<long>(v);
}

}  // namespace sift::coupling::interop
