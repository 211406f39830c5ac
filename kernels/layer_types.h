/* Transparency's layouts (SPEC §8), shared by the host
 * (host/opencl/layer_records.h) and the kernels (layer_capture.h,
 * layers.cl). C subset, after clshade_types.h. */
#ifndef CLSHADE_LAYER_TYPES_H
#define CLSHADE_LAYER_TYPES_H

/* CLS_DOOR_COVER of a screen door whose kt comes from a texture (a
 * constant cover is at most 16): raster samples kt per centre
 * (screen_door.h, screen_door.cl). */
#define CLS_DOOR_TEXTURED 31u

#define CLS_LAYER_INTERPOLATED 0u /* I = (1 − kt)·I1 + kt·I2 */
#define CLS_LAYER_FILTERED 1u     /* I = I1 + kt·Ot⊙I2 */

/* Slot k of pixel p in the k-buffer (and its shadow word): slot-major, so
 * neighbouring pixels' slot k share cache lines — capture walks a tile's
 * rows, composite the pixels in about the order capture listed them (one
 * line per pixel and slot pixel-major made both wait on memory). `plane`:
 * the image's pixel count. */
#define CLS_LAYER_SLOT(p, k, plane) ((size_t)(k) * (size_t)(plane) + (size_t)(p))

/* Per material: what compositing needs beside the lighting's ClsMaterial. */
typedef struct CLS_ALIGN16 {
  cls_float4 Ot_kt; /* rgb: Ot, w: kt */
  cls_uint mode;    /* CLS_LAYER_* */
  cls_uint pad0, pad1, pad2;
} ClsLayerMaterial;

/* The frame's layer counters (layer_composite adds to them; the host reads
 * and clears them), then the pixels with k layers kept, k = 1 … capacity,
 * at CLS_LS_HISTOGRAM + k − 1. */
#define CLS_LS_LAYERED_PIXELS 0
#define CLS_LS_LAYERS 1
#define CLS_LS_OVERFLOW_PIXELS 2
#define CLS_LS_OVERFLOW_FRAGMENTS 3
#define CLS_LS_HISTOGRAM 4

#endif /* CLSHADE_LAYER_TYPES_H */
