#include "app/bench/results.h"

#include <cmath>
#include <filesystem>
#include <map>
#include <set>

#include <fmt/format.h>

#include "base/atomic_file.h"
#include "verify/reference_comparison.h"
#include "base/strict_json.h"

namespace clshade {
namespace {

const BenchRow* find_row(const BenchResults& r, const std::string& case_name, const std::string& variant) {
  for (const BenchRow& row : r.rows)
    if (row.case_name == case_name && row.variant == variant && row.failure.empty()) return &row;
  return nullptr;
}

double pass_ms(const BenchRow& row, const std::string& name) {
  for (const auto& [n, ms] : row.passes)
    if (n == name) return ms;
  return 0;
}

std::string psnr_text(double psnr) { return std::isinf(psnr) ? "inf" : fmt::format("{:.1f}", psnr); }

std::string md_escape(const std::string& s) {
  std::string out;
  for (char c : s) out += c == '|' ? std::string("\\|") : std::string(1, c);
  return out;
}

std::string csv_field(const std::string& s) {
  if (s.find_first_of(",\"\n") == std::string::npos) return s;
  std::string out = "\"";
  for (char c : s) out += c == '"' ? std::string("\"\"") : std::string(1, c);
  return out + "\"";
}

}  // namespace

std::vector<CostFit> fit_series(const BenchResults& r) {
  std::map<std::pair<std::string, std::string>, std::vector<std::pair<double, double>>> points;
  for (const BenchCaseInfo& c : r.cases) {
    if (c.series.empty()) continue;
    const BenchRow* row = find_row(r, c.name, "default");
    if (!row) continue;
    const double x = c.series == "triangles" ? double(c.triangles) : double(c.width) * c.height;
    points[{c.series, c.group}].emplace_back(x, row->frame_ms);
  }
  std::vector<CostFit> fits;
  for (const auto& [key, p] : points) {
    if (p.size() < 2) continue;
    CostFit f;
    f.series = key.first;
    f.group = key.second;
    f.points = p.size();
    double sx = 0, sy = 0, sxx = 0, sxy = 0;
    for (auto [x, y] : p) sx += x, sy += y, sxx += x * x, sxy += x * y;
    const double n = double(p.size()), den = n * sxx - sx * sx;
    if (den <= 0) continue;
    f.slope_ms = (n * sxy - sx * sy) / den;
    f.intercept_ms = (sy - f.slope_ms * sx) / n;
    double ss_res = 0, ss_tot = 0;
    for (auto [x, y] : p) {
      ss_res += std::pow(y - (f.intercept_ms + f.slope_ms * x), 2);
      ss_tot += std::pow(y - sy / n, 2);
    }
    f.r2 = ss_tot > 0 ? 1 - ss_res / ss_tot : 1;
    fits.push_back(f);
  }
  return fits;
}

std::string results_json(const BenchResults& r) {
  ojson j;
  j["format"] = "clshade-bench-results/1";
  j["suite"] = r.suite;
  j["started"] = r.started;
  j["machine"] = r.machine;
  j["device"] = r.device;
  j["runs"] = r.runs;
  if (r.ceiling.copy_gbs > 0)
    j["machine_ceiling"] = {{"fma_w8_gflops", r.ceiling.fma_w8_gflops}, {"fma_w16_gflops", r.ceiling.fma_w16_gflops},
                            {"copy_gbs", r.ceiling.copy_gbs}, {"fill_gbs", r.ceiling.fill_gbs},
                            {"method", r.ceiling.method}};
  j["variants"] = ojson::array();
  for (const BenchVariant& v : r.variants)
    j["variants"].push_back({{"name", v.name}, {"description", v.description}, {"disables", v.disables}});
  j["cases"] = ojson::array();
  for (const BenchCaseInfo& c : r.cases)
    j["cases"].push_back({{"name", c.name}, {"group", c.group}, {"series", c.series}, {"width", c.width},
                          {"height", c.height}, {"triangles", c.triangles}, {"vertices", c.vertices},
                          {"load_ms", c.load_ms}, {"reference_ms", c.reference_ms}, {"fragments", c.fragments},
                          {"covered_pixels", c.covered_pixels}});
  j["rows"] = ojson::array();
  for (const BenchRow& row : r.rows) {
    ojson x;
    x["case"] = row.case_name;
    x["group"] = row.group;
    x["series"] = row.series;
    x["variant"] = row.variant;
    x["renderer"] = row.renderer;
    x["kernel_variant"] = row.kernel_variant;
    x["width"] = row.width;
    x["height"] = row.height;
    x["triangles"] = row.triangles;
    if (!row.failure.empty()) {
      x["failure"] = row.failure;
    } else {
      x["runs"] = row.runs;
      x["frame_ms"] = row.frame_ms;
      x["frame_min_ms"] = row.frame_min_ms;
      x["frame_max_ms"] = row.frame_max_ms;
      x["setup_ms"] = row.setup_ms;
      x["passes"] = ojson::object();
      for (const auto& [n, ms] : row.passes) x["passes"][n] = ms;
      if (!row.floors.empty()) {
        x["floors"] = ojson::object();
        for (const auto& [n, ms] : row.floors) x["floors"][n] = ms;
      }
      if (row.has_error) {
        x["error"] = {{"all", error_stats_json(row.all)}, {"smooth", error_stats_json(row.smooth)},
                      {"worst_smooth_8bit", row.worst_smooth_8bit}};
      }
      x["pareto"] = row.pareto;
    }
    j["rows"].push_back(std::move(x));
  }
  j["fits"] = ojson::array();
  for (const CostFit& f : fit_series(r))
    j["fits"].push_back({{"series", f.series}, {"group", f.group}, {"points", f.points},
                         {"intercept_ms", f.intercept_ms}, {"slope_ms", f.slope_ms}, {"r2", f.r2}});
  return j.dump(2) + "\n";
}

std::string results_csv(const BenchResults& r) {
  std::string out =
      "case,group,series,variant,renderer,width,height,triangles,frame_ms,frame_min_ms,frame_max_ms,setup_ms,"
      "shade_ms,raster_ms,max_abs,rmse,psnr,share_8bit_off,smooth_max_abs,smooth_rmse,worst_smooth_8bit,pareto,"
      "failure\n";
  for (const BenchRow& row : r.rows) {
    const bool ok = row.failure.empty();
    const bool e = ok && row.has_error;
    out += fmt::format("{},{},{},{},{},{},{},{},", csv_field(row.case_name), csv_field(row.group), row.series,
                       csv_field(row.variant), row.renderer, row.width, row.height, row.triangles);
    if (ok)
      out += fmt::format("{:.4f},{:.4f},{:.4f},{:.2f},{:.4f},{:.4f},", row.frame_ms, row.frame_min_ms,
                         row.frame_max_ms, row.setup_ms, pass_ms(row, "shade"), pass_ms(row, "raster"));
    else
      out += ",,,,,,";
    if (e)
      out += fmt::format("{:.6g},{:.6g},{},{:.6g},{:.6g},{:.6g},{},", row.all.max_abs, row.all.rmse,
                         std::isinf(row.all.psnr) ? "inf" : fmt::format("{:.3f}", row.all.psnr),
                         row.all.share_8bit_off, row.smooth.max_abs, row.smooth.rmse, row.worst_smooth_8bit);
    else
      out += ",,,,,,,";
    out += fmt::format("{},{}\n", row.pareto ? 1 : 0, csv_field(row.failure));
  }
  return out;
}

std::string results_markdown(const BenchResults& r) {
  std::string md = "# clshade benchmark results\n\n";
  md += fmt::format("- suite `{}`, started {}\n", r.suite, r.started);
  md += fmt::format("- machine: {}\n- OpenCL device: {}\n", r.machine, r.device);
  md += fmt::format("- each time is the median of {} warm frames after one warm-up frame (min–max in "
                    "results.csv); a frame is what `clshade render` times: every pass and the 8-bit readback\n",
                    r.runs);
  md += "- error: against the double-precision host reference, on mapped values in [0, 1] (`clshade check`'s "
        "metrics); \"smooth\" excludes pixels at or next to discontinuities\n";
  if (r.ceiling.copy_gbs > 0)
    md += fmt::format("- machine ceiling: FP32 FMA {:.1f} GFLOP/s on float8 (the 8-wide kernels' width), {:.1f} on "
                      "float16; memory {:.1f} GB/s copying (read + written), {:.1f} GB/s filling ({})\n",
                      r.ceiling.fma_w8_gflops, r.ceiling.fma_w16_gflops, r.ceiling.copy_gbs, r.ceiling.fill_gbs,
                      md_escape(r.ceiling.method));
  for (const BenchRow& row : r.rows)
    if (row.renderer == "llvmpipe" && row.failure.empty()) {
      md += fmt::format("- peer: Mesa `{}` through OpenGL, `LP_NUM_THREADS=2`, same scene, same run\n",
                        row.kernel_variant);
      break;
    }

  // Against the peer.
  bool any_peer = false;
  for (const BenchRow& row : r.rows) any_peer |= row.renderer == "llvmpipe";
  if (any_peer) {
    md += "\n## Against llvmpipe\n\n| case | triangles | pixels | clshade ms | llvmpipe ms | llvmpipe / clshade | "
          "clshade RMSE | llvmpipe RMSE | worst smooth 8-bit clshade / llvmpipe |\n|---|---|---|---|---|---|---|---|---|\n";
    for (const BenchCaseInfo& c : r.cases) {
      const BenchRow* ours = find_row(r, c.name, "default");
      const BenchRow* peer = find_row(r, c.name, "llvmpipe");
      if (!peer) {
        for (const BenchRow& row : r.rows)
          if (row.case_name == c.name && row.renderer == "llvmpipe" && !row.failure.empty())
            md += fmt::format("| {} | {} | {} | | failed: {} | | | | |\n", md_escape(c.name), c.triangles,
                              c.width * c.height, md_escape(row.failure));
        continue;
      }
      if (!ours) continue;
      md += fmt::format("| {} | {} | {:.2f} M | {:.2f} | {:.2f} | **{:.2f}×** | {:.3g} | {:.3g} | {} / {} |\n",
                        md_escape(c.name), c.triangles, c.width * c.height / 1e6, ours->frame_ms, peer->frame_ms,
                        peer->frame_ms / ours->frame_ms, ours->all.rmse, peer->has_error ? peer->all.rmse : NAN,
                        ours->worst_smooth_8bit, peer->has_error ? std::to_string(peer->worst_smooth_8bit) : "–");
    }
  }

  // Time against error, per case with several rows.
  md += "\n## Variants: time against error\n\nPareto ✓: no other row of the case is both at least as fast and at "
        "least as accurate (RMSE over all pixels; within 1 % counts as equal) and better in one.\n";
  for (const BenchCaseInfo& c : r.cases) {
    std::vector<const BenchRow*> rows;
    for (const BenchRow& row : r.rows)
      if (row.case_name == c.name) rows.push_back(&row);
    if (rows.size() < 2) continue;
    const BenchRow* def = find_row(r, c.name, "default");
    md += fmt::format("\n### {}\n\n{} triangles, {}×{}\n\n| variant | frame ms | vs default | shade ms | RMSE | PSNR dB "
                      "| max abs (smooth) | 8-bit off >1 | worst smooth 8-bit | Pareto |\n"
                      "|---|---|---|---|---|---|---|---|---|---|\n",
                      md_escape(c.name), c.triangles, c.width, c.height);
    for (const BenchRow* row : rows) {
      if (!row->failure.empty()) {
        md += fmt::format("| {} | failed: {} | | | | | | | | |\n", row->variant, md_escape(row->failure));
        continue;
      }
      const std::string vs = def && def->frame_ms > 0 ? fmt::format("{:.2f}×", row->frame_ms / def->frame_ms) : "";
      md += fmt::format("| {} | {:.2f} | {} | {} | {:.3g} | {} | {:.3g} | {} | {} | {} |\n", row->variant,
                        row->frame_ms, vs,
                        row->renderer == "clshade" ? fmt::format("{:.2f}", pass_ms(*row, "shade")) : "",
                        row->all.rmse, psnr_text(row->all.psnr), row->smooth.max_abs, row->all.count_8bit_off,
                        row->worst_smooth_8bit, row->pareto ? "✓" : "");
    }
  }

  // Per-pass times of the default variant.
  std::vector<std::string> pass_names;
  for (const BenchRow& row : r.rows)
    if (row.variant == "default" && row.failure.empty())
      for (const auto& [n, ms] : row.passes)
        if (std::find(pass_names.begin(), pass_names.end(), n) == pass_names.end()) pass_names.push_back(n);
  md += "\n## Passes (default variant, median ms)\n\n| case | frame |";
  for (const auto& n : pass_names) md += " " + n + " |";
  md += "\n|---|---|";
  for (size_t i = 0; i < pass_names.size(); ++i) md += "---|";
  md += "\n";
  for (const BenchCaseInfo& c : r.cases) {
    const BenchRow* row = find_row(r, c.name, "default");
    if (!row) continue;
    md += fmt::format("| {} | {:.2f} |", md_escape(c.name), row->frame_ms);
    for (const auto& n : pass_names) {
      bool ran = false;
      for (const auto& [pn, ms] : row->passes) ran |= pn == n;
      md += ran ? fmt::format(" {:.2f} |", pass_ms(*row, n)) : " – |";
    }
    md += "\n";
    if (row->floors.empty()) continue;
    double floor_sum = 0;
    for (const auto& [fn, ms] : row->floors) floor_sum += ms;
    md += fmt::format("| ↳ floor | {:.2f} |", floor_sum);
    for (const auto& n : pass_names) {
      const auto f = std::find_if(row->floors.begin(), row->floors.end(), [&](const auto& x) { return x.first == n; });
      md += f != row->floors.end() ? fmt::format(" {:.2f} |", f->second) : " |";
    }
    md += "\n";
  }
  md += "\n– : the pass does not run for this scene (its kernel is not even built). ↳ floor: the least time the "
        "pass's bytes take at the measured copy bandwidth (shade: or its FLOPs at the float8 FMA peak, whichever is "
        "longer; docs/performance.md, \"Fixed costs per frame\", says what is counted); the frame column sums the "
        "floors stated; blank: no floor stated for that pass.\n";

  // Skipping.
  md += "\n## What skipping saves\n\nHidden fragments: triangles rasterized at pixel centres against the pixels "
        "they cover; shading runs once per visible pixel, so the difference is never shaded.\n\n"
        "| case | fragments | covered pixels | depth complexity | background pixels |\n|---|---|---|---|---|\n";
  for (const BenchCaseInfo& c : r.cases)
    if (c.covered_pixels > 0)
      md += fmt::format("| {} | {:.0f} | {:.0f} | {:.2f} | {:.1f} % |\n", md_escape(c.name), c.fragments,
                        c.covered_pixels, c.fragments / c.covered_pixels,
                        100.0 * (1.0 - c.covered_pixels / (double(c.width) * c.height)));
  bool any_skip = false;
  for (const BenchVariant& v : r.variants) any_skip |= !v.disables.empty();
  if (any_skip) {
    md += "\nEach row turns one skip off; the saving is what the skip is worth on that scene.\n\n"
          "| case | skip turned off | with it ms | without it ms | saved ms | saved |\n|---|---|---|---|---|---|\n";
    for (const BenchVariant& v : r.variants) {
      if (v.disables.empty()) continue;
      for (const BenchCaseInfo& c : r.cases) {
        const BenchRow* def = find_row(r, c.name, "default");
        const BenchRow* off = find_row(r, c.name, v.name);
        if (!def || !off) continue;
        md += fmt::format("| {} | {} (`{}`) | {:.2f} | {:.2f} | {:.2f} | {:.0f} % |\n", md_escape(c.name),
                          md_escape(v.disables), v.name, def->frame_ms, off->frame_ms, off->frame_ms - def->frame_ms,
                          100.0 * (off->frame_ms - def->frame_ms) / off->frame_ms);
      }
    }
  }

  // Scaling.
  const auto fits = fit_series(r);
  if (!fits.empty()) {
    md += "\n## How cost grows\n";
    for (const CostFit& f : fits) {
      const bool tri = f.series == "triangles";
      md += fmt::format("\n### {} against {}\n\n| {} | frame ms | ", f.group, f.series, tri ? "triangles" : "pixels");
      for (const auto& n : pass_names) md += n + " | ";
      md += "\n|---|---|";
      for (size_t i = 0; i < pass_names.size(); ++i) md += "---|";
      md += "\n";
      for (const BenchCaseInfo& c : r.cases) {
        if (c.series != f.series || c.group != f.group) continue;
        const BenchRow* row = find_row(r, c.name, "default");
        if (!row) continue;
        md += tri ? fmt::format("| {} | {:.2f} |", c.triangles, row->frame_ms)
                  : fmt::format("| {}×{} ({:.2f} M) | {:.2f} |", c.width, c.height, c.width * c.height / 1e6,
                                row->frame_ms);
        for (const auto& n : pass_names) md += fmt::format(" {:.2f} |", pass_ms(*row, n));
        md += "\n";
      }
      md += fmt::format("\nLeast squares: frame ≈ {:.2f} ms + {:.3f} ms per million {} (R² = {:.3f}, {} points)\n",
                        f.intercept_ms, f.slope_ms * 1e6, tri ? "triangles" : "pixels", f.r2, f.points);
    }
  }

  md += "\n## Variants\n\n| name | what it changes |\n|---|---|\n";
  for (const BenchVariant& v : r.variants) md += fmt::format("| {} | {} |\n", v.name, md_escape(v.description));
  return md;
}

void write_bench_results(const std::string& dir, const BenchResults& r) {
  std::filesystem::create_directories(dir);
  write_text_atomically(dir + "/results.json", results_json(r));
  write_text_atomically(dir + "/results.csv", results_csv(r));
  write_text_atomically(dir + "/results.md", results_markdown(r));
}

}  // namespace clshade
