// `clshade mesh IN -o OUT`: a mesh file in, the same mesh out with the
// illumination equation's colour at every vertex (app/meshtool/shading.h), as PLY,
// OFF or OBJ with vertex colours (app/meshtool/writer.h), optionally a preview image.
//
// The stages, each timed: load (geometry/mesh_loader.h, with its repairs) → normals and
// vertex layout (app/meshtool/vertex_layout.h) → light (device or reference) → [check:
// the other backend too] → map and encode (SPEC §2) → write → [preview].
// The mesh, layout and colours are freed before the preview, which renders
// the file again as a one-object Gouraud scene (`clshade render`'s path).
//
// Lights, material and viewpoint come from a scene file (its objects' meshes
// are not used) or, without one, from default_setup(): a white directional
// light over the viewer's left shoulder, ka 0.1 kd 0.7 ks 0.3 n 20, white,
// ambient white, and a camera framing the mesh's bounding box.
#pragma once
#include <optional>
#include <string>
#include <glm/glm.hpp>
#include "geometry/scene_geometry.h"
#include "app/meshtool/shading.h"
#include "scene/scene.h"

namespace clshade {

struct MeshToolOptions {
  std::string input, output;
  std::string scene_path;     // empty: default_setup()
  std::string material_name;  // with a scene: this material instead of the first object's
  // Overrides of the material, the normals (SPEC §4) and the output mapping.
  std::optional<double> ka, kd, ks, n;
  std::optional<glm::dvec3> Od;
  std::optional<SpecularModel> specular;
  std::optional<NormalWeighting> weighting;
  std::optional<double> crease_angle;
  std::optional<NormalSource> normal_source;
  std::optional<Mapping> mapping;
  std::optional<Encoding> encoding;
  bool binary = false;        // binary PLY
  std::string backend = "opencl";  // opencl | host
  bool check = false;         // also run the other backend and compare
  double tolerance = 1.0 / 255;  // largest mapped difference --check accepts
  std::string device;         // OpenCL device selector
  std::string preview;        // image path, empty: none
  int preview_width = 0, preview_height = 0;  // 0: the scene's size, or 800×600
};

// device: opening the OpenCL device; build: program build or cache fetch;
// shade: the chosen backend's lighting; check: the other backend's.
struct StageTimes {
  double load_ms = 0, layout_ms = 0, device_ms = 0, build_ms = 0, shade_ms = 0, check_ms = 0, encode_ms = 0,
         write_ms = 0, preview_ms = 0, total_ms = 0;
  double shadows_ms = 0;  // S_L at every vertex, for shadowed lights (vertex_shadows.h)
};

struct MeshToolReport {
  MeshLoadReport load;
  size_t mesh_vertices = 0;    // vertices OpenMesh holds (STL merged, split faces' copies)
  size_t vertex_copies = 0;    // output vertices added for creases (app/meshtool/vertex_layout.h)
  size_t split_vertices = 0, unlit_vertices = 0;
  size_t vertices_lit = 0;     // the layout's vertices, lit by the backend
  size_t shadowed_lights = 0;  // the scene's lights with shadows (SPEC §7)
  size_t shadowed_vertices = 0;  // vertices in the shadow of at least one of them
  size_t vertices_written = 0, faces_written = 0;
  std::string format;          // "binary PLY", ...
  std::string backend, device, variant, program_cache;
  double kernel_ms = 0;        // device only: light_vertices itself
  StageTimes times;
  std::optional<VertexComparison> check;
  bool check_passed = true;    // false: nothing was written
  bool wrote_preview = false;
  bool fast_path = false;      // read and lit without the half-edge mesh (docs/meshtool.md, "Fast path")
  size_t peak_rss_bytes = 0;   // the process's peak resident memory
  double vertices_per_second() const;  // lit vertices per second of the light stage
};

// The default viewpoint and lights for a mesh with this bounding box.
ShadingSetup default_setup(const glm::dvec3& lo, const glm::dvec3& hi);

// Validates the options (extensions, folders, scene, material) before any
// heavy work, then runs. Throws InputError for bad input, RenderError when a
// stage fails. A failed check leaves no output and returns check_passed false.
MeshToolReport run_mesh_tool(const MeshToolOptions& options);

}  // namespace clshade
