// The fuzz test (label `fuzz`): gso run as a careless or hostile user would, on seeded mutations of scene
// files, flags, sensor CSVs and run directories, on traces that are not the ones their records vouch for, on
// render targets, and with two runs or campaigns started into one directory. For every case: an exit status of 0, 2, 3
// or 4 with a message, no signal, no hang, no file under a final name unless the command succeeded, nothing written
// outside the case's directory. The cases are the same on every run (one seed per class); a failure names
// the case, its seed and the command, so it can be replayed by hand. GSO_FUZZ_SALT=N (an integer) adds N to
// every class's seed, for more rounds by hand: `GSO_FUZZ_SALT=3 ctest --test-dir build -L fuzz`.
// The run-directory cases mutate files a run wrote, whose bytes hold the checkout's path and the commit,
// so they move with both.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include <algorithm>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <functional>
#include <map>
#include <random>
#include <set>
#include <string>
#include <vector>

#include "support/test_files.h"

namespace {

namespace fs = std::filesystem;
using gso::testing_support::fnv1a64;
using gso::testing_support::readFile;

const std::string kScenes = std::string(GSO_SOURCE_DIR) + "/scenes/";

// Shell-quoted; a NUL is dropped, since no argument of a real command line can hold one.
std::string quote(const std::string& s) {
  std::string q = "'";
  for (char c : s) {
    if (c == '\0') continue;
    q += c == '\'' ? std::string("'\\''") : std::string(1, c);
  }
  return q + "'";
}

// Text for a failure message: control characters shown as \xNN.
std::string quoteForMessage(const std::string& s) {
  std::string out;
  for (const char c : s) {
    if (static_cast<unsigned char>(c) < 0x20) {
      char buf[8];
      std::snprintf(buf, sizeof buf, "\\x%02x", static_cast<unsigned char>(c));
      out += buf;
    } else {
      out += c;
    }
  }
  return "'" + out + "'";
}

// Everything under `dir`, as relative paths.
std::set<std::string> listing(const fs::path& dir) {
  std::set<std::string> out;
  std::error_code ec;
  for (fs::recursive_directory_iterator it(dir, ec), end; !ec && it != end; it.increment(ec)) {
    out.insert(fs::relative(it->path(), dir).string());
  }
  return out;
}

std::uint64_t salt() {
  const char* text = std::getenv("GSO_FUZZ_SALT");
  return text == nullptr ? 0 : std::stoull(text);
}

// The text with its k-th LF (from 0) replaced by line_end(k).
std::string withLineEnds(const std::string& text, const std::function<std::string(size_t)>& line_end) {
  std::string out;
  size_t k = 0;
  for (char c : text) {
    if (c == '\n') {
      out += line_end(k++);
    } else {
      out += c;
    }
  }
  return out;
}

struct Fuzzer {
  std::mt19937_64 rng;
  explicit Fuzzer(std::uint64_t seed) : rng(seed + salt()) {}
  size_t below(size_t n) { return n == 0 ? 0 : static_cast<size_t>(rng() % n); }
  template <class T>
  const T& pick(const std::vector<T>& v) {
    return v[below(v.size())];
  }

