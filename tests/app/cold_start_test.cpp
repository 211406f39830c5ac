// A cold start's helper process (host/app/kernel_helper.h): run as a user
// would, with fresh program caches. The helper compiles the frame's last
// kernels into PoCL's cache and writes nothing; a render on empty caches
// starts one, the next render of the scene does not; images are the same
// with and without it.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <set>
#include <string>
#include <unistd.h>

#include "support/cli_harness.h"

namespace fs = std::filesystem;

namespace {

using clshade::testing::read_bytes;
using clshade::testing::RunResult;

fs::path temp_dir() {
  fs::path d = fs::temp_directory_path() / ("clshade_cold_" + std::to_string(getpid()));
  fs::create_directories(d);
  return d;
}

// Fresh caches for one test: "POCL_CACHE_DIR=... CLSHADE_CACHE_DIR=...".
std::string fresh_caches(const std::string& name, fs::path* pocl = nullptr) {
  const fs::path base = temp_dir() / name;
  fs::remove_all(base);
  if (pocl) *pocl = base / "pocl";
  return "POCL_CACHE_DIR=" + (base / "pocl").string() + " CLSHADE_CACHE_DIR=" + (base / "clshade").string();
}

// The kernels PoCL's cache holds a compiled work-group function of.
std::set<std::string> compiled_kernels(const fs::path& pocl) {
  std::set<std::string> names;
  if (!fs::exists(pocl)) return names;
  for (const auto& e : fs::recursive_directory_iterator(pocl))
    if (e.path().extension() == ".so") names.insert(e.path().stem().string());
  return names;
}

bool is_pocl(const fs::path& report) {
  return nlohmann::json::parse(read_bytes(report))["device"].get<std::string>().find("Portable Computing Language") !=
         std::string::npos;
}

}  // namespace

// --kernel-helper builds the program and compiles shade (the default scene:
// 8 wide, 8-bit output), nothing before it, and writes no image or report.
TEST(ColdStart, HelperCompilesTheLastKernelsAndWritesNothing) {
  fs::path pocl;
  const std::string env = fresh_caches("helper", &pocl);
  const fs::path out = temp_dir() / "helper.png", rep = temp_dir() / "helper.json";
  RunResult r = clshade::testing::run_clshade(
      "render --width 64 --height 48 -o " + out.string() + " --report " + rep.string() + " --kernel-helper", env);
  ASSERT_EQ(r.code, 0) << r.output;
  EXPECT_FALSE(fs::exists(out));
  EXPECT_FALSE(fs::exists(rep));
  const std::set<std::string> kernels = compiled_kernels(pocl);
  if (kernels.empty()) GTEST_SKIP() << "no PoCL kernel cache in " << pocl;
  EXPECT_EQ(kernels, std::set<std::string>{"shade_pixels_x8"});
}

// On empty caches (and a helper allowed whatever the load) the render starts
// a helper and says so; the second render of the scene finds the marker and
// starts none. The image is the one a render without a helper writes.
TEST(ColdStart, FirstRenderStartsAHelperTheNextDoesNot) {
  const std::string env = fresh_caches("twice") + " CLSHADE_KERNEL_HELPER=1";
  bool helper[2];
  for (int k = 0; k < 2; ++k) {
    const fs::path rep = temp_dir() / ("twice" + std::to_string(k) + ".json");
    RunResult r = clshade::testing::run_clshade(
        "render --width 80 --height 60 -o " + (temp_dir() / ("twice" + std::to_string(k) + ".png")).string() +
            " --report " + rep.string(),
        env);
    ASSERT_EQ(r.code, 0) << r.output;
    if (k == 0 && !is_pocl(rep)) GTEST_SKIP() << "not PoCL";
    helper[k] = nlohmann::json::parse(read_bytes(rep))["kernel_helper"].get<bool>();
  }
  EXPECT_TRUE(helper[0]);
  EXPECT_FALSE(helper[1]);
  const fs::path plain = temp_dir() / "plain.png";
  RunResult r = clshade::testing::run_clshade("render --width 80 --height 60 -o " + plain.string(),
                                              fresh_caches("plain") + " CLSHADE_KERNEL_HELPER=0");
  ASSERT_EQ(r.code, 0) << r.output;
  EXPECT_EQ(read_bytes(temp_dir() / "twice0.png"), read_bytes(plain));
  EXPECT_EQ(read_bytes(temp_dir() / "twice1.png"), read_bytes(plain));
}

// CLSHADE_KERNEL_HELPER=0 starts none, even on empty caches.
TEST(ColdStart, HelperCanBeTurnedOff) {
  const fs::path rep = temp_dir() / "off.json";
  RunResult r = clshade::testing::run_clshade(
      "render --width 32 --height 32 -o " + (temp_dir() / "off.png").string() + " --report " + rep.string(),
      fresh_caches("off") + " CLSHADE_KERNEL_HELPER=0");
  ASSERT_EQ(r.code, 0) << r.output;
  EXPECT_FALSE(nlohmann::json::parse(read_bytes(rep))["kernel_helper"].get<bool>());
}
