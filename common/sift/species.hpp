#pragma once
// The species vocabulary every layer shares (DESIGN §2, §8): the two flowing sizes and the fixed
// base particles, numbered as run files store them (/dem/frames/.../species: 0 small, 1 large,
// 2 base), and the partner id that stands for the flat floor wall at z = 0 in contact lists.
namespace sift {

enum Species : int { small = 0, large = 1, base = 2 };
inline constexpr int floor_wall = -1;  // a contact's partner id when the partner is the floor wall

}  // namespace sift
