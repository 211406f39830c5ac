// libFuzzer target for the scene loader (issue #3): the input is a scene
// file's text, handed to parse_scene as it is. Bad input must end in an
// InputError; anything else escaping, a crash, a sanitizer report, a hang or
// a leak is a finding. Build and run: tools/fuzz/run.sh SECONDS.
#include <cstddef>
#include <cstdint>
#include <string>

#include "base/errors.h"
#include "scene/loader.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  try {
    // Mesh paths are only resolved against base_dir here, never opened.
    clshade::Scene s = clshade::parse_scene(text, "fuzz.json", "/nonexistent-fuzz-base");
    (void)s;
  } catch (const clshade::InputError&) {
    // Expected for bad input.
  }
  return 0;
}
