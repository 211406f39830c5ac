/* Data layouts shared by the host (C++) and the kernels (OpenCL C).
 *
 * Only layouts and constants live here; the math is written twice on purpose
 * (the kernels in float, host/reference in double), so that comparing the two
 * catches mistakes in either. Every struct uses 16-byte float4 members where
 * OpenCL would use float3 (OpenCL's float3 occupies 16 bytes, glm::vec3 12);
 * tests/opencl/lighting_test.cpp checks sizeof/offsetof on both sides.
 */
#ifndef CLSHADE_TYPES_H
#define CLSHADE_TYPES_H

#ifdef __OPENCL_VERSION__
typedef float4 cls_float4;
typedef uint cls_uint;
typedef int cls_int;
#define CLS_ALIGN16 __attribute__((aligned(16)))
/* PoCL 3.1 does not inline plain `inline` helpers, and a call inside the
 * work-item loop keeps it from being vectorised: force it. */
#define CLS_INLINE inline __attribute__((always_inline))
#else
#include <cstdint>
typedef struct { float x, y, z, w; } cls_float4;
typedef uint32_t cls_uint;
typedef int32_t cls_int;
#define CLS_ALIGN16 alignas(16)
#endif

/* Light kinds (SPEC §2). */
#define CLS_LIGHT_POINT 0
#define CLS_LIGHT_DIRECTIONAL 1
#define CLS_LIGHT_SPOT 2

/* Light feature flags: a kernel specialised for a scene compiles in only the
 * features each light uses. */
#define CLS_LF_ATTENUATION 1u /* attenuation is not [1, 0, 0] */
#define CLS_LF_CUTOFF 2u      /* spot cone */
#define CLS_LF_FLAPS 4u       /* spot flaps */
/* A spot whose cone, flaps or back may leave a part of the scene dark: with
 * LIGHT_CULL shade_x8 tests its 8 lanes first and skips the rest when none
 * is reached. Cleared by the host for spots that contain all the scene's
 * geometry (there the test would only cost: host/opencl/specialisation.cpp). */
#define CLS_LF_CULL 8u
/* The light casts shadows (SPEC §7); its bit in the per-pixel shadow mask
 * (the index among the scene's shadowed lights, < 64) is flags >> 8. */
#define CLS_LF_SHADOW 16u
#define CLS_LF_SHADOW_SHIFT 8
#define CLS_LIGHT_SHADOW_BIT(flags) ((flags) >> CLS_LF_SHADOW_SHIFT)
/* More than 32 shadowed lights (SHADOW_WORDS 2): bits 32-63 of each pixel's
 * (and each layer's) shadow word live in a second plane of the same buffer,
 * CLS_SHADOW_PLANE(n) words after the first plane's n. Writers see that plane
 * as a sub-buffer of its own (rounded to 1024 words so its origin is aligned)
 * and write bit k - 32 there: OpenCL C takes a shift count modulo 32, so
 * `1u << CLS_LIGHT_SHADOW_BIT(flags)` already lands in the plane's bit. */
#define CLS_SHADOW_PLANE(n) ((((n) + 1023u) / 1024u) * 1024u)

/* Shading models (SPEC §3) and object flags. */
#define CLS_SHADE_FLAT 0
#define CLS_SHADE_GOURAUD 1
#define CLS_SHADE_PHONG 2
#define CLS_OBJ_TWO_SIDED 1u     /* cull "none": back faces drawn and lit with -N */
#define CLS_OBJ_SCREEN_INTERP 2u /* Gouraud "screen" interpolation */
#define CLS_OBJ_DETAIL_COPY 16u  /* a base object's copy with a detail's material (SPEC §6, details.cl): set up, never drawn */
/* Transparency (SPEC §8; kernels/layer_types.h): a raster stream's objects
 * buffer marks what that stream leaves out, and screen-door objects carry
 * how many Bayer values b (0 … 16) their pattern covers: b < cover. */
#define CLS_OBJ_NO_RASTER 4u   /* setup skips its triangles in this stream */
#define CLS_OBJ_SCREEN_DOOR 8u /* raster draws it only where B[j%4][i%4] < cover */
#define CLS_DOOR_SHIFT 16      /* cover in bits 16..20 of the object's and the setup's flags */
#define CLS_DOOR_COVER(flags) (((flags) >> CLS_DOOR_SHIFT) & 31u)

#define CLS_SPEC_PHONG 0
#define CLS_SPEC_BLINN 1

/* Output mapping and encoding (SPEC §2). */
#define CLS_MAP_CLAMP 0
#define CLS_MAP_SCALE_PIXEL 1
#define CLS_MAP_SCALE_IMAGE 2
#define CLS_ENC_LINEAR 0
#define CLS_ENC_SRGB 1

