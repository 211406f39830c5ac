// Transparency in the peer (SPEC §8) the way GL programs draw exact
// order-independent transparency: depth peeling (Everitt 2001), one pass
// over the layer-making objects per layer. The opaque surfaces (screen-door
// ones included: their fragments are discarded where the Bayer threshold
// leaves a hole) are drawn first into their own colour and depth textures;
// peel k then keeps, per pixel, the nearest fragment in front of the opaque
// depth and behind peel k − 1's, shaded with its own material, model and
// depth cue, and an accumulation pass folds it in front to back (C += T ⊙
// contribution, T ⊙= transmittance: SPEC's recursion from the back,
// unrolled from the front). Peeling stops after image.max_layers peels
// (the nearest layers kept, as SPEC says) or at the first peel no fragment
// passes (an occlusion query); a final pass adds T ⊙ the opaque colour.
//
// What differs from the kernels and the reference: two layers at exactly
// the same depth are one peel (the later in draw order is lost), where SPEC
// keeps both in triangle order; shadows on layers are not drawn (a scene
// with both is refused).
#pragma once
#include <array>

#include "gl_program.h"

namespace clshade::peer {

struct PeelTargets {
  PeelTargets(int width, int height);
  GlTexture opaque_colour, opaque_depth;   // the opaque pass
  GlTexture layer, layer_transmittance;    // one peel's contribution and transmittance
  std::array<GlTexture, 2> peel_depth;     // ping-pong: peel k writes k % 2 and reads the other
  std::array<GlTexture, 2> C, T;           // ping-pong accumulation
  GlFramebuffer opaque;
  std::array<GlFramebuffer, 2> peel, accumulate;
};

}  // namespace clshade::peer