  // One random edit of a text: the classes of damage the issue lists.
  std::string mutate(std::string t) {
    static const std::vector<std::string> values{"nan",
                                                 "inf",
                                                 "-inf",
                                                 "-1",
                                                 "0",
                                                 "1e308",
                                                 "-1e308",
                                                 "99999999999999999999",
                                                 "''",
                                                 "\"\"",
                                                 "[]",
                                                 "{}",
                                                 "[1, 2",
                                                 "\"\\xff\"",
                                                 "~",
                                                 "null",
                                                 "true",
                                                 "0x10",
                                                 "1e-400",
                                                 "é",
                                                 std::string("\0", 1),
                                                 "\t",
                                                 "a: b"};
    static const std::vector<std::string> bytes{
        std::string("\0", 1), "\xff", "\xc3", "\n", ":", "[", "{", "-", "#", "'", "\"", "\r", ",", " ", "\xef\xbb\xbf"};
    if (t.empty()) return pick(bytes);
    switch (below(9)) {
      case 0:  // cut short
        return t.substr(0, below(t.size()));
      case 1:  // a byte gone
        return t.erase(below(t.size()), 1);
      case 2:  // a byte added
        return t.insert(below(t.size()), pick(bytes));
      case 3: {  // a number (or any word) replaced by an extreme or odd value
        std::vector<size_t> starts;
        for (size_t i = 0; i < t.size(); ++i) {
          if ((std::isdigit(static_cast<unsigned char>(t[i])) != 0) &&
              (i == 0 || !std::isalnum(static_cast<unsigned char>(t[i - 1]))))
            starts.push_back(i);
        }
        if (starts.empty()) return t + pick(values);
        const size_t s = pick(starts);
        size_t e = s;
        while (e < t.size() && (std::isalnum(static_cast<unsigned char>(t[e])) != 0 || t[e] == '.' || t[e] == '-')) ++e;
        return t.replace(s, e - s, pick(values));
      }
      case 4: {  // a line duplicated
        const size_t a = t.rfind('\n', below(t.size()));
        const size_t start = a == std::string::npos ? 0 : a + 1;
        const size_t end = t.find('\n', start);
        const std::string line = t.substr(start, end == std::string::npos ? std::string::npos : end - start + 1);
        return t.insert(start, line);
      }
      case 5:  // deep nesting
        return t.insert(below(t.size()), std::string(below(300) + 1, pick(std::vector<char>{'[', '{'})));
      case 6:  // a letter changed (keys misspelt)
      {
        const size_t i = below(t.size());
        t[i] = static_cast<char>('a' + below(26));
        return t;
      }
      case 7: {  // line ends: CR (classic Mac OS), CR LF, or a mixture
        const size_t style = below(3);
        return withLineEnds(t, [&](size_t) { return style == 0 || (style == 2 && below(2) == 0) ? "\r" : "\r\n"; });
      }
      default:  // the whole file swapped for garbage
        std::string g;
        for (size_t i = below(200); i > 0; --i) g += static_cast<char>(rng() & 0xff);
        return g;
    }
  }
};

struct Outcome {
  int status;
  std::string output;
};

// Runs `args` (already quoted) from inside `dir` with a timeout; checks the contract and returns the result.
Outcome check(const fs::path& dir, const std::string& args, const std::string& what,
              std::set<int> allowed = {0, 2, 3}) {
  const std::set<std::string> before = listing(dir.parent_path());
  const gso::testing_support::CommandResult r = gso::testing_support::runCommand(
      "cd " + quote(dir.string()) + " && timeout 60 " + std::string(GSO_EXE) + " " + args + " 2>&1");
  EXPECT_NE(r.status, 124) << what << ": hung (60 s)\n" << args;
  EXPECT_TRUE(r.status >= 0 && r.status < 128) << what << ": killed by a signal (" << r.status << ")\n" << args;
  EXPECT_TRUE(allowed.count(r.status)) << what << ": exit " << r.status << "\n" << args << "\n" << r.output;
  EXPECT_THAT(r.output, ::testing::Not(::testing::HasSubstr("internal error"))) << what << "\n" << args;
  if (r.status != 0) {
    EXPECT_FALSE(r.output.empty()) << what << ": failed without a message\n" << args;
  }
  // Nothing outside the case's own directory.
  std::set<std::string> after = listing(dir.parent_path());
  for (const std::string& p : after) {
    const bool inside = p.rfind(dir.filename().string(), 0) == 0;
    EXPECT_TRUE(inside || before.count(p)) << what << ": wrote '" << p << "' outside its directory\n" << args;
  }
  return {r.status, r.output};
}

TEST(Fuzz, SceneFiles) {
  Fuzzer f(20261215);
  const std::vector<std::string> bases{readFile(kScenes + "sphere_sine.yaml"), readFile(kScenes + "fig3_speed.yaml"),
                                       readFile(kScenes + "barrel_homeokinetic.yaml"),
                                       "robot: {type: sphere}\ncontroller: {type: constant, motors: [0.5, 0, 0]}\n"};
  const fs::path root = gso::testing_support::freshDir("gso_fuzz_", "scenes");
  for (int i = 0; i < 110; ++i) {
    const fs::path d = root / ("case" + std::to_string(i));
    fs::create_directories(d);
    std::string text = f.pick(bases);
    for (size_t k = f.below(3) + 1; k > 0; --k) text = f.mutate(text);
    std::ofstream(d / "scene.yaml", std::ios::binary) << text;
    const Outcome o = check(d, "run scene.yaml --duration 0.3s --out out", "scene case " + std::to_string(i));
    if (o.status == 2) {
      EXPECT_FALSE(fs::exists(d / "out")) << "case " << i << ": refused but wrote\n" << text;
    }
    if (o.status != 0) {
      EXPECT_FALSE(fs::exists(d / "out" / "trace.csv")) << "case " << i;
    }
    if (o.status == 0) {
      EXPECT_TRUE(fs::exists(d / "out" / "meta.json")) << "case " << i;
    }
  }
}

// A scene with CR, CR LF or mixed line ends is the same scene: YAML 1.2 reads every break as LF. (A file with
// CR line ends was read as one comment, and ran the defaults under its name.)
TEST(Fuzz, LineEndsDoNotChangeAScene) {
  const fs::path root = gso::testing_support::freshDir("gso_fuzz_", "line_ends");
  for (const std::string name : {"sphere_sine", "fig3_speed", "barrel_homeokinetic"}) {
    const std::string lf = readFile(kScenes + name + ".yaml");
    auto params = [&](const std::string& variant, const std::string& text) {
      const fs::path d = root / (name + "_" + variant);
      fs::create_directories(d);
      std::ofstream(d / (name + ".yaml"), std::ios::binary) << text;
      const Outcome o = check(d, "run " + name + ".yaml --duration 0.1s --out out", name + " " + variant);
      EXPECT_EQ(o.status, 0) << name << " " << variant << ": " << o.output;
      const std::string meta = readFile((d / "out" / "meta.json").string());
      return meta.empty() ? nlohmann::json() : nlohmann::json::parse(meta)["params"];
    };
    const nlohmann::json expected = params("lf", lf);
    ASSERT_FALSE(expected.is_null()) << name;
    EXPECT_EQ(params("cr", withLineEnds(lf, [](size_t) { return "\r"; })), expected) << name;
    EXPECT_EQ(params("crlf", withLineEnds(lf, [](size_t) { return "\r\n"; })), expected) << name;
    EXPECT_EQ(params("mixed", withLineEnds(lf, [](size_t k) { return k % 2 == 0 ? "\n" : "\r"; })), expected) << name;
  }
}

TEST(Fuzz, Flags) {
  Fuzzer f(7);
  const std::vector<std::string> keys{"physics.dt",
                                      "duration",
                                      "seed",
                                      "robot.type",
                                      "robot.range",
                                      "name",
                                      "controller.amplitude",
                                      "reward.scale",
                                      "noise.strength",
                                      "video.fps",
                                      "output.trace_every",
                                      "output.trace_from",
                                      "physics",
                                      "nope",
                                      "",
                                      "robot."};
  const std::vector<std::string> values{"0.01",
                                        "nan",
                                        "-1",
                                        "1e308",
                                        "",
                                        "[1,2,3]",
                                        "[",
                                        "../x",
                                        "..",
                                        "/tmp/x",
                                        "a\nb",
                                        "1\n---\n2",
                                        "\xff",
                                        "sphere",
                                        "barrel",
                                        "1h",
                                        "-0",
                                        "{dt: 0.01}",
                                        std::string(3000, '9'),
                                        "0.3s",
                                        "true"};
  const fs::path root = gso::testing_support::freshDir("gso_fuzz_", "flags");
  for (int i = 0; i < 80; ++i) {
    const fs::path d = root / ("case" + std::to_string(i));
    fs::create_directories(d);
    std::string args = "run " + quote(kScenes + "sphere_sine.yaml") + " --duration 0.3s --out out";
    for (size_t k = f.below(3) + 1; k > 0; --k) {
      switch (f.below(4)) {
        case 0:
          args += " --set " + quote(f.pick(keys) + "=" + f.pick(values));
          break;
        case 1:
          args += " --seed " + quote(f.pick(values));
          break;
        case 2:
          args += " --duration " + quote(f.pick(values));
          break;
        default:
          args += " --set " + quote(f.mutate(f.pick(keys) + "=" + f.pick(values)));
      }
    }
    const Outcome o = check(d, args, "flags case " + std::to_string(i));
    if (o.status == 2) {
      EXPECT_FALSE(fs::exists(d / "out")) << "case " << i << ": refused but wrote\n" << args;
    }
  }
}

// The number flags of batch, sweep and reproduce, with huge, negative, fractional and odd integers: refused (exit 2)
// with the text as typed and nothing written, or accepted only when the text is an integer in range, as given.
TEST(Fuzz, NumberFlags) {
  Fuzzer f(31);
  const std::vector<std::string> numbers{"99999999999999999999",
                                         "9223372036854775807",
                                         "9223372036854775808",
                                         "-9223372036854775808",
                                         "-5",
                                         "-1",
                                         "0",
                                         "1",
                                         "2",
                                         "1e3",
                                         "2.5",
                                         "0x10",
                                         "",
                                         " 3",
                                         "3 ",
                                         "+3",
                                         "1000001",
                                         std::string(500, '9'),
                                         "٣"};
  const std::vector<std::string> flags{"--runs", "--seed0", "--jobs"};
  const fs::path root = gso::testing_support::freshDir("gso_fuzz_", "numbers");
  for (int i = 0; i < 40; ++i) {
    const fs::path d = root / ("case" + std::to_string(i));
    fs::create_directories(d);
    std::map<std::string, std::string> given{{"--runs", "1"}, {"--seed0", "0"}, {"--jobs", "1"}};
    given[f.pick(flags)] = f.pick(numbers);
    if (f.below(2) == 0) given[f.pick(flags)] = f.pick(numbers);
    std::string args = "batch " + quote(kScenes + "sphere_sine.yaml") + " --set duration=0.1s --out out";
    for (const auto& [flag, value] : given) args += " " + flag + " " + quote(value);
    const Outcome o = check(d, args, "number case " + std::to_string(i));
    if (o.status == 2) {
      EXPECT_FALSE(fs::exists(d / "out")) << "case " << i << ": refused but wrote\n" << args;
      continue;
    }
    ASSERT_EQ(o.status, 0) << args << "\n" << o.output;
    const nlohmann::json record = nlohmann::json::parse(readFile(d / "out" / "batch.json"));
    EXPECT_EQ(std::to_string(record["runs"].get<long long>()), given["--runs"]) << "case " << i << ": " << args;
    EXPECT_EQ(std::to_string(record["seed0"].get<long long>()), given["--seed0"]) << "case " << i << ": " << args;
  }
}

// The figures on damaged traces (header only, one row, nan, mutations) and on --out paths that name a directory:
// refused with a message and nothing of the figure written, or drawn whole.
TEST(Fuzz, FigureInputs) {
  Fuzzer f(77);
  const fs::path root = gso::testing_support::freshDir("gso_fuzz_", "figures");
  const fs::path good = root / "good";
  const std::string exe = std::string(GSO_EXE);
  ASSERT_EQ(gso::testing_support::runCommand(exe + " run " + quote(kScenes + "barrel_homeokinetic.yaml") +
                                             " --duration 3s --out " +
                                             quote((good / "fig2_barrel" / "run-000").string()) + " 2>&1")
                .status,
            0);
  for (const char* group : {"fig3_speed", "fig4_spin", "unguided"}) {
    ASSERT_EQ(gso::testing_support::runCommand(exe + " batch " + quote(kScenes + "sphere_sine.yaml") +
                                               " --runs 2 --set duration=2s --out " + quote((good / group).string()) +
                                               " 2>&1")
                  .status,
              0);
  }
  const std::vector<std::string> traces{"fig2_barrel/run-000/trace.csv", "fig3_speed/run-000/trace.csv",
                                        "unguided/run-001/trace.csv"};
  const std::vector<std::string> outs{"fig", "figs/", "figs/.", "figs/.png", "figs/fig", "./"};
  for (int i = 0; i < 24; ++i) {
    const fs::path d = root / ("case" + std::to_string(i));
    fs::create_directories(d / "figs");
    fs::copy(good, d / "paper", fs::copy_options::recursive);
    const std::string trace = f.pick(traces);
    std::string text = readFile(d / "paper" / trace);
    switch (f.below(4)) {
      case 0:  // the header only
        text = text.substr(0, text.find('\n') + 1);
        break;
      case 1: {  // one row
        const size_t second = text.find('\n', text.find('\n') + 1);
        text = text.substr(0, second + 1);
        break;
      }
      case 2: {  // a nan somewhere in a row
        const size_t row = text.find('\n', text.find('\n') + 1 + f.below(text.size() / 2)) + 1;
        if (row > 0 && row < text.size()) text = text.substr(0, row) + "nan" + text.substr(text.find(',', row));
        break;
      }
      default:
        for (size_t k = f.below(2) + 1; k > 0; --k) text = f.mutate(text);
    }
    std::ofstream(d / "paper" / trace, std::ios::binary) << text;
    const std::string figure = f.pick(std::vector<std::string>{"fig2", "fig3", "fig4"});
    const std::string out = f.pick(outs);
    const std::string what = "figure case " + std::to_string(i) + " (" + figure + ", " + trace + ", --out " + out + ")";
    const Outcome o = check(d, "figure " + figure + " --in paper --out " + quote(out), what);
    if (o.status != 0) {
      for (const auto& e : fs::recursive_directory_iterator(d / "figs")) {
        ADD_FAILURE() << what << ": refused but wrote " << e.path();
      }
      for (const char* ext : {".png", ".svg", ".pdf", ".gp"}) {
        EXPECT_FALSE(fs::exists(d / ("fig" + std::string(ext)))) << what;
      }
    }
  }
}

TEST(Fuzz, SensorFiles) {
  Fuzzer f(99);
  std::string base = "t,x0,x1,x2,r\n";
  for (int i = 0; i < 20; ++i) base += std::to_string(i * 0.02) + ",0.1,-0.2,0.3,0\n";
  const fs::path root = gso::testing_support::freshDir("gso_fuzz_", "sensors");
  for (int i = 0; i < 70; ++i) {
    const fs::path d = root / ("case" + std::to_string(i));
    fs::create_directories(d);
    std::string text = base;
    for (size_t k = f.below(3) + 1; k > 0; --k) text = f.mutate(text);
    if (f.below(10) == 0) text = "x0," + std::string(5000, ',') + "\n";  // too wide
    std::ofstream(d / "sensors.csv", std::ios::binary) << text;
    const Outcome o =
        check(d, "replay sensors.csv --scene " + quote(kScenes + "sphere_homeokinetic.yaml") + " --out out",
              "sensor case " + std::to_string(i));
    if (o.status != 0) {
      EXPECT_FALSE(fs::exists(d / "out" / "meta.json")) << "case " << i;
    }
    if (o.status != 0) {
      EXPECT_FALSE(fs::exists(d / "out" / "trace.csv")) << "case " << i;
    }
  }
}

TEST(Fuzz, RunDirectories) {
  Fuzzer f(4242);
  const fs::path root = gso::testing_support::freshDir("gso_fuzz_", "rundirs");
  const fs::path good = root / "good";
  ASSERT_EQ(gso::testing_support::runCommand(std::string(GSO_EXE) + " batch " + quote(kScenes + "sphere_sine.yaml") +
                                             " --runs 2 --set duration=1s --out " + quote(good.string()) + " 2>&1")
                .status,
            0);
  const std::vector<std::string> files{"run-000/meta.json", "run-000/trace.csv", "batch.json", "summary.json"};
  const std::string video = " --set video.width=64 --set video.height=48 --set video.fps=5 --set video.msaa=0";
  for (int i = 0; i < 60; ++i) {
    const fs::path d = root / ("case" + std::to_string(i));
    fs::copy(good, d, fs::copy_options::recursive);
    const std::string file = f.pick(files);
    std::string text = readFile(d / file);
    for (size_t k = f.below(3) + 1; k > 0; --k) text = f.mutate(text);
    if (f.below(12) == 0) {
      fs::remove(d / file);
      fs::create_directory(d / file);  // a directory where a file belongs
    } else {
      std::ofstream(d / file, std::ios::binary) << text;
    }
    const std::string what = "run-directory case " + std::to_string(i) + " (" + file + ")";
    const Outcome r = check(d, "render run-000 --out v.mp4" + video, what + ": render", {0, 2, 4});
    if (r.status != 0) {
      EXPECT_FALSE(fs::exists(d / "v.mp4")) << what;
    }
    const Outcome m = check(d, "merge .", what + ": merge");
    (void)m;
    const Outcome b = check(d, "batch " + quote(kScenes + "sphere_sine.yaml") + " --runs 2 --set duration=1s --out .",
                            what + ": resume");
    if (b.status == 0) {
      EXPECT_EQ(readFile(d / "summary.csv"), readFile(good / "summary.csv")) << what;
    }
  }
}

// Every meta.json under dir vouches for the trace.csv beside it (its size and hash): no run directory ever holds
// one run's record beside another run's trace. What the failure names says which.
void expectEveryRecordVouchesForItsTrace(const fs::path& dir, const std::string& what) {
  std::error_code ec;
  for (fs::recursive_directory_iterator it(dir, ec), end; !ec && it != end; it.increment(ec)) {
    if (it->path().filename() != "meta.json") continue;
    const nlohmann::json meta = nlohmann::json::parse(readFile(it->path()), nullptr, false);
    ASSERT_FALSE(meta.is_discarded()) << what << ": " << it->path() << " is not JSON";
    if (!meta.contains("trace")) continue;  // a replay's
    const std::string trace = readFile(it->path().parent_path() / "trace.csv");
    EXPECT_EQ(meta["trace"]["bytes"].get<std::uint64_t>(), trace.size()) << what << ": " << it->path();
    EXPECT_EQ(meta["trace"]["fnv1a64"].get<std::string>(), fnv1a64(trace)) << what << ": " << it->path();
  }
}

// Two runs or campaigns started into one directory, the second a random moment after the first: each exits 0, 2
// or 3 with a message (a refusal names the other process), and whatever is left is whole: every meta.json vouches
// for its trace, and a batch or sweep that reported success has its summaries.
TEST(Fuzz, ConcurrentRunsAndCampaigns) {
  Fuzzer f(515);
  const std::string sine = quote(kScenes + "sphere_sine.yaml"), homeo = quote(kScenes + "sphere_homeokinetic.yaml");
  const std::vector<std::string> commands{
      // Long enough (about 0.2 to 0.4 s each at this machine's speed) for the second to start while the first runs.
      "run " + sine + " --duration 3m --out out",
      "run " + homeo + " --duration 3m --out out",
      "batch " + sine + " --runs 2 --jobs 2 --set duration=2m --out out",
      "batch " + homeo + " --runs 2 --jobs 2 --set duration=2m --out out",
      "sweep " + sine + " --grid robot.shell_mass=0.3,0.4 --runs 1 --set duration=2m --out out",
      "sweep " + sine + " --grid robot.shell_mass=0.3,0.5 --runs 1 --set duration=2m --out out",
      "run " + sine + " --duration 2m --out out/run-000",
      "merge out"};
  const fs::path root = gso::testing_support::freshDir("gso_fuzz_", "concurrent");
  for (int i = 0; i < 12; ++i) {
    const fs::path d = root / ("case" + std::to_string(i));
    fs::create_directories(d);
    const std::string a = f.pick(commands), b = f.pick(commands);
    const std::string delay = std::to_string(f.below(4) * 0.1);
    const std::string exe = std::string(GSO_EXE);
    const gso::testing_support::CommandResult r = gso::testing_support::runCommand(
        "cd " + quote(d.string()) + " && { timeout 60 " + exe + " " + a + " > a.log 2>&1; echo $? > a.rc; } & sleep " +
        delay + "; cd " + quote(d.string()) + " && { timeout 60 " + exe + " " + b +
        " > b.log 2>&1; echo $? > b.rc; }; wait");
    ASSERT_EQ(r.status, 0) << r.output;
    const std::string what =
        "concurrent case " + std::to_string(i) + " (" + a + " | after " + delay + " s | " + b + ")";
    for (const char* name : {"a", "b"}) {
      const int status = std::stoi(readFile(d / (std::string(name) + ".rc")));
      const std::string log = readFile(d / (std::string(name) + ".log"));
      EXPECT_TRUE(status == 0 || status == 2 || status == 3) << what << ": " << name << " exit " << status << "\n"
                                                             << log;
      EXPECT_THAT(log, ::testing::Not(::testing::HasSubstr("internal error"))) << what;
      if (status != 0) {
        EXPECT_FALSE(log.empty()) << what << ": " << name << " failed without a message";
      }
      const std::string& cmd = name[0] == 'a' ? a : b;
      if (status == 0 && cmd.rfind("batch", 0) == 0) {
        EXPECT_TRUE(fs::exists(d / "out" / "summary.json")) << what;
      }
      if (status == 0 && cmd.rfind("sweep", 0) == 0) {
        EXPECT_TRUE(fs::exists(d / "out" / "cells.csv")) << what;
      }
    }
    expectEveryRecordVouchesForItsTrace(d / "out", what);
  }
}

// A run's trace that is not the one its meta.json records (cut short, a row dropped or doubled, a digit changed,
// another run's, a row appended) is never filmed, merged or kept: render refuses it (exit 2), merge names the run
// missing (exit 3), and a resume runs it again to the same bytes as the batch that ran through.
TEST(Fuzz, RecordsAgainstDamagedTraces) {
  Fuzzer f(616);
  const fs::path root = gso::testing_support::freshDir("gso_fuzz_", "records");
  const fs::path good = root / "good";
  const std::string batch = "batch " + quote(kScenes + "sphere_sine.yaml") + " --runs 2 --set duration=1s --out ";
  ASSERT_EQ(
      gso::testing_support::runCommand(std::string(GSO_EXE) + " " + batch + quote(good.string()) + " 2>&1").status, 0);
  ASSERT_EQ(
      gso::testing_support::runCommand(std::string(GSO_EXE) + " run " + quote(kScenes + "sphere_homeokinetic.yaml") +
                                       " --duration 1s --out " + quote((root / "other").string()) + " 2>&1")
          .status,
      0);
  const std::string trace = readFile(good / "run-000" / "trace.csv");
  const std::vector<std::string> others{readFile(good / "run-001" / "trace.csv"),
                                        readFile(root / "other" / "trace.csv")};
  auto rowStart = [&](const std::string& t, size_t k) {  // the start of data row k (from 0)
    size_t p = t.find('\n') + 1;
    for (; k > 0 && p < t.size(); --k) p = t.find('\n', p) + 1;
    return p;
  };
  const size_t rows = static_cast<size_t>(std::count(trace.begin(), trace.end(), '\n')) - 1;
  const std::string video = " --set video.width=64 --set video.height=48 --set video.fps=5 --set video.msaa=0";
  for (int i = 0; i < 24; ++i) {
    const fs::path d = root / ("case" + std::to_string(i));
    fs::copy(good, d, fs::copy_options::recursive);
    std::string text = trace;
    const size_t k = f.below(rows);
    switch (f.below(6)) {
      case 0:  // cut short
        text = text.substr(0, f.below(text.size()));
        break;
      case 1:  // a row dropped
        text = text.substr(0, rowStart(text, k)) + text.substr(rowStart(text, k + 1));
        break;
      case 2:  // a row doubled
        text.insert(rowStart(text, k), text.substr(rowStart(text, k), rowStart(text, k + 1) - rowStart(text, k)));
        break;
      case 3: {  // a digit changed
        size_t p = rowStart(text, k);
        while (p < text.size() && !std::isdigit(static_cast<unsigned char>(text[p]))) ++p;
        if (p < text.size()) text[p] = text[p] == '9' ? '0' : static_cast<char>(text[p] + 1);
        break;
      }
      case 4:  // another run's
        text = f.pick(others);
        break;
      default:  // a row appended
        text += text.substr(rowStart(text, rows - 1));
    }
    if (text == trace) continue;
    std::ofstream(d / "run-000" / "trace.csv", std::ios::binary) << text;
    const std::string what = "record case " + std::to_string(i);
    const Outcome r = check(d, "render run-000 --out v.mp4" + video, what + ": render", {2});
    EXPECT_THAT(r.output, ::testing::HasSubstr("holds no complete run: its trace.csv has another")) << what;
    EXPECT_FALSE(fs::exists(d / "v.mp4")) << what;
    const Outcome m = check(d, "merge .", what + ": merge", {3});
    EXPECT_THAT(m.output, ::testing::HasSubstr("run-000 (seed 0): its trace.csv has another")) << what;
    const Outcome b = check(d, batch + ".", what + ": resume", {0});
    EXPECT_EQ(readFile(d / "summary.csv"), readFile(good / "summary.csv")) << what;
    EXPECT_TRUE(readFile(d / "run-000" / "trace.csv") == trace) << what;
  }
}

// gso render with --out paths of every kind (other extensions, directories, a parent that is a file or absent, the
// run's own files, control characters): exit 0 with the MP4 in place, or refused (2) or failed (4) with no file at
// the target, no *.tmp left anywhere, and the run untouched.
TEST(Fuzz, RenderTargets) {
  Fuzzer f(717);
  const fs::path root = gso::testing_support::freshDir("gso_fuzz_", "render_targets");
  const fs::path good = root / "good";
  ASSERT_EQ(gso::testing_support::runCommand(std::string(GSO_EXE) + " run " + quote(kScenes + "sphere_sine.yaml") +
                                             " --duration 1s --out " + quote((good / "run").string()) + " 2>&1")
                .status,
            0);
  const std::vector<std::string> dirs{"", "./", "sub/", "missing/", "file/", "run/", "v.mp4/", "sub/../"};
  const std::vector<std::string> names{"v",    "v.mp4.tmp", "trace.csv", "meta.json", "v.MP4", ".mp4",
                                       "a\nb", "v.txt",     "v.png",     "v.csv",     "-v",    "v.mp4 ",
                                       "\xff", "v",         "é",         "v.partial"};
  const std::vector<std::string> extensions{".mp4", ".mp4", ".mp4", "", ".txt", "/"};
  const std::string video = " --set video.width=64 --set video.height=48 --set video.fps=5 --set video.msaa=0";
  for (int i = 0; i < 30; ++i) {
    const fs::path d = root / ("case" + std::to_string(i));
    fs::copy(good, d, fs::copy_options::recursive);
    fs::create_directories(d / "sub");
    fs::create_directories(d / "v.mp4");
    std::ofstream(d / "file") << "a file\n";
    const std::string out = f.pick(dirs) + f.pick(names) + f.pick(extensions);
    const std::set<std::string> before = listing(d);
    const std::string what = "render-target case " + std::to_string(i) + " (--out " + quoteForMessage(out) + ")";
    const Outcome o = check(d, "render run --out " + quote(out) + video, what, {0, 2, 4});
    const fs::path target = d / out;
    if (o.status == 0) {
      EXPECT_TRUE(fs::is_regular_file(target)) << what;
      EXPECT_EQ(target.extension(), ".mp4") << what;
    }
    for (const std::string& p : listing(d)) {
      EXPECT_FALSE(p.size() > 4 && p.substr(p.size() - 4) == ".tmp" && !before.count(p)) << what << ": left " << p;
      if (o.status != 0) {
        EXPECT_TRUE(before.count(p)) << what << ": refused but wrote " << p;
      }
    }
    EXPECT_TRUE(readFile(d / "run" / "trace.csv") == readFile(good / "run" / "trace.csv")) << what;
    EXPECT_TRUE(readFile(d / "run" / "meta.json") == readFile(good / "run" / "meta.json")) << what;
  }
}

// A killed run's checkpoint damaged (cut, bytes changed or added, swapped for garbage or for another run's): the
// batch that finds it either continues from it or, refusing it by name, runs the run again from the start; either
// way to the bytes of the batch never killed, never a crash or a different trace.
TEST(Fuzz, DamagedCheckpoints) {
  Fuzzer f(818);
  const fs::path root = gso::testing_support::freshDir("gso_fuzz_", "checkpoints");
  const std::string batch = std::string(GSO_EXE) + " batch fig3_speed --runs 1 --jobs 1 --set duration=8m " +
                            "--set output.checkpoint_every=60s --out ";
  ASSERT_EQ(gso::testing_support::runCommand(batch + quote((root / "whole").string()) + " 2>&1").status, 0);
  const fs::path killed = root / "killed";
  const fs::path run = killed / "run-000";
  const gso::testing_support::CommandResult k = gso::testing_support::runCommand(
      batch + quote(killed.string()) + " > /dev/null 2>&1 & p=$!; while [ ! -e " +
      quote((run / "checkpoint.bin").string()) + " ]; do sleep 0.01; done; kill -KILL $p; wait $p");
  ASSERT_EQ(k.status, 137) << k.output;
  ASSERT_EQ(gso::testing_support::runCommand(batch + quote((root / "other").string()) +
                                             " --seed0 1 > /dev/null 2>&1 & p=$!; while [ ! -e " +
                                             quote((root / "other" / "run-000" / "checkpoint.bin").string()) +
                                             " ]; do sleep 0.01; done; kill -KILL $p; wait $p")
                .status,
            137);
  const std::string good = readFile(run / "checkpoint.bin");
  const std::string other = readFile(root / "other" / "run-000" / "checkpoint.bin");
  const std::string trace = readFile(root / "whole" / "run-000" / "trace.csv");
  for (int i = 0; i < 16; ++i) {
    const fs::path d = root / ("case" + std::to_string(i));
    fs::copy(killed, d, fs::copy_options::recursive);
    std::string text = good;
    switch (f.below(4)) {
      case 0:
        text = other;
        break;
      case 1: {  // a few bytes changed
        for (size_t n = f.below(4) + 1; n > 0; --n) text[f.below(text.size())] ^= static_cast<char>(1 + f.below(255));
        break;
      }
      default:
        for (size_t n = f.below(2) + 1; n > 0; --n) text = f.mutate(text);
    }
    std::ofstream(d / "run-000" / "checkpoint.bin", std::ios::binary) << text;
    const std::string what = "checkpoint case " + std::to_string(i);
    const Outcome o = check(d,
                            "batch fig3_speed --runs 1 --jobs 1 --set duration=8m --set output.checkpoint_every=60s "
                            "--out .",
                            what, {0});
    EXPECT_TRUE(readFile(d / "run-000" / "trace.csv") == trace) << what << "\n" << o.output;
    EXPECT_EQ(readFile(d / "summary.csv"), readFile(root / "whole" / "summary.csv")) << what;
    EXPECT_FALSE(fs::exists(d / "run-000" / "checkpoint.bin")) << what;
  }
}

}  // namespace
