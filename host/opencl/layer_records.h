// Transparency (SPEC §8) → the records of kernels/layer_types.h and the
// flags each raster stream's objects carry (CLS_OBJ_NO_RASTER,
// CLS_OBJ_SCREEN_DOOR): the opaque stream draws opaque and screen-door
// objects, the layer stream only the layer-making ones.
#pragma once
#include <cstddef>
#include <cstdint>
#include <vector>

#include "kernels/clshade_types.h"
#include "kernels/layer_types.h"
#include "scene/scene.h"

namespace clshade::cl_runtime {

// How many Bayer values b = 0 … 15 a screen-door material with this kt
// covers: those with (b + ½)/16 < 1 − kt, evaluated in double exactly as
// SPEC §8 (and host/reference/screen_door.h) writes it. The covered b are
// 0 … cover − 1, since the test is monotonic in b.
uint32_t screen_door_cover(double kt);

// The flags an object adds in the opaque stream: CLS_OBJ_NO_RASTER for a
// layer-making material, CLS_OBJ_SCREEN_DOOR and its cover for a screen door.
uint32_t opaque_stream_flags(const Material& m);
// The layer stream's objects: `objects` (the opaque stream's records) with
// CLS_OBJ_NO_RASTER on every object whose material makes no layers.
std::vector<ClsObject> layer_stream_objects(const Scene& scene, std::vector<ClsObject> objects);
ClsLayerMaterial make_layer_material(const Material& m);

// The k-buffer's memory: 8 bytes per slot (image.max_layers per pixel), 4
// more with shadowed lights (the layer's shadow word; 8 with more than 32),
// and 8 per pixel (its
// count and its place in the list of layered pixels).
size_t layer_buffer_bytes(const Scene& scene);
// The most layer_buffer_bytes the backend allocates: 2 GiB (1920×1080 at
// the default 16 layers needs 282 MB, at the most, 64, 1.08 GB; 3840×2160
// at 64 would need 4.3 GB and is refused).
constexpr size_t kLayerMemoryBudget = size_t(2) << 30;
// Throws InputError naming /image/max_layers when a scene with layers
// needs more than kLayerMemoryBudget; called before anything is allocated.
void check_layer_memory(const Scene& scene);

}  // namespace clshade::cl_runtime
