// Assembles OpenCL program sources from the kernel files embedded in the
// binary (tools/embed_kernels.cmake). Quoted includes (#include "name") are
// inlined here, with #line markers so build logs name the right file and
// line: PoCL compiles from a temporary file, where -I paths are unreliable,
// and the cache key is then exactly the bytes that get built. A file may be
// included more than once (the width-generic kernels/shading_terms.h is
// included at width 1 and at width 8).
#pragma once
#include <string>
#include <vector>

namespace clshade::cl_runtime {

// The text of one embedded file; throws RenderError if unknown.
const std::string& kernel_file(const std::string& name);

// defines + clshade_types.h + each file in order, includes inlined, each
// file opened by a #line marker. Throws RenderError for an unknown file.
std::string assemble_program(const std::string& defines, const std::vector<std::string>& files);

// The files of the render program, in dependency order.
const std::vector<std::string>& render_program_files();

}  // namespace clshade::cl_runtime
