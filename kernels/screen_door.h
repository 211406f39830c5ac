/* SPEC §8's screen door with a kt texture (SPEC §5): the Bayer test needs
 * kt at each covered centre, so raster samples the texture there. Included
 * by raster.cl under SCREEN_DOOR_KT; the sampling itself, which needs the
 * texturing stage compiled after raster.cl, is screen_door.cl's door_kt_at.
 *
 * Such a door's objects carry the cover CLS_DOOR_TEXTURED instead of a
 * constant one (a cover is at most 16 otherwise); raster_tiles leaves its
 * triangles to door_raster, which draws them with these inputs. */
#ifndef CLSHADE_SCREEN_DOOR_H
#define CLSHADE_SCREEN_DOOR_H

#include "layer_types.h" /* CLS_DOOR_TEXTURED */

/* What the texturing stage reads for a centre's kt (shade's inputs, in part). */
typedef struct {
  global const float4* positions;
  global const float4* normals;
  global const float4* clip;
  global const ClsTriangle* triangles;
  global const ClsObject* objects;
  global const float4* poly_normals;
  constant ClsFrame* frame;
  global const ClsObjectSpace* object_space;
  global const ClsMaterialTextures* material_textures;
  global const ClsTexture* textures;
  global const ClsTexLevel* tex_levels;
  global const uchar* texels;
  global const ClsSolid* solids;
  global const float4* bump_frames;
  global const float2* uvs;
} ClsDoorInputs;

/* kt of triangle t at pixel (i, j) (its kt texture at the pixel's visible
 * point, as shade would sample it); setup_flags: the triangle's ClsSetup
 * flags. Defined in screen_door.cl. */
CLS_INLINE float door_kt_at(const ClsDoorInputs* d, uint t, uint setup_flags, int i, int j);

#endif /* CLSHADE_SCREEN_DOOR_H */
