// OpenImageIO, loaded when first needed: libclshade_oiio.so
// (image/oiio_module.h) is opened with dlopen on the first call, from the
// running executable's folder, else the build folder it was built in.
#pragma once
#include "image/oiio_module.h"

namespace clshade {

// The module's functions. Throws RenderError naming the file and dlerror's
// reason where the module cannot be loaded (every later call throws the same).
const oiio_module::Functions& oiio();

}  // namespace clshade
