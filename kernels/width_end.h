/* Closes width_begin.h: the width-generic names are free again, and
 * CLS_WIDTH is undefined so that the next instance must set it. */
#undef W
#undef real_t
#undef int_t
#undef uint_t
#undef mask_t
#undef vec3_t
#undef acc_real_t
#undef CLS_TRUE
#undef ANY
#undef ALL
#undef CLS_SCALAR
#undef CONVERT_REAL
#undef CONVERT_INT
#undef CONVERT_UINT
#undef CONVERT_ACC
#undef AS_INT
#undef AS_REAL
#undef CLS_WIDTH
