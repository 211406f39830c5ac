// The benchmark suite (`clshade bench SUITE`, format "clshade-bench/1";
// docs/performance.md): scenes, each expanded over lists of shading models,
// light sets, image sizes and meshes into cases, and the renderer variants to
// time on each. Reading checks every key (errors name the file and JSON path);
// every case's scene is built and validated before anything renders.
#pragma once
#include <optional>
#include <string>
#include <vector>

#include "backend/options.h"
#include "scene/scene.h"
#include "base/strict_json.h"

namespace clshade {

// A renderer variant: kernel options, or a change of the scene that trades
// accuracy for speed (e.g. Gouraud instead of Phong). Unset fields keep the
// renderer's defaults. Its error is measured against the reference of the
// case's own scene, so a shading change shows what it costs in accuracy.
struct BenchVariant {
  std::string name;
  std::optional<std::string> pow;          // parse_pow_method names (backend/options.h)
  std::optional<bool> generic, fast_math, simd, light_cull, skip_background, double_accumulation;
  std::optional<double> light_threshold;
  std::optional<int> tile;
  std::optional<Shading> shading;          // every object
  std::optional<TexelFormat> texels;       // colour texture texels on the device (--texels)
  std::optional<TextureFilter> texture_filter;  // every texture's filter (a scene change)
  std::string description;                 // for the table's legend
  std::string disables;                    // the skip this variant turns off, for "What skipping saves"
};

struct BenchCase {
  std::string name;                        // "armadillo/phong/4 lights/1920x1080"
  std::string group;                       // the suite entry's name
  std::string series;                      // "", "triangles" or "pixels": a scaling series
  std::string scene_path;                  // the base scene file
  ojson scene_json;                        // the effective scene (file paths absolute)
  Scene scene;
  std::vector<std::string> variants;       // names into BenchSuite::variants, "default" first
  bool peer = false;                       // also render with the llvmpipe peer
  // Textured cases: the reference every variant's error is measured against
  // draws every texture with this filter (the area filter: the ground truth).
  std::optional<TextureFilter> reference_filter;
  // The values this case was expanded with (empty when not varied).
  std::string shading, lights, mesh;
};

struct BenchSuite {
  std::string path, description;
  int runs = 7;                            // timed warm frames per (case, variant), after one warm-up
  std::vector<BenchVariant> variants;      // "default" (no change) first
  std::vector<BenchCase> cases;
  const BenchVariant& variant(const std::string& name) const;
};

// Throws InputError (file, JSON path, problem). dir: where relative scene and
// mesh paths resolve (the suite file's folder).
BenchSuite parse_bench_suite(const std::string& text, const std::string& name, const std::string& dir);
BenchSuite load_bench_suite(const std::string& path);

// The cases whose name contains `filter` (all when empty).
std::vector<const BenchCase*> select_cases(const BenchSuite& suite, const std::string& filter);

}  // namespace clshade
