// The video module (render/video_module.h): commands that draw nothing load none of GL, OpenCV, FFmpeg or LLVM, and
// gso works without the module; filming without it, or with a module that is not this gso's, exits 4 naming it.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <regex>
#include <set>
#include <string>

#include "support/test_files.h"

namespace {

namespace fs = std::filesystem;
using ::testing::HasSubstr;
using ::testing::Not;

using Result = gso::testing_support::CommandResult;

Result shell(const std::string& command) { return gso::testing_support::runCommand("{ " + command + "; } 2>&1"); }

const std::string kScene = std::string(GSO_SOURCE_DIR) + "/scenes/sphere_sine.yaml";
const std::string kSmallVideo = " --set video.width=64 --set video.height=48 --set video.fps=5";

// The libraries a command initialised, as the dynamic loader reports them (LD_DEBUG=libs: "calling init: FILE").
std::set<std::string> librariesOf(const std::string& command) {
  const Result r = shell("LD_DEBUG=libs " + command);
  EXPECT_EQ(r.status, 0) << command << "\n" << r.output.substr(r.output.size() > 4000 ? r.output.size() - 4000 : 0);
  std::set<std::string> libs;
  const std::regex init("calling init: (\\S+)");
  for (auto it = std::sregex_iterator(r.output.begin(), r.output.end(), init); it != std::sregex_iterator(); ++it) {
    libs.insert((*it)[1]);
  }
  return libs;
}

// GL (Mesa, llvmpipe's LLVM), OpenCV, FFmpeg and x264, and the module itself.
const std::regex kVideoLibrary(
    "libOSMesa|libGL|libgallium|libglapi|libLLVM|libopencv|libavcodec|libavformat|"
    "libavutil|libswscale|libx264|gso-video");

std::vector<std::string> videoLibraries(const std::set<std::string>& libs) {
  std::vector<std::string> v;
  for (const std::string& l : libs) {
    if (std::regex_search(l, kVideoLibrary)) v.push_back(l);
  }
  return v;
}

TEST(VideoModule, CommandsThatDrawNothingLoadNoVideoLibrary) {
  const fs::path d = gso::testing_support::freshDir("gso_video_module_", "libraries");
  const std::string gso = GSO_EXE;
  for (const std::string& args :
       {std::string("--version"), std::string("--help"), "params " + kScene, "columns " + kScene,
        "run " + kScene + " --duration 0.5s --out " + (d / "run").string(),
        "batch " + kScene + " --runs 2 --set duration=0.2s --jobs 2 --out " + (d / "batch").string(),
        "replay " + (d / "run" / "trace.csv").string() + " --scene " + kScene + " --out " + (d / "replay").string()}) {
    const std::set<std::string> libs = librariesOf(gso + " " + args);
    EXPECT_GT(libs.size(), 3u) << args << ": LD_DEBUG reported no libraries";
    EXPECT_THAT(videoLibraries(libs), ::testing::IsEmpty()) << "gso " << args;
  }
  // The check sees them where they are loaded: filming loads the module and, through it, all of them.
  const std::set<std::string> filming =
      librariesOf(gso + " render " + (d / "run").string() + kSmallVideo + " --out " + (d / "v.mp4").string());
  std::string all;
  for (const std::string& l : filming) all += l + "\n";
  for (const char* lib : {"gso-video.so", "libOSMesa", "libLLVM", "libopencv_core", "libavcodec", "libavformat"}) {
    EXPECT_THAT(all, HasSubstr(lib));
  }
}

// A copy of the build's gso in a directory of its own, which it takes for its build directory (gso-source-tree):
// it looks for the video module beside itself, where the test puts none, a broken one or another gso's.
struct MovedGso {
  fs::path dir;
  std::string exe;
  explicit MovedGso(const std::string& name) : dir(gso::testing_support::freshDir("gso_video_module_", name)) {
    const fs::path built = fs::path(GSO_EXE).parent_path();
    fs::copy_file(GSO_EXE, dir / "gso");
    fs::copy_file(built / "gso-source-tree", dir / "gso-source-tree");
    exe = (dir / "gso").string();
  }
  fs::path module() const { return dir / "gso-video.so"; }
  Result operator()(const std::string& args) const { return shell(exe + " " + args); }
};

// Without the module gso runs, lists and replays; filming exits 4 naming the module, before anything is simulated.
TEST(VideoModule, WithoutItGsoWorksAndFilmingExits4NamingIt) {
  const MovedGso gso("absent");
  Result r = gso("--version");
  EXPECT_EQ(r.status, 0) << r.output;
  EXPECT_THAT(r.output,
              HasSubstr("filming: not available: no video module gso-video.so (looked for " + gso.module().string()));
  r = gso("params sphere_sine");
  EXPECT_EQ(r.status, 0) << r.output;
  EXPECT_THAT(r.output, HasSubstr("video.width"));
  r = gso("run sphere_sine --duration 1s --out " + (gso.dir / "run").string());
  EXPECT_EQ(r.status, 0) << r.output;
  EXPECT_TRUE(fs::exists(gso.dir / "run" / "meta.json"));

  r = gso("run sphere_sine --duration 1s --video --out " + (gso.dir / "filmed").string());
  EXPECT_EQ(r.status, 4) << r.output;
  EXPECT_THAT(r.output, HasSubstr("gso: error: filming needs the video module gso-video.so, which is not installed: "
                                  "looked for '" +
                                  gso.module().string() + "'"));
  EXPECT_FALSE(fs::exists(gso.dir / "filmed")) << "refused before the run";
  EXPECT_THAT(r.output, HasSubstr("; without --video, gso runs the scene unfilmed"));
  r = gso("render " + (gso.dir / "run").string());
  EXPECT_EQ(r.status, 4) << r.output;
  EXPECT_THAT(r.output, HasSubstr("filming needs the video module gso-video.so"));
  EXPECT_FALSE(fs::exists(gso.dir / "run" / "video.mp4"));
  // What is wrong with the input is said first: the module is asked for only when there is something to film.
  r = gso("render " + (gso.dir / "no-such-run").string());
  EXPECT_EQ(r.status, 2) << r.output;
  EXPECT_THAT(r.output, HasSubstr("holds no complete run"));
  r = gso("render " + (gso.dir / "run").string() + " --set video.fps=500");
  EXPECT_EQ(r.status, 2) << r.output;
  r = gso("reproduce --quick --out " + (gso.dir / "paper").string());
  EXPECT_EQ(r.status, 4) << r.output;
  EXPECT_THAT(r.output, HasSubstr("; gso reproduce --no-video reproduces the paper without its videos"));
  EXPECT_FALSE(fs::exists(gso.dir / "paper")) << "refused before its runs";
}

// A renderer that cannot start (here: Mesa told to offer OpenGL 2.1, below the shaders' 3.3) is reported before
// the run that was to be filmed, not after it.
TEST(VideoModule, ARendererThatCannotStartIsReportedBeforeTheRun) {
  const fs::path d = gso::testing_support::freshDir("gso_video_module_", "no_gl");
  const Result r = shell("MESA_GL_VERSION_OVERRIDE=2.1 " + std::string(GSO_EXE) + " run " + kScene +
                         " --duration 1s --video --out " + (d / "run").string());
  EXPECT_EQ(r.status, 4) << r.output;
  EXPECT_FALSE(fs::exists(d / "run")) << r.output;
}

// A module that cannot be read as a library (unreadable to anyone but root, and garbage to root), one that is not
// gso's, one of another build: each is refused by name with exit 4, and gso's other commands go on working.
TEST(VideoModule, AModuleThatIsNotThisGsosIsRefusedByName) {
  const MovedGso gso("broken");
  ASSERT_EQ(gso("run sphere_sine --duration 1s --out " + (gso.dir / "run").string()).status, 0);
  const std::string render = "render " + (gso.dir / "run").string() + kSmallVideo;
  const std::string where = "the video module '" + gso.module().string() + "'";
  struct Case {
    std::string name, message;
  };
  const fs::path other = fs::path(GSO_OTHER_VIDEO_MODULE_DIR);
  for (const Case& c : {Case{"garbage", where + " cannot be loaded: " + gso.module().string()},
                        Case{"no-entry.so", where + " is not gso's: it has no function gso_video_api"},
                        Case{"other-build.so", where + " was built from gso 0.0.0-other, this gso is "},
                        Case{"other-interface.so", where + " has interface version 1 (0123456789ab), this gso needs "
                                                           "version 1 ("}}) {
    fs::remove(gso.module());
    if (c.name == "garbage") {
      std::ofstream(gso.module()) << "not a shared library\n";
      fs::permissions(gso.module(), fs::perms::none);
    } else {
      fs::copy_file(other / c.name, gso.module());
    }
    Result r = gso(render);
    EXPECT_EQ(r.status, 4) << c.name << ": " << r.output;
    EXPECT_THAT(r.output, HasSubstr(c.message)) << c.name;
    r = gso("--version");  // the file is there: --version does not load it
    EXPECT_THAT(r.output, HasSubstr("filming: video module " + gso.module().string() +
                                    " (found; loaded and checked only to film)"));
    EXPECT_FALSE(fs::exists(gso.dir / "run" / "video.mp4"));
    r = gso("params sphere_sine");
    EXPECT_EQ(r.status, 0) << c.name << ": " << r.output;
    r = gso("run sphere_sine --duration 0.2s --out " + (gso.dir / ("run-" + c.name)).string());
    EXPECT_EQ(r.status, 0) << c.name << ": " << r.output;
  }
  // The build's own module, put in the same place, films: the refusals above were the modules'.
  fs::remove(gso.module());
  fs::copy_file(fs::path(GSO_EXE).parent_path() / "gso-video.so", gso.module());
  const Result r = gso(render);
  EXPECT_EQ(r.status, 0) << r.output;
  EXPECT_TRUE(fs::exists(gso.dir / "run" / "video.mp4"));
}

}  // namespace