/* Triangle setup flags. */
#define CLS_TRI_CLIPPED 1u  /* crosses near/far or the guard band: raster clips again */
#define CLS_TRI_BACK 2u     /* back-facing (only kept for two-sided objects) */
#define CLS_TRI_SLIVER 4u   /* height/longest edge below CLS_SLIVER_RATIO: shade takes its point on that edge */
#define CLS_TRI_SCREEN_DOOR 8u /* its object's CLS_OBJ_SCREEN_DOOR, with the cover in CLS_DOOR_SHIFT's bits */
#define CLS_SLIVER_RATIO 1e-3f

/* Rasterizer constants: 14 sub-pixel bits, about the resolution of the
 * float screen position itself (2^-13 pixel at x ≈ 2000), so snapping moves an
 * edge by at most 2^-15 pixel: an occluding edge that passes 10^-3 pixel
 * from a centre stays on the side the exact edge is (8 bits moved it by up
 * to 2^-9 and put centres on the wrong side of silhouettes). The guard band
 * (8192 pixels) and the largest image (16384) keep fixed-point coordinates
 * within ±2^29 (differences within int) and the 64-bit edge functions
 * (products of two differences, < 2^61) exact. */
#define CLS_SUBPIXEL_BITS 14
#define CLS_SUBPIXEL_ONE 16384
#define CLS_GUARD_PIXELS 8192
#define CLS_BACKGROUND_KEY 0xFFFFFFFFFFFFFFFFul
/* The tile record (raster.cl): one uint per screen tile of side `tile`, row
 * by row; a tile is drawn this frame when it holds the frame's stamp. */
#define CLS_TILES_X(width, tile) (((width) + (tile) - 1) / (tile))
#define CLS_TILE_INDEX(width, tile, tx, ty) ((ty) * CLS_TILES_X(width, tile) + (tx))

typedef struct CLS_ALIGN16 {
  cls_float4 position;    /* xyz: point and spot */
  cls_float4 direction;   /* xyz unit: spot axis L', directional travel direction */
  cls_float4 intensity;   /* rgb: Ip */
  cls_float4 attenuation; /* c1, c2, c3 */
  cls_float4 flap_lo;     /* xyz; an open axis holds -FLT_MAX */
  cls_float4 flap_hi;     /* xyz; an open axis holds +FLT_MAX */
  float exponent;         /* spot p */
  float cos_cutoff;       /* cos δ; -2 when there is no cone */
  cls_uint kind;
  cls_uint flags;
} ClsLight;

typedef struct CLS_ALIGN16 {
  cls_float4 Od; /* rgb */
  cls_float4 Os; /* rgb */
  float ka, kd, ks, n;
  cls_uint specular; /* CLS_SPEC_* */
  cls_uint pad0, pad1, pad2;
} ClsMaterial;

typedef struct CLS_ALIGN16 {
  cls_uint material;
  cls_uint shading; /* CLS_SHADE_* */
  cls_uint flags;   /* CLS_OBJ_* */
  cls_uint pad;
} ClsObject;

typedef struct CLS_ALIGN16 {
  cls_uint v0, v1, v2; /* vertex indices */
  cls_uint object;
  cls_uint polygon;
  cls_uint pad0, pad1, pad2;
} ClsTriangle;

/* Per-frame constants: camera, ambient, depth cue, background. */
typedef struct CLS_ALIGN16 {
  cls_float4 vp_row0, vp_row1, vp_row2, vp_row3; /* view-projection matrix rows */
  cls_float4 eye;        /* xyz */
  cls_float4 forward;    /* xyz unit: view direction (dist = (P - eye)·forward) */
  cls_float4 ortho_view; /* xyz unit: V for an orthographic camera */
  cls_float4 ray_origin; /* perspective: eye; orthographic: origin of pixel (0,0)'s ray */
  cls_float4 ray_dir;    /* direction of pixel (0,0)'s ray (perspective: through its centre) */
  cls_float4 ray_dx;     /* change per pixel column: of the direction (perspective) or origin (orthographic) */
  cls_float4 ray_dy;     /* change per pixel row */
  cls_float4 ambient;    /* rgb: Ia */
  cls_float4 background; /* rgb */
  cls_float4 cue;        /* df, db, sf, sb */
  cls_float4 cue_color;  /* rgb: Idc */
  cls_float4 guard;      /* gx, gy: guard band in clip space, |x| ≤ gx·w */
  cls_int width, height;
  cls_int tiles_x, tiles_y;
  cls_uint num_lights;
  float output_scale; /* scale_image: 1/max, else 1 */
  cls_uint pad0, pad1;
  /* What rounding ray_origin … ray_dy to float dropped (exact − float, as a
   * float): the solid textures' point takes the exact ray (solid_point.h). */
  cls_float4 ray_origin_lo, ray_dir_lo, ray_dx_lo, ray_dy_lo;
} ClsFrame;

