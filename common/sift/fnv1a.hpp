#pragma once
// FNV-1a, 64-bit (Fowler, Noll, Vo): a fast non-cryptographic hash of bytes, for telling a
// corrupted file (h5::Group::data_hash) and naming a value by a short tag (sweep run names). Not
// for anything an adversary chooses to collide.
#include <cstddef>
#include <cstdint>
#include <string_view>

namespace sift {

class Fnv1a {
 public:
  void add(const void* data, std::size_t n) {
    const auto* b = static_cast<const unsigned char*>(data);
    for (std::size_t k = 0; k < n; ++k) h_ = (h_ ^ b[k]) * 1099511628211ull;
  }
  void add(std::string_view s) { add(s.data(), s.size()); }
  std::uint64_t value() const { return h_; }

 private:
  std::uint64_t h_ = 1469598103934665603ull;
};

}  // namespace sift
