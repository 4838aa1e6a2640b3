#include "scene/param_table.h"

#include <sys/stat.h>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <functional>
#include <stdexcept>
#include <string>
#include <vector>

#include "support/test_files.h"

namespace gso {
namespace {

using ::testing::HasSubstr;
using ::testing::Not;

// The struct holds the defaults; registration reads them from it.
struct Config {
  double dt = 0.01;
  double gravity = 9.81;
  long long seed = 1;
  bool gui = false;
  std::string type = "sphere";
  std::string name = "run";
  std::vector<double> amplitude{0.5};
  double duration = 60;
};

void registerAll(ParamTable& t, Config& c) {
  t.addReal("physics.dt", &c.dt, 1e-5, 0.1, "s", "Integration time step");
  t.addReal("physics.gravity", &c.gravity, 0, 100, "m/s^2", "Gravitational acceleration");
  t.addInt("run.seed", &c.seed, 0, 1000000, "", "Random seed");
  t.addBool("run.gui", &c.gui, "Open a viewer window");
  t.addChoice("robot.type", &c.type, {"sphere", "barrel"}, "Robot model");
  t.addString("run.name", &c.name, "Free-text label");
  t.addRealList("controller.amplitude", &c.amplitude, 0, 1, 1, 3, "rad", "Oscillator amplitudes");
  t.addDuration("run.duration", &c.duration, 0, 86400, "Simulated time");
}

// Runs `f` and returns the ParamError message, so each test can check the exact text users will see.
const auto errorOf = testing_support::errorOf<ParamError>;

std::string writeTemp(const std::string& name, const std::string& text) {
  const std::string path = ::testing::TempDir() + name;
  std::ofstream(path) << text;
  return path;
}

class ParamTableTest : public ::testing::Test {
 protected:
  void SetUp() override { registerAll(t, c); }

  std::string yamlError(const std::string& text) {
    return errorOf([&] { t.loadYamlString(text, "scenes/x.yaml"); });
  }
  std::string setError(const std::string& assignment) {
    return errorOf([&] { t.applyOverride(assignment); });
  }

