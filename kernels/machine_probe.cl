/* The machine's ceilings, measured through the same driver the passes run on
 * (host/opencl/machine_probe.h): the bench divides each pass's work by them
 * for its floor.
 *
 * fma_peak_w8 / _w16: CHAINS independent FMA chains per work-item on float8
 * (the width of the 8-wide kernels) or float16, so that the FMA latency is
 * hidden behind throughput; each iteration is CHAINS × width × 2 FLOPs. The
 * chains' values stay finite (a·m + c with |m| < 1 tends to c / (1 − m)) and
 * are summed into `out`, so nothing can be folded away.
 *
 * stream_copy: out[i] = in[i] over buffers far larger than the caches, a run
 * of float16s per work-item: the bytes read plus the bytes written per second, as
 * STREAM's copy counts them. stream_fill: out[i] = v, written only. */
#define CHAINS 8 /* written out: a private array's loop is not always kept in registers */

#define FMA_PEAK(NAME, T)                                                                  \
  kernel void NAME(global float* out, uint iterations, float m, float c) {                 \
    const float g = (float)get_global_id(0);                                               \
    const T vm = (T)(m), vc = (T)(c);                                                      \
    T a0 = (T)(g), a1 = (T)(g + 1), a2 = (T)(g + 2), a3 = (T)(g + 3);                      \
    T a4 = (T)(g + 4), a5 = (T)(g + 5), a6 = (T)(g + 6), a7 = (T)(g + 7);                  \
    for (uint it = 0; it < iterations; ++it) {                                             \
      a0 = fma(a0, vm, vc); a1 = fma(a1, vm, vc); a2 = fma(a2, vm, vc); a3 = fma(a3, vm, vc); \
      a4 = fma(a4, vm, vc); a5 = fma(a5, vm, vc); a6 = fma(a6, vm, vc); a7 = fma(a7, vm, vc); \
    }                                                                                      \
    T s = ((a0 + a1) + (a2 + a3)) + ((a4 + a5) + (a6 + a7));                               \
    out[get_global_id(0)] = s.s0 + s.s1 + s.s2 + s.s3 + s.s4 + s.s5 + s.s6 + s.s7;          \
  }

FMA_PEAK(fma_peak_w8, float8)
FMA_PEAK(fma_peak_w16, float16)

/* Each work-item streams its own contiguous `chunk` of float16s: few
 * work-groups, so PoCL's cost per work-group does not count, and runs the
 * hardware prefetchers can follow. */
kernel void stream_copy(global const float16* in, global float16* out, uint chunk) {
  size_t i0 = get_global_id(0) * (size_t)chunk;
  for (size_t i = i0; i < i0 + chunk; ++i) out[i] = in[i];
}

kernel void stream_fill(global float16* out, float v, uint chunk) {
  size_t i0 = get_global_id(0) * (size_t)chunk;
  for (size_t i = i0; i < i0 + chunk; ++i) out[i] = (float16)(v);
}
