// libFuzzer target for the mesh loader (issue #3). The first input byte picks
// the format (byte % 4: 0 .off, 1 .obj, 2 .ply, 3 .stl; tools/fuzz/run.sh
// prefixes each seed with '0'…'3'); the remaining bytes are written to a
// temporary file of that extension and read with load_mesh_file, which must
// either succeed or throw InputError. Anything else escaping, a crash, a
// sanitizer report, a hang or a leak is a finding.
#include <unistd.h>

#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <string>

#include "base/errors.h"
#include "geometry/mesh_loader.h"

namespace {

// One private folder per process, removed at exit.
const std::string& temp_dir() {
  static const std::string dir = [] {
    const char* base = std::getenv("TMPDIR");
    std::string tmpl = std::string(base && *base ? base : "/tmp") + "/clshade_fuzz_mesh_XXXXXX";
    if (!mkdtemp(tmpl.data())) std::abort();
    return tmpl;
  }();
  return dir;
}

struct Cleanup {
  std::string files[4];
  ~Cleanup() {
    for (const auto& f : files)
      if (!f.empty()) std::remove(f.c_str());
    if (!temp_dir().empty()) rmdir(temp_dir().c_str());
  }
};

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  if (size == 0) return 0;
  static const char* const kExt[4] = {".off", ".obj", ".ply", ".stl"};
  static Cleanup cleanup;
  const int which = data[0] % 4;
  const std::string path = temp_dir() + "/input" + kExt[which];
  cleanup.files[which] = path;

  FILE* f = std::fopen(path.c_str(), "wb");
  if (!f) std::abort();
  if (size > 1 && std::fwrite(data + 1, 1, size - 1, f) != size - 1) std::abort();
  if (std::fclose(f) != 0) std::abort();

  try {
    clshade::LoadedMesh m = clshade::load_mesh_file(path);
    (void)m;
  } catch (const clshade::InputError&) {
    // Expected for bad input.
  }
  return 0;
}
