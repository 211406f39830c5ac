// Texture and surface-detail input as a user meets it (SPEC §5, §6): bad
// texture files (missing, truncated, empty, 0×0, a folder, 1e5×1e5 in the
// header) and the OpenCL backend's and the mesh tool's refusals (what it
// cannot bake) end with exit 2, one line naming the file and the problem,
// and no output file.
#include <gtest/gtest.h>

#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "support/cli_harness.h"

namespace fs = std::filesystem;
using clshade::testing::RunResult;

namespace {

const std::string kTextures = std::string(CLSHADE_SOURCE_DIR) + "/scenes/textures/";

fs::path temp_dir() {
  fs::path d = fs::temp_directory_path() / ("clshade_texture_input_" + std::to_string(getpid()));
  fs::create_directories(d);
  return d;
}

std::string write_file(const std::string& name, const std::string& bytes) {
  const fs::path p = temp_dir() / name;
  std::ofstream(p, std::ios::binary) << bytes;
  return p.string();
}

// A small scene whose one material is `material` (JSON text) on a plane.
std::string scene_with(const std::string& name, const std::string& material, const std::string& object_extra = "") {
  return write_file(name, R"({
  "image": {"width": 48, "height": 32},
  "camera": {"eye": [0, 3, 3], "target": [0, 0, 0]},
  "lights": [{"type": "point", "position": [2, 4, 3]}],
  "materials": {"m": )" + material + R"(},
  "objects": [{"mesh": {"primitive": "plane", "size": 2}, "material": "m")" + object_extra + R"(}]
})");
}

// Exit 2, every piece in the output, which is one line, and no output file.
void expect_refused(const std::string& args, const fs::path& out, const std::vector<std::string>& pieces) {
  fs::remove(out);
  const RunResult r = clshade::testing::run_clshade(args + " -o " + out.string());
  EXPECT_EQ(r.code, 2) << args << "\n" << r.output;
  for (const auto& p : pieces) EXPECT_NE(r.output.find(p), std::string::npos) << "missing \"" << p << "\" in: " << r.output;
  EXPECT_EQ(r.output.find('\n'), r.output.size() - 1) << "one line: " << r.output;
  EXPECT_FALSE(fs::exists(out)) << args;
}

}  // namespace

TEST(TextureInput, BadTextureFilesExitTwoWithoutOutput) {
  const std::string good = clshade::testing::read_bytes(kTextures + "checker.png");
  const struct {
    std::string file, bytes, problem;
  } cases[] = {
      {"truncated.png", good.substr(0, good.size() / 3), "cannot read"},
      {"empty.png", "", "the file is empty"},
      {"zero.ppm", "P6\n0 0\n255\n", "the image is empty"},
      {"huge.ppm", "P6\n100000 100000\n255\n", "over the budget"},
      {"garbage.png", "not an image", "cannot read the image"},
  };
  std::vector<std::pair<std::string, std::string>> files;  // path, problem
  for (const auto& c : cases) files.push_back({write_file(c.file, c.bytes), c.problem});
  files.push_back({(temp_dir() / "missing.png").string(), "no such file"});
  fs::create_directories(temp_dir() / "folder.png");
  files.push_back({(temp_dir() / "folder.png").string(), "not a regular file"});
  for (const auto& [path, problem] : files) {
    for (const char* key : {"texture", "bump"}) {
      const std::string scene = scene_with(std::string(key) + ".json", "{\"" + std::string(key) +
                                                                          "\": {\"file\": \"" + path + "\"}}");
      for (const char* backend : {"host", "opencl"})
        expect_refused(std::string("render ") + scene + " --backend " + backend, temp_dir() / "out.png",
                       {path, problem, std::string("/materials/m/") + key, scene});
    }
  }
}

