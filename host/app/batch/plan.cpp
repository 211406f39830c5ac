// Expansion: base scene JSON (read once per file) → merge patch of the
// overrides → `set` → the sweep values → scene loader → the orbit's camera.
// The orbit is applied to the loaded camera, not the JSON, so that it can
// rotate the loader's defaults (up, target) like given values.
#include "app/batch/plan.h"

#include <cmath>
#include <filesystem>
#include <map>
#include <set>

#include <fmt/args.h>
#include <fmt/format.h>
#include <OpenImageIO/oiioversion.h>

#include "app/batch/contact_sheet.h"
#include "base/errors.h"
#include "image/image_io.h"
#include "scene/loader.h"

namespace clshade {
namespace {

namespace fs = std::filesystem;

// Rodrigues: v turned by `degrees` about the unit axis k (right-hand rule).
glm::dvec3 rotate(const glm::dvec3& v, const glm::dvec3& k, double degrees) {
  const double a = glm::radians(degrees), c = std::cos(a), s = std::sin(a);
  return v * c + glm::cross(k, v) * s + k * glm::dot(k, v) * (1 - c);
}

Camera orbit_camera(const Camera& base, const OrbitSpec& o, double degrees) {
  const glm::dvec3 axis = glm::normalize(o.axis.value_or(base.up));
  const glm::dvec3 center = o.center.value_or(base.target);
  Camera c = base;
  c.eye = center + rotate(base.eye - center, axis, degrees);
  c.target = center + rotate(base.target - center, axis, degrees);
  c.up = rotate(base.up, axis, degrees);
  return c;
}

class Expander {
 public:
  Expander(const Manifest& m, const PlanOptions& o) : m_(m), o_(o) {}

  BatchPlan run() {
    for (std::size_t e = 0; e < m_.renders.size(); ++e) entry(e);
    return std::move(plan_);
  }

 private:
  [[noreturn]] void fail(const std::string& place, const std::string& problem) const {
    throw InputError(m_.path, place, problem);
  }

  const ojson& base_json(const RenderEntry& e) {
    auto it = bases_.find(e.scene);
    if (it != bases_.end()) return it->second;
    if (!e.scene.empty() && !fs::exists(e.scene)) fail(e.place + "/scene", "scene file not found: " + e.scene);
    ojson doc = e.scene.empty() ? parse_strict_json(default_scene_json(), "<default scene>")
                                : load_strict_json(e.scene, "scene file");
    return bases_.emplace(e.scene, std::move(doc)).first->second;
  }

  // JSON Patch's "add" on an existing parent: a typo in a material's name must
  // not create a new, unused material.
  void set_value(ojson& doc, const std::string& pointer, const ojson& value, const std::string& place) const {
    const ojson::json_pointer ptr(pointer);
    const ojson::json_pointer parent = ptr.parent_pointer();
    if (!doc.contains(parent))
      fail(place, fmt::format("the scene has no \"{}\" to set \"{}\" in", parent.to_string(), ptr.back()));
    ojson& container = doc[parent];
    if (container.is_object()) {
      container[ptr.back()] = value;
    } else if (container.is_array()) {
      const std::string& key = ptr.back();
      std::size_t i = 0;
      bool ok = !key.empty() && key.find_first_not_of("0123456789") == std::string::npos;
      if (ok) i = std::stoul(key);
      if (!ok || i >= container.size())
        fail(place, fmt::format("\"{}\" is not an element of the scene's array \"{}\" ({} elements)", key,
                                parent.to_string(), container.size()));
      container[i] = value;
    } else {
      fail(place, fmt::format("the scene's \"{}\" is a {}, not an object or array", parent.to_string(),
                              container.type_name()));
    }
  }

  Scene load(const RenderEntry& e, const ojson& doc, const ojson& values) const {
    const std::string name = e.scene.empty() ? "<default scene>" : e.scene;
    const std::string dir = e.scene.empty() ? "" : fs::path(e.scene).parent_path().string();
    try {
      Scene s = read_scene(doc, name, dir);
      if (o_.width) s.image.width = o_.width;
      if (o_.height) s.image.height = o_.height;
      return s;
    } catch (const InputError& err) {
      fail(e.place, fmt::format("scene {} with this entry's changes{}: {}: {}", name, describe(values, true),
                                err.place().empty() ? "top level" : err.place(), err.problem()));
    }
  }

  // " (n = 27, ks = 0.25)": which combination a message is about.
  static std::string describe(const ojson& values, bool generated_only) {
    std::string out;
    for (const auto& [k, v] : values.items()) {
      if (generated_only && (k == "name" || k == "index")) continue;
      out += fmt::format("{}{} = {}", out.empty() ? "" : ", ", k, v.dump());
    }
    return out.empty() ? "" : " (" + out + ")";
  }

