// The bench's outputs: results.json (everything, for tools/bench/plot.py and
// later comparisons), results.csv (one row per measurement) and results.md
// (the tables the README links), plus the cost fits of the scaling series.
#pragma once
#include <string>
#include <vector>

#include "app/bench/runner.h"

namespace clshade {

// frame_ms ≈ intercept + slope·x over a scaling series (default variant),
// least squares; x is triangles or pixels.
struct CostFit {
  std::string series;          // "triangles" or "pixels"
  std::string group;
  size_t points = 0;
  double intercept_ms = 0, slope_ms = 0, r2 = 0;  // slope per unit of x
};
std::vector<CostFit> fit_series(const BenchResults& r);

std::string results_json(const BenchResults& r);
std::string results_csv(const BenchResults& r);
std::string results_markdown(const BenchResults& r);

// Writes results.json, results.csv and results.md into dir, each atomically.
void write_bench_results(const std::string& dir, const BenchResults& r);

}  // namespace clshade
