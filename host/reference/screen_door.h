// SPEC §8's screen-door transparency: an object with kt covers pixel (i, j)
// only where the 4×4 Bayer threshold (b + ½)/16 lies below 1 − kt, and is
// opaque there. kt = 0 covers every pixel, kt = 1 none.
#pragma once

namespace clshade::ref {

// b = B[j mod 4][i mod 4] (row j, column i), SPEC's matrix.
inline int bayer_index(int i, int j) {
  static constexpr int B[4][4] = {{0, 8, 2, 10}, {12, 4, 14, 6}, {3, 11, 1, 9}, {15, 7, 13, 5}};
  return B[j & 3][i & 3];  // i, j ≥ 0: pixel indices
}

inline bool screen_door_covers(int i, int j, double kt) { return (bayer_index(i, j) + 0.5) / 16.0 < 1.0 - kt; }

}  // namespace clshade::ref
