/* The width of width-generic code (kernels/shading_terms.h explains the
 * pattern): included at the top of such a header, after `#define CLS_WIDTH 1`
 * or `8`; width_end.h at its bottom undefines all of it again.
 *
 *   W(name)   name_w1 or name_w8: the instance's name for `name`
 *   real_t, int_t, uint_t   float/int/uint, or float8/int8/uint8
 *   mask_t    what a comparison of real_t yields (int_t)
 *   CLS_TRUE  a true lane of a mask: 1 for scalars, -1 for vectors
 *   ANY(m), ALL(m)   whether some / every lane of m is true
 *   CLS_SCALAR  1 at width 1: where an early exit pays
 *   vec3_t    W(vec3): float3, or three float8 (defined by shading_terms.h)
 *   CONVERT_*, AS_*  the conversions and reinterpretations at this width
 *   acc_real_t, CONVERT_ACC  double at this width (DOUBLE_ACCUMULATION)
 */

#if CLS_WIDTH == 1
#define W(name) name##_w1
#define real_t float
#define int_t int
#define uint_t uint
#define CLS_TRUE 1 /* a scalar comparison gives 1 */
#define ANY(m) ((m) != 0)
#define ALL(m) ((m) != 0)
#define CONVERT_REAL convert_float
#define CONVERT_INT convert_int
#define CONVERT_UINT convert_uint
#define AS_INT as_int
#define AS_REAL as_float
#define acc_real_t double
#define CONVERT_ACC convert_double
#elif CLS_WIDTH == 8
#define W(name) name##_w8
#define real_t float8
#define int_t int8
#define uint_t uint8
#define CLS_TRUE (-1) /* a vector comparison gives -1 per true lane */
#define ANY(m) any(m)
#define ALL(m) all(m)
#define CONVERT_REAL convert_float8
#define CONVERT_INT convert_int8
#define CONVERT_UINT convert_uint8
#define AS_INT as_int8
#define AS_REAL as_float8
#define acc_real_t double8
#define CONVERT_ACC convert_double8
#else
#error "CLS_WIDTH must be 1 or 8 before including a width-generic header"
#endif
#define mask_t int_t
/* Branches that pay only at width 1 (at width 8 a lane's exit is a select). */
#define CLS_SCALAR (CLS_WIDTH == 1)
#define vec3_t W(vec3)