/* What setup leaves for the rasterizer, per input triangle. */
typedef struct CLS_ALIGN16 {
  cls_int x0, y0, x1, y1, x2, y2; /* fixed-point pixel coordinates, positive area */
  cls_int bx0, by0, bx1, by1;     /* pixel bounding box, inclusive, inside the image */
  /* Depth key plane at pixel centres, anchored at the box's first pixel:
   * z(i, j) = z0 + dzdx·(i - bx0) + dzdy·(j - by0), clamped to [zmin, zmax]
   * (the range of the vertices' values). Computed from the triangle's world
   * plane and the pixel rays, not from snapped vertices (setup.cl). */
  float z0, dzdx, dzdy;
  cls_uint flags; /* CLS_TRI_* */
  float zmin, zmax;
} ClsSetup;


/* Textures, bump maps and solid textures (SPEC §5, §6). */
#define CLS_UVMAP_UV 0
#define CLS_UVMAP_PLANAR 1
#define CLS_UVMAP_CYLINDRICAL 2
#define CLS_UVMAP_SPHERICAL 3
#define CLS_AXIS_X 0 /* planar: the direction projected along */
#define CLS_AXIS_Y 1
#define CLS_AXIS_Z 2
#define CLS_WRAP_REPEAT 0
#define CLS_WRAP_CLAMP 1
#define CLS_WRAP_MIRROR 2
#define CLS_FILTER_NEAREST 0
#define CLS_FILTER_BILINEAR 1
#define CLS_FILTER_TRILINEAR 2
#define CLS_FILTER_AREA 3
#define CLS_TARGET_OD 0
#define CLS_TARGET_OS 1
#define CLS_TARGET_KD 2
#define CLS_TARGET_KS 3
#define CLS_TARGET_KT 4
#define CLS_TARGETS 5
#define CLS_PATTERN_MARBLE 0
#define CLS_PATTERN_WOOD 1
#define CLS_PATTERN_NOISE 2
#define CLS_PATTERN_TURBULENCE 3
/* Device texel formats of colour textures (--texels); height maps are float. */
#define CLS_TEXELS_FLOAT 0 /* float4 per texel, 16 bytes */
#define CLS_TEXELS_HALF 1  /* half4, 8 bytes */
#define CLS_TEXELS_SRGB8 2 /* uchar4 sRGB-encoded, 4 bytes, decoded through the table at byte 0 */
#define CLS_MAX_TEXTURE_LEVELS 16

/* One MIP level in the texel buffer: its size and its first byte. */
typedef struct CLS_ALIGN16 {
  cls_int width, height;
  cls_uint offset; /* bytes from the start of the texel buffer */
  cls_uint pad;
} ClsTexLevel;

/* One texture or bump map of a material: its coordinates (SPEC §5), its
 * image's levels (first_level … first_level + levels − 1 in the level table). */
typedef struct CLS_ALIGN16 {
  cls_float4 scale_offset; /* scale_uv.x, scale_uv.y, offset.x, offset.y */
  cls_uint mapping;        /* CLS_UVMAP_* */
  cls_int axis;            /* CLS_AXIS_*, or -1: the object's own auto axis */
  cls_uint wrap, filter;   /* CLS_WRAP_*, CLS_FILTER_* */
  cls_uint first_level, levels;
  float bump_scale; /* bump maps: B = bump_scale × first channel */
  cls_uint target;  /* CLS_TARGET_* (colour textures) */
} ClsTexture;

/* Per material: the ClsTexture index of each target, of the bump map, and
 * the ClsSolid index; -1 where there is none. */
typedef struct CLS_ALIGN16 {
  cls_int texture[CLS_TARGETS];
  cls_int bump;
  cls_int solid;
  cls_uint any; /* some texture, bump or solid texture */
} ClsMaterialTextures;

/* A solid texture (SPEC §6). */
typedef struct CLS_ALIGN16 {
  cls_float4 c0, c1;
  float frequency, turbulence;
  cls_int octaves;
  cls_uint pattern; /* CLS_PATTERN_* */
} ClsSolid;

/* Per object: world → object space (SPEC §5's point p, before the object's
 * transform) and back for normals, and the object-space box of the mesh as
 * drawn. */
typedef struct CLS_ALIGN16 {
  cls_float4 to_object[3];       /* rows of inverse(M) (3×4): p = to_object · (P, 1) */
  cls_float4 normal_to_object[3]; /* rows of Mᵀ (3×3): a world normal's object-space direction */
  cls_float4 normal_to_world[3];  /* rows of inverse(M)ᵀ (3×3) */
  cls_float4 box_lo, box_hi;      /* box_lo.w: the auto planar axis (CLS_AXIS_*) */
  cls_float4 to_object_lo[3];     /* what rounding to_object to float dropped (solid_point.h) */
} ClsObjectSpace;

#endif /* CLSHADE_TYPES_H */