  // A pattern filled in, or an InputError listing the placeholders there are.
  std::string fill(const std::string& pattern, const ojson& values, const std::string& place) const {
    try {
      return format_pattern(pattern, values);
    } catch (const fmt::format_error& err) {
      std::vector<std::string> names;
      for (const auto& [k, v] : values.items()) names.push_back("{" + k + "}");
      fail(place, fmt::format("cannot fill in \"{}\": {}; placeholders here: {}", pattern, err.what(),
                              fmt::join(names, " ")));
    }
  }

  std::string output_path(const std::string& pattern, const ojson& values, const std::string& place) const {
    const fs::path filled(fill(pattern, values, place));
    if (!o_.allow_outside_output) check_inside_output_dir(filled, place);
    const fs::path path = filled.is_absolute() ? filled : fs::path(o_.output_dir) / filled;
    return path.lexically_normal().string();
  }

  // The expanded pattern must name a file inside -o OUTPUT_DIR: relative, no
  // ".." that climbs out, and no symlink on the way that leads out (the part
  // of the path that exists is resolved, as the write would resolve it).
  void check_inside_output_dir(const fs::path& filled, const std::string& place) const {
    const char* allow = "; outputs must stay inside the output folder (-o), or give --allow-outside-output";
    if (filled.is_absolute())
      fail(place, fmt::format("output \"{}\" is an absolute path{}", filled.string(), allow));
    const fs::path normal = filled.lexically_normal();
    if (normal.empty() || *normal.begin() == ".." || normal == ".")
      fail(place, fmt::format("output \"{}\" leaves the output folder{}", filled.string(), allow));
    std::error_code ec;
    const fs::path resolved = fs::weakly_canonical(output_root() / normal, ec);
    const fs::path rel = resolved.lexically_relative(output_root());
    if (ec || rel.empty() || *rel.begin() == "..")
      fail(place, fmt::format("output \"{}\" leads out of the output folder through a symbolic link (to {}){}",
                              filled.string(), resolved.string(), allow));
  }

  const fs::path& output_root() const {
    if (output_root_.empty()) {
      std::error_code ec;
      output_root_ = fs::weakly_canonical(fs::absolute(o_.output_dir), ec);
      if (ec) output_root_ = fs::absolute(o_.output_dir).lexically_normal();
    }
    return output_root_;
  }

  // The entry's job count (sweep values multiplied, times the orbit's
  // frames), computed before expanding, so that the bound costs nothing.
  void check_job_count(const RenderEntry& r) const {
    long double count = r.orbit ? r.orbit->frames : 1;
    for (const SweepAxis& a : r.sweep) count *= a.values.size();
    const long double total = count + plan_.jobs.size();
    if (total > kMaxBatchJobs)
      fail(r.place, fmt::format("the manifest makes {:.0f} renders{}, more than the {} one batch may hold; "
                                "split it into several manifests",
                                double(total), plan_.jobs.empty() ? "" : " up to this entry", kMaxBatchJobs));
  }

  void claim(const std::string& output, const std::string& place) {
    const auto [it, added] = owners_.emplace(output, place);
    if (!added)
      fail(place, fmt::format("output \"{}\" is also written by {}; add a placeholder such as {{frame}}, {{index}} "
                              "or a sweep's name to the pattern",
                              output, it->second));
  }

  void entry(std::size_t e) {
    const RenderEntry& r = m_.renders[e];
    const std::size_t first_job = plan_.jobs.size();
    check_job_count(r);
    ojson doc = base_json(r);
    doc.merge_patch(r.overrides);
    for (const auto& [pointer, value] : r.set) set_value(doc, pointer, value, json_child(r.place + "/set", pointer));
    std::vector<std::size_t> at(r.sweep.size(), 0);  // an odometer over the axes, the last one fastest
    do {
      combination(r, e, doc, at);
    } while (next(r, at));
    if (r.contact_sheet) sheet(r, e, first_job);
  }

  bool next(const RenderEntry& r, std::vector<std::size_t>& at) const {
    for (std::size_t a = at.size(); a-- > 0;) {
      if (++at[a] < r.sweep[a].values.size()) return true;
      at[a] = 0;
    }
    return false;
  }

