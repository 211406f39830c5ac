// Writing a text file atomically: a temporary in the same folder, renamed
// over the target when complete, so a reader never sees half a file (reports,
// batch summaries, bench results, the peer's report).
#pragma once
#include <string>

namespace clshade {

// Throws RenderError naming the path when the file cannot be written.
void write_text_atomically(const std::string& path, const std::string& text);

}  // namespace clshade
