// A manifest expanded into what a batch does: a flat, ordered list of jobs —
// each a validated scene and its output path — and the contact sheets to
// assemble from them. The order is the manifest's: entries in turn; within an
// entry the sweep combinations with the first axis slowest, and within each
// the orbit frames. A job's index in this list is what sharding divides.
#pragma once
#include <cstddef>
#include <string>
#include <vector>

#include "app/batch/manifest.h"
#include "scene/scene.h"

namespace clshade {

struct BatchJob {
  std::size_t index = 0;  // position in the whole list
  std::size_t entry = 0;  // Manifest::renders index
  std::string output;     // the output folder applied
  Scene scene;
  ojson values;           // the placeholders' values, e.g. {"name": "grid", "index": 4, "n": 27, "ks": 0.25}
};

struct SheetJob {
  std::size_t entry = 0;
  std::string output;
  ContactSheetSpec spec;            // columns and font resolved
  std::vector<std::size_t> jobs;    // indices into BatchPlan::jobs, in tile order
  std::vector<std::string> labels;  // one per tile (empty strings when there is no label)
};

struct BatchPlan {
  std::vector<BatchJob> jobs;
  std::vector<SheetJob> sheets;
};

struct PlanOptions {
  std::string output_dir = ".";  // relative output patterns resolve against it
  int width = 0, height = 0;     // when set: every render's image size
  // Off (the default): an output or contact sheet path that is absolute, or
  // whose expansion leaves output_dir (".." components, or a symlink in the
  // part of the path that exists pointing out), is refused before anything
  // renders — a render farm runs manifests its users submit.
  bool allow_outside_output = false;
};

// At most this many jobs (renders) in one manifest: the plan holds every job's
// scene, so a sweep whose axes multiply to 10^12 is refused before it is
// expanded, naming the entry, instead of filling the memory.
inline constexpr std::size_t kMaxBatchJobs = 100000;

// Every job's scene is built (base file, overrides, set, sweep values) and read
// by the scene loader here, before anything renders, so a manifest that makes
// an invalid scene is refused as a whole. Meshes are not loaded yet: a
// missing mesh fails its render only. Throws InputError naming the manifest,
// the entry's JSON path and the problem for an output outside the output
// folder (unless allowed) or a plan of more than kMaxBatchJobs jobs; and
// the entry's JSON path and, for a scene error, the scene's place and problem.
BatchPlan expand_plan(const Manifest& manifest, const PlanOptions& options);

// Replaces {placeholders} (fmt syntax: {frame:03}, {n:.3g}) with values.
// Throws fmt::format_error for an unknown one.
std::string format_pattern(const std::string& pattern, const ojson& values);

}  // namespace clshade