// Each surface-detail feature renders on both backends (the OpenCL refusals
// are gone: kernels/surface_textures.h draws them), and `clshade check`
// holds between them.
TEST(TextureInput, BothBackendsDrawTexturesBumpMapsAndSolidTextures) {
  const std::string checker = kTextures + "checker.png";
  const struct {
    std::string name, material;
  } cases[] = {
      {"texture", "{\"texture\": {\"file\": \"" + checker + "\"}}"},
      {"bump", "{\"bump\": {\"file\": \"" + checker + "\"}}"},
      {"solid", R"({"solid": {"pattern": "wood", "colors": [[0.5, 0.3, 0.1], [0.8, 0.6, 0.3]]}})"},
  };
  for (const auto& c : cases) {
    const std::string scene = scene_with(c.name + ".json", c.material, "");
    for (const char* backend : {"opencl", "host"}) {
      const fs::path out = temp_dir() / (c.name + "_" + backend + ".png");
      fs::remove(out);
      const RunResult r =
          clshade::testing::run_clshade("render " + scene + " --backend " + backend + " -o " + out.string());
      EXPECT_EQ(r.code, 0) << c.name << " on " << backend << ": " << r.output;
      EXPECT_TRUE(fs::exists(out)) << c.name << " on " << backend;
    }
    const RunResult check = clshade::testing::run_clshade("check " + scene);
    EXPECT_EQ(check.code, 0) << c.name << ": " << check.output;
  }
}

// A kt texture (SPEC §5) is drawn by both backends (each layer's kt, and
// a screen door's Bayer test, per pixel), on an interpolated and on a
// screen-door material, and the kernels pass check against the reference.
TEST(TextureInput, BothBackendsDrawKtTextures) {
  const std::string checker = kTextures + "checker.png";
  for (const char* mode : {"interpolated", "screen_door"}) {
    const std::string scene = scene_with(
        std::string("kt_texture_") + mode + ".json",
        "{\"transparency\": \"" + std::string(mode) + "\", \"texture\": {\"file\": \"" + checker +
            "\", \"target\": \"kt\"}}",
        "");
    for (const char* backend : {"opencl", "host"}) {
      const fs::path out = temp_dir() / (std::string("kt_") + mode + "_" + backend + ".png");
      const RunResult r =
          clshade::testing::run_clshade("render " + scene + " --backend " + backend + " -o " + out.string());
      EXPECT_EQ(r.code, 0) << mode << " on " << backend << ": " << r.output;
      EXPECT_TRUE(fs::exists(out)) << mode << " on " << backend;
    }
    const RunResult check = clshade::testing::run_clshade("check " + scene);
    EXPECT_EQ(check.code, 0) << mode << ": " << check.output;
  }
}

TEST(TextureInput, MeshToolRefusesWhatItCannotBake) {
  const std::string mesh = write_file("tri.off", "OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n");
  const std::string checker = kTextures + "checker.png";
  const struct {
    std::string name, material, extra, place, problem;
  } cases[] = {
      {"bump", "{\"bump\": {\"file\": \"" + checker + "\"}}", "", "/materials/m/bump", "cannot be baked"},
      {"kd_texture", "{\"texture\": {\"file\": \"" + checker + "\", \"target\": \"kd\"}}", "",
       "/materials/m/texture", "only an \"Od\" texture can be baked"},
      {"ks_texture", "{\"texture\": [{\"file\": \"" + checker + "\"}, {\"file\": \"" + checker +
           "\", \"target\": \"ks\"}]}", "", "/materials/m/texture/1", "only an \"Od\" texture"},
      {"details", "{}", R"(, "details": [{"mesh": {"primitive": "plane", "size": 0.5}, "material": "m"}])",
       "/objects/0/details", "cannot be baked"},
  };
  for (const auto& c : cases) {
    const std::string scene = scene_with("mesh_" + c.name + ".json", c.material, c.extra);
    expect_refused("mesh " + mesh + " --scene " + scene, temp_dir() / ("baked_" + c.name + ".ply"),
                   {scene, c.place, c.problem});
  }
}