  Config c;
  ParamTable t;
};

// ---- registration
// ------------------------------------------------------------------------------------------

TEST_F(ParamTableTest, DefaultsWrittenAtRegistration) {
  EXPECT_EQ(c.dt, 0.01);
  EXPECT_EQ(c.gravity, 9.81);
  EXPECT_EQ(c.seed, 1);
  EXPECT_FALSE(c.gui);
  EXPECT_EQ(c.type, "sphere");
  EXPECT_EQ(c.name, "run");
  EXPECT_EQ(c.amplitude, std::vector<double>({0.5}));
  EXPECT_EQ(c.duration, 60);
  EXPECT_TRUE(t.has("physics.dt"));
  EXPECT_FALSE(t.has("physics"));
  EXPECT_FALSE(t.has("physics.dtt"));
  EXPECT_EQ(t.keys().front(), "physics.dt");
  EXPECT_EQ(t.keys().size(), 8u);
}

TEST_F(ParamTableTest, RegistrationMistakesAreLogicErrors) {
  double x = 0;
  EXPECT_THROW(t.addReal("physics.dt", &x, 0, 1, "s", "again"), std::logic_error);
  EXPECT_THROW(t.addReal("physics", &x, 0, 1, "", "section used as key"), std::logic_error);
  EXPECT_THROW(t.addReal("physics.dt.sub", &x, 0, 1, "", "key used as section"), std::logic_error);
  double five = 5;
  EXPECT_THROW(t.addReal("other.x", &five, 0, 1, "", "default out of range"), std::logic_error);
  EXPECT_THROW(t.addReal("other.y", nullptr, 0, 1, "", "null target"), std::logic_error);
  EXPECT_THROW(t.addReal("other..z", &x, 0, 1, "", "empty component"), std::logic_error);
  std::string s = "cube";
  EXPECT_THROW(t.addChoice("other.c", &s, {"sphere"}, "default not a choice"), std::logic_error);
  enum class Shape { Ball, Cube, Cone };
  Shape unnamed = Shape::Cone;
  EXPECT_THROW(t.addChoice("other.e", &unnamed, {{"ball", Shape::Ball}, {"cube", Shape::Cube}}, "default unnamed"),
               std::logic_error);
  EXPECT_EQ(x, 0) << "a refused registration must not write to its target";
}

TEST_F(ParamTableTest, ResetToDefaults) {
  t.loadYamlString("physics: {dt: 0.02}\nrun: {name: other, gui: true}\n", "s.yaml");
  t.resetToDefaults();
  EXPECT_EQ(c.dt, 0.01);
  EXPECT_EQ(c.name, "run");
  EXPECT_FALSE(c.gui);
}

// ---- YAML loading
// ------------------------------------------------------------------------------------------

TEST_F(ParamTableTest, NestedYamlLoading) {
  t.loadYamlString(R"(
physics:
  dt: 0.005
  gravity: 1      # a YAML integer for a real parameter is fine
robot:
  type: barrel
run:
  seed: 42
  gui: true
  name: "trial A"
  duration: 2h
controller:
  amplitude: [0.1, 0.2, 0.3]
)",
                   "scenes/ok.yaml");
  EXPECT_EQ(c.dt, 0.005);
  EXPECT_EQ(c.gravity, 1.0);
  EXPECT_EQ(c.type, "barrel");
  EXPECT_EQ(c.seed, 42);
  EXPECT_TRUE(c.gui);
  EXPECT_EQ(c.name, "trial A");
  EXPECT_EQ(c.duration, 7200);
  EXPECT_EQ(c.amplitude, std::vector<double>({0.1, 0.2, 0.3}));
}

TEST_F(ParamTableTest, DottedKeysAndEmptySectionsAreAccepted) {
  t.loadYamlString("physics.dt: 0.002\nrobot:\n", "s.yaml");
  EXPECT_EQ(c.dt, 0.002);
  EXPECT_EQ(c.type, "sphere");
}

// A ',' where a document should begin made yaml-cpp 0.7's LoadAll loop for ever, allocating (jbeder/yaml-cpp#1040): a
// scene file "," and --set physics.dt=, hung gso until it was killed (found by the fuzz test at GSO_FUZZ_SALT=1).
// Now a syntax error; a string key still takes the text as it is.
TEST_F(ParamTableTest, AStrayCommaIsASyntaxErrorNotAnEndlessLoop) {
  EXPECT_THAT(yamlError(","),
              HasSubstr("scenes/x.yaml:1: YAML syntax error: a ',' or another token that begins no node"));
  EXPECT_THAT(yamlError("\n\n,\n"), HasSubstr("scenes/x.yaml:3: YAML syntax error"));
  EXPECT_THAT(setError("physics.dt=,"), HasSubstr("cannot parse value ','"));
  EXPECT_THAT(setError("physics.dt=,0.1"), HasSubstr("cannot parse value ',0.1'"));
  t.applyOverride("run.name=,");
  EXPECT_EQ(c.name, ",");
  t.loadYamlString("run:\n  name: a\n", "scenes/x.yaml");
  EXPECT_EQ(c.name, "a") << "a document after it still loads";
}

TEST_F(ParamTableTest, EmptyDocumentChangesNothing) {
  t.loadYamlString("", "empty.yaml");
  t.loadYamlString("# only a comment\n", "comment.yaml");
  EXPECT_EQ(c.dt, 0.01);
}

TEST_F(ParamTableTest, LoadYamlFile) {
  const std::string path = writeTemp("param_table_ok.yaml", "physics:\n  dt: 0.02\n");
  t.loadYamlFile(path);
  EXPECT_EQ(c.dt, 0.02);
}

TEST_F(ParamTableTest, FileErrorsNameTheFileAndLine) {
  const std::string path = writeTemp("param_table_bad.yaml", "physics:\n  dt: 0.02\n  dtt: 3\n");
  EXPECT_EQ(errorOf([&] { t.loadYamlFile(path); }),
            path + ":3: unknown key 'physics.dtt' (did you mean 'physics.dt'?)");
}

TEST_F(ParamTableTest, MissingFile) {
  EXPECT_EQ(errorOf([&] { t.loadYamlFile("nope.yaml"); }),
            "cannot read scene file 'nope.yaml': No such file or directory");
}

TEST_F(ParamTableTest, DirectoryIsNotAReadableFile) {
  const std::string dir = ::testing::TempDir();
  EXPECT_EQ(errorOf([&] { t.loadYamlFile(dir); }), "scene file '" + dir + "' is not a regular file (a directory)");
}

// A FIFO would block forever, a NUL-led file read as empty (yaml-cpp takes it for UTF-16), a huge file take
// minutes in the parser: each is refused with what it is.
TEST_F(ParamTableTest, OnlyAPlainTextFileOfASaneSizeIsAScene) {
  const std::string dir = ::testing::TempDir() + "gso_scene_kinds/";
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  ASSERT_EQ(::mkfifo((dir + "fifo.yaml").c_str(), 0644), 0);
  EXPECT_EQ(errorOf([&] { t.loadYamlFile(dir + "fifo.yaml"); }),
            "scene file '" + dir + "fifo.yaml' is not a regular file (a FIFO)");
  std::ofstream(dir + "nul.yaml") << std::string("\0a: 1\n", 6);
  EXPECT_EQ(errorOf([&] { t.loadYamlFile(dir + "nul.yaml"); }),
            dir + "nul.yaml: byte 1 is a NUL: not a YAML text file");
  std::ofstream(dir + "big.yaml") << "# " << std::string(2 << 20, 'x') << "\n";
  EXPECT_THAT(errorOf([&] { t.loadYamlFile(dir + "big.yaml"); }),
              ::testing::HasSubstr("big.yaml' is 2097155 bytes; scene files are at most 1048576 bytes"));
  EXPECT_EQ(errorOf([&] { t.loadYamlFile(""); }), "the scene file's path is empty");
}

// ---- YAML errors
// -------------------------------------------------------------------------------------------

TEST_F(ParamTableTest, UnknownKeySuggestsCloseKey) {
  EXPECT_EQ(yamlError("robot:\n  type: sphere\nphysics:\n  dtt: 0.01\n"),
            "scenes/x.yaml:4: unknown key 'physics.dtt' (did you mean 'physics.dt'?)");
}

TEST_F(ParamTableTest, UnknownKeySuggestsSameLastComponent) {
  EXPECT_EQ(yamlError("gravity: 3\n"), "scenes/x.yaml:1: unknown key 'gravity' (did you mean 'physics.gravity'?)");
}

TEST_F(ParamTableTest, UnknownSectionSuggestsSection) {
  EXPECT_EQ(yamlError("phyics:\n  dt: 0.01\n"), "scenes/x.yaml:1: unknown key 'phyics' (did you mean 'physics'?)");
}

TEST_F(ParamTableTest, UnknownKeyWithoutSuggestion) {
  const std::string msg = yamlError("\nwibble:\n  wobble: 1\n");
  EXPECT_EQ(msg, "scenes/x.yaml:2: unknown key 'wibble'");
  EXPECT_THAT(msg, Not(HasSubstr("did you mean")));
}

TEST_F(ParamTableTest, WrongTypeReal) {
  EXPECT_EQ(yamlError("physics:\n  dt: fast\n"),
            "scenes/x.yaml:2: key 'physics.dt' expects a real number [s], got 'fast'");
}

TEST_F(ParamTableTest, BoolAcceptsOnlyTrueFalse) {
  EXPECT_EQ(yamlError("run: {gui: yes}"), "scenes/x.yaml:1: key 'run.gui' expects true or false, got 'yes'");
  EXPECT_EQ(yamlError("run: {gui: 1}"), "scenes/x.yaml:1: key 'run.gui' expects true or false, got '1'");
}

TEST_F(ParamTableTest, IntRejectsFraction) {
  EXPECT_EQ(yamlError("run:\n  seed: 1.5\n"), "scenes/x.yaml:2: key 'run.seed' expects an integer, got '1.5'");
}

TEST_F(ParamTableTest, IntOutOfRangeAndOverflow) {
  EXPECT_EQ(yamlError("run: {seed: -3}"), "scenes/x.yaml:1: key 'run.seed' = -3 is out of range [0, 1000000]");
  EXPECT_EQ(yamlError("run: {seed: 99999999999999999999}"),
            "scenes/x.yaml:1: key 'run.seed' = '99999999999999999999' is out of range [0, 1000000]");
}

TEST_F(ParamTableTest, ListRejectsScalarAndScalarRejectsList) {
  EXPECT_EQ(yamlError("controller:\n  amplitude: 0.5\n"),
            "scenes/x.yaml:2: key 'controller.amplitude' expects a list of real numbers [rad], got '0.5'");
  EXPECT_EQ(yamlError("physics:\n  dt: [0.1]\n"),
            "scenes/x.yaml:2: key 'physics.dt' expects a real number [s], got a list");
}

TEST_F(ParamTableTest, MapWhereScalarExpected) {
  EXPECT_EQ(yamlError("physics:\n  dt:\n    value: 0.1\n"),
            "scenes/x.yaml:3: key 'physics.dt' expects a real number [s], got a map");
  EXPECT_EQ(yamlError("physics:\n  dt:\n"),
            "scenes/x.yaml:2: key 'physics.dt' expects a real number [s], got an empty value");
}

TEST_F(ParamTableTest, ScalarWhereSectionExpected) {
  EXPECT_EQ(yamlError("physics: 5\n"),
            "scenes/x.yaml:1: key 'physics' is a section and expects a map of keys, got '5'");
  EXPECT_EQ(yamlError("- a\n- b\n"), "scenes/x.yaml:1: a scene must be a map of keys, got a list");
}

TEST_F(ParamTableTest, OutOfRangeReal) {
  EXPECT_EQ(yamlError("physics:\n  dt: 5\n"), "scenes/x.yaml:2: key 'physics.dt' = 5 is out of range [1e-05, 0.1] s");
}

TEST_F(ParamTableTest, NanAndInfinityRejected) {
  EXPECT_EQ(yamlError("physics: {dt: .nan}"),
            "scenes/x.yaml:1: key 'physics.dt' expects a finite real number [s], got '.nan'");
  EXPECT_THAT(yamlError("physics: {gravity: .inf}"), HasSubstr("expects a finite real number [m/s^2], got '.inf'"));
  EXPECT_THAT(yamlError("physics: {gravity: -.inf}"), HasSubstr("got '-.inf'"));
  EXPECT_THAT(yamlError("physics: {gravity: 1e999}"), HasSubstr("expects a finite real number"));
  EXPECT_EQ(setError("physics.gravity=nan"),
            "--set: key 'physics.gravity' expects a finite real number [m/s^2], got 'nan'");
  EXPECT_THAT(yamlError("controller: {amplitude: [0.1, .nan]}"), HasSubstr("entry 2 expects a finite real number"));
}

TEST_F(ParamTableTest, BadChoice) {
  EXPECT_EQ(yamlError("robot:\n  type: cube\n"),
            "scenes/x.yaml:2: key 'robot.type' = 'cube' is not one of: sphere, barrel");
}

TEST_F(ParamTableTest, ListLength) {
  EXPECT_EQ(yamlError("controller:\n  amplitude: [0.1, 0.2, 0.3, 0.4]\n"),
            "scenes/x.yaml:2: key 'controller.amplitude' has 4 entries, expects 1 to 3");
  EXPECT_EQ(yamlError("controller:\n  amplitude: []\n"),
            "scenes/x.yaml:2: key 'controller.amplitude' has 0 entries, expects 1 to 3");
}

TEST_F(ParamTableTest, ListEntryErrorsNameTheEntryAndLine) {
  EXPECT_EQ(yamlError("controller:\n  amplitude:\n    - 0.1\n    - 7\n"),
            "scenes/x.yaml:4: key 'controller.amplitude' entry 2 = 7 is out of range [0, 1] rad");
  EXPECT_EQ(yamlError("controller:\n  amplitude: [0.1, big]\n"),
            "scenes/x.yaml:2: key 'controller.amplitude' entry 2 expects a real number [rad], got 'big'");
}

TEST_F(ParamTableTest, YamlSyntaxError) {
  const std::string msg = yamlError("physics:\n  dt: [0.1, 0.2\nrobot: {type: sphere}\n");
  EXPECT_THAT(msg, HasSubstr("scenes/x.yaml:3: YAML syntax error: "));
  EXPECT_THAT(msg, HasSubstr("end of sequence flow not found"));
}

TEST_F(ParamTableTest, MultipleDocumentsRejected) {
  EXPECT_EQ(yamlError("physics: {dt: 0.02}\n---\nphysics: {dt: 0.03}\n"),
            "scenes/x.yaml:3: contains 2 YAML documents, expects one");
}

TEST_F(ParamTableTest, DuplicateKeyInOneMap) {
  EXPECT_EQ(yamlError("physics:\n  dt: 0.01\n  dt: 0.02\n"),
            "scenes/x.yaml:3: duplicate key 'physics.dt' (first given on line 2)");
  EXPECT_EQ(yamlError("physics: {dt: 0.01}\nrobot: {type: barrel}\nphysics: {gravity: 1}\n"),
            "scenes/x.yaml:3: duplicate key 'physics' (first given on line 1)");
}

TEST_F(ParamTableTest, DuplicateKeyViaDottedAndNestedForms) {
  EXPECT_EQ(yamlError("physics:\n  dt: 0.01\nphysics.dt: 0.02\n"),
            "scenes/x.yaml:3: duplicate key 'physics.dt' (first given on line 2)");
}

TEST_F(ParamTableTest, FailedLoadLeavesTargetsUnchanged) {
  t.loadYamlString("physics: {dt: 0.02}\n", "first.yaml");
  EXPECT_THAT(yamlError("physics: {dt: 0.05}\nrobot: {type: barrel}\nrun: {seed: x}\n"), HasSubstr("run.seed"));
  EXPECT_EQ(c.dt, 0.02);
  EXPECT_EQ(c.type, "sphere");
}

// ---- --set and dedicated flags
// -----------------------------------------------------------------------------

TEST_F(ParamTableTest, SetEachType) {
  t.applyOverride("physics.dt=0.005");
  t.applyOverride("run.seed=7");
  t.applyOverride("run.gui=true");
  t.applyOverride("robot.type=barrel");
  t.applyOverride("run.name=hello world");
  t.applyOverride("controller.amplitude=[0.1, 0.2]");
  t.applyOverride("run.duration=90s");
  t.applyOverride(" physics.gravity = 3 ");
  EXPECT_EQ(c.dt, 0.005);
  EXPECT_EQ(c.seed, 7);
  EXPECT_TRUE(c.gui);
  EXPECT_EQ(c.type, "barrel");
  EXPECT_EQ(c.name, "hello world");
  EXPECT_EQ(c.amplitude, std::vector<double>({0.1, 0.2}));
  EXPECT_EQ(c.duration, 90);
  EXPECT_EQ(c.gravity, 3);
}

TEST_F(ParamTableTest, SetStringFallsBackToVerbatimText) {
  t.applyOverride("run.name=a: b");
  EXPECT_EQ(c.name, "a: b");
  t.applyOverride("run.name=#1");
  EXPECT_EQ(c.name, "#1");
  t.applyOverride("run.name='quoted'");
  EXPECT_EQ(c.name, "quoted");
  t.applyOverride("run.name=x=y");
  EXPECT_EQ(c.name, "x=y");
}

TEST_F(ParamTableTest, SetSection) {
  t.applyOverride("physics={dt: 0.02, gravity: 2}");
  EXPECT_EQ(c.dt, 0.02);
  EXPECT_EQ(c.gravity, 2);
}

TEST_F(ParamTableTest, SetErrors) {
  EXPECT_EQ(setError("physics.dt"), "--set: expected key=value, got 'physics.dt'");
  EXPECT_EQ(setError("=5"), "--set: missing key before '=' in '=5'");
  EXPECT_EQ(setError("physics.dtt=0.01"), "--set: unknown key 'physics.dtt' (did you mean 'physics.dt'?)");
  EXPECT_EQ(setError("physics.dt=fast"), "--set: key 'physics.dt' expects a real number [s], got 'fast'");
  EXPECT_EQ(setError("physics.dt=5"), "--set: key 'physics.dt' = 5 is out of range [1e-05, 0.1] s");
  EXPECT_EQ(setError("physics.dt="), "--set: key 'physics.dt' expects a real number [s], got an empty value");
  EXPECT_EQ(setError("run.gui=on"), "--set: key 'run.gui' expects true or false, got 'on'");
  EXPECT_EQ(setError("run.seed=2.5"), "--set: key 'run.seed' expects an integer, got '2.5'");
  EXPECT_EQ(setError("robot.type=cube"), "--set: key 'robot.type' = 'cube' is not one of: sphere, barrel");
  EXPECT_EQ(setError("controller.amplitude=0.3"),
            "--set: key 'controller.amplitude' expects a list of real numbers [rad], got '0.3'");
  EXPECT_EQ(setError("controller.amplitude=[0.1, 0.1, 0.1, 0.1]"),
            "--set: key 'controller.amplitude' has 4 entries, expects 1 to 3");
  EXPECT_THAT(setError("controller.amplitude=[0.1, 0.2"),
              HasSubstr("--set: key 'controller.amplitude': cannot parse value '[0.1, 0.2': "));
  EXPECT_EQ(setError("run.duration=5x"),
            "--set: key 'run.duration' expects a duration (seconds, or a number with unit ms, s, m or min, h), "
            "got '5x'");
}

TEST_F(ParamTableTest, ApplyValueUsesSourceName) {
  t.applyValue("run.seed", "123", "--seed");
  EXPECT_EQ(c.seed, 123);
  EXPECT_EQ(errorOf([&] { t.applyValue("run.seed", "-1", "--seed"); }),
            "--seed: key 'run.seed' = -1 is out of range [0, 1000000]");
  EXPECT_EQ(errorOf([&] { t.applyValue("run.duration", "2d", "--duration"); }),
            "--duration: key 'run.duration' expects a duration (seconds, or a number with unit ms, s, m or "
            "min, h), "
            "got '2d'");
}

TEST_F(ParamTableTest, ATypedValuesTextReadsBackAsThatValue) {
  // Strings as they are, free text included: commas, colons, '#', a leading '[' or quote, YAML's words for null.
  for (const std::string name :
       {"run", "a,b", "a, b: #c [d", "#1", "[x", "\"q\"", "'q'", "null", "~", "-", "", " pad ", "x\ny", "é"}) {
    const std::string text = t.valueText("run.name", name, "--set");
    t.applyOverride("run.name=" + text);
    EXPECT_EQ(c.name, name) << text;
  }
  EXPECT_EQ(t.valueText("run.name", "a,b", "--set"), "a,b");  // as the command line writes it
  EXPECT_EQ(t.valueText("run.name", "a: b", "--set"), "\"a: b\"");
  // A string in a list is one entry, whatever it holds.
  EXPECT_EQ(setError("controller.amplitude=" +
                     t.valueText("controller.amplitude", nlohmann::json::array({"0.1, 0.2", 0.3}), "--set")),
            "--set: key 'controller.amplitude' entry 1 expects a real number [rad], got '0.1, 0.2'");
  // Doubles read back as the same double, booleans as booleans; an integer reaches the range check whole.
  const std::vector<double> list{1.0 / 3, 0.1 + 0.2, 5e-324};
  t.applyValue("controller.amplitude", t.valueText("controller.amplitude", list, "--set"), "--set");
  EXPECT_EQ(c.amplitude, list);
  t.applyValue("physics.dt", t.valueText("physics.dt", 0.1 / 7, "--set"), "--set");
  EXPECT_EQ(c.dt, 0.1 / 7);
  t.applyValue("run.gui", t.valueText("run.gui", true, "--set"), "--set");
  EXPECT_TRUE(c.gui);
  EXPECT_EQ(
      errorOf([&] { t.applyValue("run.seed", t.valueText("run.seed", 18446744073709551615ULL, "--seed"), "--seed"); }),
      "--seed: key 'run.seed' = '18446744073709551615' is out of range [0, 1000000]");
  // A list for a string key is refused as the scene reader refuses it (applyValue would take its text as the string).
  EXPECT_EQ(errorOf([&] { t.valueText("run.name", nlohmann::json::array({"a"}), "--set"); }),
            "--set: key 'run.name' expects a string, got a list");
  EXPECT_THAT(yamlError("run: {name: [a]}"), HasSubstr("key 'run.name' expects a string, got a list"));
  // What has no text is the caller's to refuse first.
  for (const nlohmann::json& v : {nlohmann::json(nullptr), nlohmann::json::object(), nlohmann::json(std::nan("")),
                                  nlohmann::json::array({nlohmann::json::array()})}) {
    EXPECT_THROW(t.valueText("physics.dt", v, "--set"), std::invalid_argument) << v.dump();
  }
}

TEST_F(ParamTableTest, DurationParsing) {
  const std::vector<std::pair<std::string, double>> cases = {
      {"90s", 90},     {"60m", 3600}, {"1h", 3600}, {"250ms", 0.25}, {"1.5m", 90},
      {"60min", 3600}, {"42", 42},    {"2.5", 2.5}, {"2 h", 7200},   {"1e3s", 1000},
  };
  for (const auto& [text, seconds] : cases) {
    t.applyValue("run.duration", text, "--duration");
    EXPECT_DOUBLE_EQ(c.duration, seconds) << text;
  }
  t.loadYamlString("run: {duration: 30}", "s.yaml");
  EXPECT_EQ(c.duration, 30);
}

TEST_F(ParamTableTest, DurationErrors) {
  EXPECT_EQ(setError("run.duration=5x"),
            "--set: key 'run.duration' expects a duration (seconds, or a number with unit ms, s, m or min, h), "
            "got '5x'");
  EXPECT_THAT(setError("run.duration=s"), HasSubstr("expects a duration"));
  EXPECT_THAT(setError("run.duration=[1]"), HasSubstr("expects a duration"));
  EXPECT_EQ(setError("run.duration=2000h"),
            "--set: key 'run.duration' = '2000h' (7200000 s) is out of range [0, 86400] s");
  EXPECT_EQ(setError("run.duration=-5"), "--set: key 'run.duration' = -5 is out of range [0, 86400] s");
  EXPECT_EQ(yamlError("run:\n  duration: 10q\n"),
            "scenes/x.yaml:2: key 'run.duration' expects a duration (seconds, or a number with unit ms, s, m "
            "or min, "
            "h), got '10q'");
}

// ---- output
// ------------------------------------------------------------------------------------------------

TEST_F(ParamTableTest, ToJsonNesting) {
  t.applyOverride("robot.type=barrel");
  const nlohmann::json j = t.toJson();
  EXPECT_EQ(j["robot"]["type"], "barrel");
  EXPECT_EQ(j["physics"]["dt"], 0.01);
  EXPECT_EQ(j["run"]["seed"], 1);
  EXPECT_EQ(j["run"]["gui"], false);
  EXPECT_EQ(j["run"]["duration"], 60.0);
  EXPECT_EQ(j["controller"]["amplitude"], nlohmann::json::array({0.5}));
  EXPECT_TRUE(j["run"]["seed"].is_number_integer());
  EXPECT_FALSE(j.contains("physics.dt"));
}

TEST_F(ParamTableTest, ToJsonRoundTrip) {
  t.loadYamlString(R"(
physics: {dt: 0.0030000000000000001, gravity: 2}
run: {seed: 999999, gui: true, name: "null", duration: 1.5m}
robot: {type: barrel}
controller: {amplitude: [0.1, 0.30000000000000004, 1]}
)",
                   "s.yaml");
  const std::vector<std::string> tricky_names = {"null",    "true", "",          "a: b, c", "quote \" and \\ slash",
                                                 "ünïcode", "12",   "  padded  "};
  for (const std::string& name : tricky_names) {
    c.name = name;
    Config c2;
    ParamTable t2;
    registerAll(t2, c2);
    t2.loadYamlString(t.toJson().dump(), "roundtrip.json");
    EXPECT_EQ(c2.dt, c.dt);
    EXPECT_EQ(c2.gravity, c.gravity);
    EXPECT_EQ(c2.seed, c.seed);
    EXPECT_EQ(c2.gui, c.gui);
    EXPECT_EQ(c2.type, c.type);
    EXPECT_EQ(c2.name, c.name) << name;
    EXPECT_EQ(c2.amplitude, c.amplitude);
    EXPECT_EQ(c2.duration, c.duration);
    EXPECT_EQ(t2.toJson(), t.toJson());
  }
}

