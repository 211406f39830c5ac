// Reads and validates a scene file (SPEC.md §9). Every error is an InputError
// naming the file, the JSON path or line/column, and the problem.
#pragma once
#include <string>
#include "base/strict_json.h"
#include "scene/scene.h"

namespace clshade {

Scene load_scene_file(const std::string& path);
// text: the JSON text; name: what error messages call it; base_dir: where
// relative mesh paths resolve.
Scene parse_scene(const std::string& text, const std::string& name, const std::string& base_dir);
// The same for JSON already parsed (a batch's scene with its overrides merged).
Scene read_scene(const ojson& root, const std::string& name, const std::string& base_dir);
// The chapter's figure: 5×3 spheres, n = 3 5 10 27 200 across, ks = .1 .25 .5 down.
Scene default_scene();
const char* default_scene_json();

}  // namespace clshade
