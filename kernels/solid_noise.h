/* Solid textures (SPEC §6) in float: Perlin's improved noise (2002
 * reference implementation: its permutation, fade 6t⁵ − 15t⁴ + 10t³, its
 * 12 gradients), turbulence and the four patterns, as functions of the
 * object-space point p. The arithmetic is width-generic
 * (kernels/solid_lanes.h, at width 1 for shade.cl and the lanes shade_x8
 * takes one by one, at width 8 for texture_stage_x8.h); only the
 * permutation's lookups are gathers at width 8.
 *
 * Float's error: the lattice cell and the fractions within it are exact for
 * a float p (x − ⌊x⌋ is exact), so against the double reference at the same
 * p only the fade and blends round (~1e-6); a p known to ulp(p)/2 (the
 * visible point is a float) moves noise by at most its slope times that:
 * docs/accuracy.md, tests/opencl/texture_test.cpp (stress at 1e4, 1e6).
 * Host twin: host/reference/solid_noise (reftex, double); both widths
 * against each other: texture_test's SolidLanesAreBitIdentical.
 */
constant uchar cls_perlin[256] = {
    151, 160, 137, 91,  90,  15,  131, 13,  201, 95,  96,  53,  194, 233, 7,   225, 140, 36,  103, 30,  69,  142,
    8,   99,  37,  240, 21,  10,  23,  190, 6,   148, 247, 120, 234, 75,  0,   26,  197, 62,  94,  252, 219, 203,
    117, 35,  11,  32,  57,  177, 33,  88,  237, 149, 56,  87,  174, 20,  125, 136, 171, 168, 68,  175, 74,  165,
    71,  134, 139, 48,  27,  166, 77,  146, 158, 231, 83,  111, 229, 122, 60,  211, 133, 230, 220, 105, 92,  41,
    55,  46,  245, 40,  244, 102, 143, 54,  65,  25,  63,  161, 1,   216, 80,  73,  209, 76,  132, 187, 208, 89,
    18,  169, 200, 196, 135, 130, 116, 188, 159, 86,  164, 100, 109, 198, 173, 186, 3,   64,  52,  217, 226, 250,
    124, 123, 5,   202, 38,  147, 118, 126, 255, 82,  85,  212, 207, 206, 59,  227, 47,  16,  58,  17,  182, 189,
    28,  42,  223, 183, 170, 213, 119, 248, 152, 2,   44,  154, 163, 70,  221, 153, 101, 155, 167, 43,  172, 9,
    129, 22,  39,  253, 19,  98,  108, 110, 79,  113, 224, 232, 178, 185, 112, 104, 218, 246, 97,  228, 251, 34,
    242, 193, 238, 210, 144, 12,  191, 179, 162, 241, 81,  51,  145, 235, 249, 14,  239, 107, 49,  192, 214, 31,
    181, 199, 106, 157, 184, 84,  204, 176, 115, 121, 50,  45,  127, 4,   150, 254, 138, 236, 205, 93,  222, 114,
    67,  29,  24,  72,  243, 141, 128, 195, 78,  66,  215, 61,  156, 180};


#define CLS_WIDTH 1
#include "solid_lanes.h"
#define CLS_WIDTH 8
#include "solid_lanes.h"

CLS_INLINE float perlin_noise(float3 p) { return perlin_noise_w1(p); }
CLS_INLINE float perlin_turbulence(float3 p, int octaves) { return perlin_turbulence_w1(p, octaves); }
CLS_INLINE float solid_pattern_t(global const ClsSolid* s, float3 p) { return solid_pattern_t_w1(s, p); }
CLS_INLINE float3 solid_colour(global const ClsSolid* s, float3 p) { return solid_colour_w1(s, p); }
