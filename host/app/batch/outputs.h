// What a batch finds on disk. Every output is written atomically: to a
// temporary `.<name>.tmp-<pid>` in the same folder, renamed over the output
// once complete (image/image_io.h). A rename is atomic, so an output that exists is
// complete — a batch killed at any moment (kill -9 included) leaves complete
// outputs and at most stray temporaries, never a partial output — and a rerun
// skips the outputs that exist. (A machine that loses power may lose data that
// was not yet on disk; --verify decodes the outputs that exist and renders
// again those that do not decode.)
#pragma once
#include <cstddef>
#include <string>
#include <vector>

#include "base/atomic_file.h"  // write_text_atomically, for the summary

namespace clshade {

// Exists (and, with verify, decodes as an image).
bool output_complete(const std::string& path, bool verify);

// Removes the temporaries an interrupted run left for these outputs (only
// theirs: another shard may be writing its own in the same folder). Returns
// how many were removed.
std::size_t remove_stale_temporaries(const std::vector<std::string>& outputs);


}  // namespace clshade
