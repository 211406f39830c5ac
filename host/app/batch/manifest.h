// The batch manifest (`clshade batch MANIFEST`, format "clshade-batch/1";
// docs/batch.md): a list of render entries, each a scene file with
// overrides and optional generators (a camera orbit, parameter sweeps), an
// output path pattern and an optional contact sheet. Reading checks every key
// and value (unknown keys are errors, with JSON paths, as in scenes); what the
// entries expand to is batch_jobs.h's.
#pragma once
#include <optional>
#include <string>
#include <utility>
#include <vector>
#include <glm/glm.hpp>

#include "base/strict_json.h"

namespace clshade {

// A camera orbit: frame i turns the camera by start + i·degrees/frames about
// `axis` through `center` (right-hand rule); defaults: the camera's up and
// target, a full turn from 0.
struct OrbitSpec {
  int frames = 1;
  double degrees = 360, start = 0;
  std::optional<glm::dvec3> axis, center;
};

// One swept parameter: each value is written at every target (JSON pointers
// into the scene after the overrides).
struct SweepAxis {
  std::string name;                  // the placeholder {name} in patterns
  std::vector<std::string> targets;  // JSON pointers
  std::vector<ojson> values;
};

struct ContactSheetSpec {
  std::string output;                // pattern ({name} only), relative to the output folder
  int columns = 0;                   // 0: the last sweep axis's length, else ceil(sqrt(count))
  std::string label, title;          // label: a pattern per tile; empty: none
  int font_size = 0;                 // 0: chosen so that the widest label fits its tile
  int padding = 4;                   // pixels between and around cells
  glm::dvec3 background{1}, text_color{0};
  std::string font;                  // a TrueType file; empty: DejaVu Sans
  std::string place;                 // JSON path, for messages
};

struct RenderEntry {
  std::string place;                 // "/renders/3"
  std::string name;                  // {name}; default "render<i>"
  std::string scene;                 // resolved path; empty: the built-in default scene
  ojson overrides = ojson::object(); // RFC 7396 merge patch onto the scene's JSON
  std::vector<std::pair<std::string, ojson>> set;  // JSON pointer → value, after the overrides
  std::optional<OrbitSpec> orbit;
  std::vector<SweepAxis> sweep;      // the first axis varies slowest
  std::string output;                // pattern
  std::optional<ContactSheetSpec> contact_sheet;
};

struct Manifest {
  std::string path;                  // as given
  std::string dir;                   // scene paths resolve against it
  std::vector<RenderEntry> renders;
};

// Throws InputError (file, JSON path, problem) for anything not allowed.
Manifest parse_manifest(const std::string& text, const std::string& name, const std::string& dir);
Manifest load_manifest(const std::string& path);

// The font a contact sheet uses when it names none (Debian: fonts-dejavu-core).
const char* default_font_path();

}  // namespace clshade