  void combination(const RenderEntry& r, std::size_t e, ojson doc, const std::vector<std::size_t>& at) {
    ojson values = ojson::object();
    values["name"] = r.name;
    for (std::size_t a = 0; a < at.size(); ++a) {
      const SweepAxis& axis = r.sweep[a];
      for (const std::string& t : axis.targets)
        set_value(doc, t, axis.values[at[a]], fmt::format("{}/sweep/{}/set", r.place, a));
      values[axis.name] = axis.values[at[a]];
      values[axis.name + "_index"] = at[a];
    }
    const Scene scene = load(r, doc, values);
    const int frames = r.orbit ? r.orbit->frames : 1;
    for (int f = 0; f < frames; ++f) {
      BatchJob job;
      job.index = plan_.jobs.size();
      job.entry = e;
      job.scene = scene;
      job.values = values;
      if (r.orbit) {
        const double angle = r.orbit->start + r.orbit->degrees * f / frames;
        job.scene.camera = orbit_camera(scene.camera, *r.orbit, angle);
        job.values["frame"] = f;
        job.values["angle"] = angle;
      }
      job.values["index"] = job.index;
      job.output = output_path(r.output, job.values, r.place + "/output");
      check_format(job.output, r.place + "/output");
      claim(job.output, r.place + describe(job.values, true));
      plan_.jobs.push_back(std::move(job));
    }
  }

  void check_format(const std::string& output, const std::string& place, bool eight_bit_only = false) const {
    try {
      const bool is_float = is_float_format(output);
      if (eight_bit_only && is_float) fail(place, "a contact sheet is an 8-bit image: use .png, .jpg or .tif");
    } catch (const InputError& err) {
      fail(place, err.problem());
    }
  }

  void sheet(const RenderEntry& r, std::size_t e, std::size_t first_job) {
    SheetJob s;
    s.entry = e;
    s.spec = *r.contact_sheet;
    const std::string& place = s.spec.place;
    s.output = output_path(s.spec.output, ojson{{"name", r.name}}, place + "/output");
    check_format(s.output, place + "/output", true);
    claim(s.output, place);
    for (std::size_t j = first_job; j < plan_.jobs.size(); ++j) {
      s.jobs.push_back(j);
      s.labels.push_back(fill(s.spec.label, plan_.jobs[j].values, place + "/label"));
    }
    if (s.spec.columns == 0)
      s.spec.columns = !r.sweep.empty() && !r.orbit ? int(r.sweep.back().values.size())
                                                    : int(std::ceil(std::sqrt(double(s.jobs.size()))));
    check_text(s.spec.title, place + "/title");
    for (const std::string& label : s.labels) check_text(label, place + "/label");
    if (!s.spec.label.empty() || !s.spec.title.empty()) resolve_font(s.spec);
    plan_.sheets.push_back(std::move(s));
  }

  void check_text(const std::string& text, const std::string& place) const {
    if (sheet_text_supports_unicode()) return;
    for (unsigned char c : text)
      if (c >= 0x80)
        fail(place, fmt::format("\"{}\" is not ASCII, and this OpenImageIO ({}) draws only ASCII text correctly "
                                "(OpenImageIO issue #3933); write e.g. \"deg\" for \"°\"",
                                text, OIIO_VERSION_STRING));
  }

  void resolve_font(ContactSheetSpec& spec) const {
    if (spec.font.empty()) {
      spec.font = default_font_path();
      if (!fs::exists(spec.font))
        fail(spec.place, fmt::format("contact sheet labels need a TrueType font and the default, {}, is not "
                                     "installed (Debian: apt-get install fonts-dejavu-core); or give \"font\": PATH",
                                     spec.font));
      return;
    }
    fs::path p(spec.font);
    if (!p.is_absolute() && !m_.dir.empty()) p = fs::path(m_.dir) / p;
    spec.font = p.lexically_normal().string();
    if (!fs::is_regular_file(spec.font)) fail(spec.place + "/font", "font file not found: " + spec.font);
  }

  const Manifest& m_;
  const PlanOptions& o_;
  BatchPlan plan_;
  std::map<std::string, ojson> bases_;            // scene file → its JSON
  std::map<std::string, std::string> owners_;     // output → who writes it
  mutable fs::path output_root_;                  // output_dir, absolute, symlinks resolved
};

}  // namespace

std::string format_pattern(const std::string& pattern, const ojson& values) {
  fmt::dynamic_format_arg_store<fmt::format_context> args;
  for (const auto& [k, v] : values.items()) {
    if (v.is_number_unsigned()) args.push_back(fmt::arg(k.c_str(), v.get<unsigned long long>()));
    else if (v.is_number_integer()) args.push_back(fmt::arg(k.c_str(), v.get<long long>()));
    else if (v.is_number()) args.push_back(fmt::arg(k.c_str(), v.get<double>()));
    else if (v.is_string()) args.push_back(fmt::arg(k.c_str(), v.get<std::string>()));
    else args.push_back(fmt::arg(k.c_str(), v.dump()));
  }
  return fmt::vformat(pattern, args);
}

BatchPlan expand_plan(const Manifest& manifest, const PlanOptions& options) {
  return Expander(manifest, options).run();
}

}  // namespace clshade
