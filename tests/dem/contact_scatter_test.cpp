// The pair loop's last pass (force/contact_scatter.hpp), against a direct loop over six plain
// arrays in batch order (f_i += f, t_i = t_i - l_i m as minus_product rounds it, and the
// opposite onto the partner): random batches of fills 0..12, then every 13th, and the full
// capacity (so every tail length), rows of several contacts, partners among the particles and
// ghost entries, and in every group of four a partner that is another lane's row owner and two
// lanes with the same partner. Both forms are checked: the vector one (AVX2 builds; without
// Record) and the scalar one (with Record), bit for bit against the direct loop, and the
// springs and the recorded forces land at their slots.
#include "sift/dem/force/contact_scatter.hpp"

#include <catch2/catch.hpp>

#include <cmath>
#include <cstring>
#include <random>
#include <vector>

using namespace sift::dem;

namespace {

constexpr int n_entries = 1000;  // particles and ghost entries alike (row owners reach at most 39 + 3 · 256)
constexpr int n_slots = 4 * ContactBatch::capacity;

struct Case {
  ContactBatch b;
  ContactResults o;
  std::vector<int> write;  // per slot
};

Case make_case(std::mt19937_64& rng, int n) {
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  std::uniform_int_distribution<int> entry(0, n_entries - 1);
  Case c;
  c.write.resize(n_slots);
  c.b.n = n;
  int owner = entry(rng) % 40, slot = 0;
  for (int q = 0; q < n; ++q) {
    if (u(rng) > 0.3) owner += 1 + entry(rng) % 3;  // a new row now and then
    slot += 1 + entry(rng) % 3;                     // slots of untouched pairs in between
    c.b.i[q] = owner;
    c.b.k[q] = slot;
    int w = entry(rng);
    // Collisions inside one group of four lanes: lane 1 writes to lane 0's row owner, lane 3
    // to lane 2's partner (the vector form must apply them in lane order).
    if (q % 4 == 1 && c.b.i[q - 1] != owner) w = c.b.i[q - 1];
    if (q % 4 == 3) w = c.write[c.b.k[q - 1]];
    if (w == owner) w = (w + 1) % n_entries;
    c.write[slot] = w;
    c.b.sx[q] = u(rng), c.b.sy[q] = u(rng), c.b.sz[q] = u(rng);
    c.o.fx[q] = u(rng), c.o.fy[q] = u(rng), c.o.fz[q] = 10 * u(rng);
    c.o.mx[q] = u(rng), c.o.my[q] = u(rng), c.o.mz[q] = u(rng);
    c.o.li[q] = 0.5 + 0.1 * u(rng), c.o.lj[q] = 0.75 + 0.1 * u(rng);
  }
  return c;
}

struct Sums {
  std::vector<double> f[3], t[3];
};

Sums start(std::mt19937_64& rng) {
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  Sums s;
  for (int c = 0; c < 3; ++c) {
    s.f[c].resize(n_entries), s.t[c].resize(n_entries);
    for (int e = 0; e < n_entries; ++e) s.f[c][e] = u(rng), s.t[c][e] = u(rng);
  }
  return s;
}

// The direct loop.
template <bool Reaction>
void direct(const Case& c, Sums& s, std::vector<double> xi[3]) {
  const ContactBatch& b = c.b;
  const ContactResults& o = c.o;
  for (int q = 0; q < b.n; ++q) {
    const double f[3] = {o.fx[q], o.fy[q], o.fz[q]}, m[3] = {o.mx[q], o.my[q], o.mz[q]};
    const double spring[3] = {b.sx[q], b.sy[q], b.sz[q]};
    const int i = b.i[q], k = b.k[q];
    for (int d = 0; d < 3; ++d) {
      xi[d][k] = spring[d];
      s.f[d][i] += f[d];
      s.t[d][i] = minus_product(s.t[d][i], o.li[q], m[d]);
    }
    if (Reaction) {
      const int j = c.write[k];
      for (int d = 0; d < 3; ++d) {
        s.f[d][j] -= f[d];
        s.t[d][j] = minus_product(s.t[d][j], o.lj[q], m[d]);
      }
    }
  }
}

template <bool Reaction, bool Record>
void packed(const Case& c, Sums& s, std::vector<double> xi[3], std::vector<double> rec[3]) {
  ForceAccumulator acc;
  acc.resize(n_entries);
  for (int e = 0; e < n_entries; ++e)
    for (int d = 0; d < 3; ++d)
      acc.record(e)[d] = s.f[d][e], acc.record(e)[ForceAccumulator::torque + d] = s.t[d][e];
  std::vector<unsigned char> on(n_slots);
  scatter_contacts<Reaction, Record>(c.b, c.o, c.write.data(), acc.data(), xi[0].data(),
                                     xi[1].data(), xi[2].data(),
                                     SlotRecord{rec[0].data(), rec[1].data(), rec[2].data(),
                                                on.data()});
  for (int e = 0; e < n_entries; ++e)
    for (int d = 0; d < 3; ++d)
      s.f[d][e] = acc.record(e)[d], s.t[d][e] = acc.record(e)[ForceAccumulator::torque + d];
}

bool same_bits(const std::vector<double>& a, const std::vector<double>& b) {
  return a.size() == b.size() && std::memcmp(a.data(), b.data(), sizeof(double) * a.size()) == 0;
}

template <bool Reaction>
void check_all_fills() {
  std::mt19937_64 rng(Reaction ? 11 : 12);
  std::vector<int> fills;
  for (int n = 0; n < ContactBatch::capacity; n += (n < 12 ? 1 : 13)) fills.push_back(n);
  fills.push_back(ContactBatch::capacity);
  for (int n : fills) {
    const Case c = make_case(rng, n);
    const Sums s0 = start(rng);
    Sums want = s0, vec = s0, scal = s0;
    std::vector<double> xi_want[3], xi_vec[3], xi_scal[3], rec[3], none[3];
    for (int d = 0; d < 3; ++d) {
      xi_want[d] = xi_vec[d] = xi_scal[d] = std::vector<double>(n_slots, -7.0);
      rec[d] = none[d] = std::vector<double>(n_slots, -7.0);
    }
    direct<Reaction>(c, want, xi_want);
    packed<Reaction, false>(c, vec, xi_vec, none);
    packed<Reaction, true>(c, scal, xi_scal, rec);
    INFO("contacts in the batch: " << n);
    for (int d = 0; d < 3; ++d) {
      CHECK(same_bits(vec.f[d], want.f[d]));
      CHECK(same_bits(vec.t[d], want.t[d]));
      CHECK(same_bits(scal.f[d], want.f[d]));
      CHECK(same_bits(scal.t[d], want.t[d]));
      CHECK(same_bits(xi_vec[d], xi_want[d]));
      CHECK(same_bits(xi_scal[d], xi_want[d]));
    }
    for (int q = 0; q < n; ++q) {
      CHECK(rec[0][c.b.k[q]] == c.o.fx[q]);
      CHECK(rec[1][c.b.k[q]] == c.o.fy[q]);
      CHECK(rec[2][c.b.k[q]] == c.o.fz[q]);
    }
    // The sums moved where contacts were (the check is not vacuous).
    if (n > 0) CHECK_FALSE(same_bits(want.f[2], s0.f[2]));
  }
}

}  // namespace

TEST_CASE("last pass adds forces and torques to both particles as a direct loop does",
          "[dem][pair_loop]") {
  check_all_fills<true>();
  check_all_fills<false>();
}