TEST_F(ParamTableTest, DescribeJson) {
  t.applyOverride("physics.dt=0.02");
  const nlohmann::json j = t.describeJson();
  const nlohmann::json& dt = j["physics"]["dt"];
  EXPECT_EQ(dt["value"], 0.02);
  EXPECT_EQ(dt["default"], 0.01);
  EXPECT_EQ(dt["unit"], "s");
  EXPECT_EQ(dt["range"], nlohmann::json::array({1e-5, 0.1}));
  EXPECT_EQ(dt["description"], "Integration time step");
  EXPECT_EQ(dt["type"], "real");
  EXPECT_EQ(j["robot"]["type"]["range"], nlohmann::json::array({"sphere", "barrel"}));
  EXPECT_EQ(j["controller"]["amplitude"]["length"], nlohmann::json::array({1, 3}));
}

TEST_F(ParamTableTest, DescribeListsKeysUnitsAndMarksChanges) {
  t.applyOverride("physics.dt=0.02");
  const std::string text = t.describe();
  EXPECT_THAT(text, HasSubstr("physics.dt"));
  EXPECT_THAT(text, HasSubstr("m/s^2"));
  EXPECT_THAT(text, HasSubstr("sphere|barrel"));
  EXPECT_THAT(text, HasSubstr("Integration time step"));

  std::vector<std::string> lines;
  std::string::size_type start = 0;
  for (auto nl = text.find('\n'); nl != std::string::npos; start = nl + 1, nl = text.find('\n', start)) {
    lines.push_back(text.substr(start, nl - start));
  }
  ASSERT_EQ(lines.size(), 9u);  // header + 8 keys, in registration order
  EXPECT_THAT(lines[0], HasSubstr("key"));
  EXPECT_EQ(lines[1].rfind("* physics.dt", 0), 0u) << lines[1];
  EXPECT_EQ(lines[2].rfind("  physics.gravity", 0), 0u) << lines[2];
  for (size_t i = 2; i < lines.size(); ++i) EXPECT_NE(lines[i][0], '*') << lines[i];
  // Aligned: the value column starts at the same offset on every line.
  const auto value_col = lines[0].find("value");
  EXPECT_EQ(lines[1].substr(value_col, 4), "0.02");
  EXPECT_EQ(lines[2].substr(value_col, 4), "9.81");
}

}  // namespace
}  // namespace gso
