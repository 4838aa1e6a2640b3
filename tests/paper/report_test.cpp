#include "paper/report.h"

#include <cmath>
#include <filesystem>
#include <regex>
#include <string>

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "core/error.h"
#include "paper/experiments.h"
#include "support/test_files.h"

namespace gso::paper {
namespace {

using nlohmann::json;
using ::testing::HasSubstr;
using ::testing::Not;

json comparison(double guided_mean, double unguided_mean, double ratio, double p, bool pass) {
  return {{"guided", {{"n", 20}, {"mean", guided_mean}, {"std", 0.834}, {"runs", {guided_mean}}}},
          {"unguided", {{"n", 20}, {"mean", unguided_mean}, {"std", 0.713}, {"runs", {unguided_mean}}}},
          {"ratio", ratio},
          {"welch_t", 7.73},
          {"welch_df", 37.1},
          {"p_value", p},
          {"hedges_g", 2.4},
          {"hedges_g_ci95", {1.58, 3.21}},
          {"pass", pass},
          {"paper_ratio", "about 2"},
          {"metric", "mean speed |v| [m/s] per run"},
          {"claim", "guided runs about twice as fast"},
          {"criterion", {{"min_ratio", 1.8}, {"max_p", 0.01}}}};
}

// A summary.json like gso reproduce writes, with a path, a failure and a video whose names hold markup.
json summaryJson() {
  json s;
  s["format"] = "gso-reproduce-2";
  s["program"] = {{"name", "gso"}, {"version", "0.1.0"}, {"git", "abc1234"}, {"physics_engine", "Simbody 3.7"}};
  s["command"] = "gso reproduce --out /tmp/a<b&c'd";
  s["scale"] = {{"runs", 20}, {"duration_s", 3600.0}, {"barrel_duration_s", 1200.0}, {"quick", false}};
  s["scenes"] = {"fig3_speed.yaml", "fig2_barrel.yaml"};
  s["failures"] = {{{"run", 3}, {"seed", 3}, {"error", "diverged at <t> & 'x'"}}};
  s["fig3"] = comparison(3.731, 1.834, 2.0343, 3.05e-9, true);
  s["fig4"] = comparison(4.002, 0.646, 6.2, 1e-6, true);
  s["fig4"]["criterion"] = {{"min_ratio", 3.0}, {"max_p", 0.01}};
  s["fig2"] = {{"window_s", {11.72, 71.72}},
               {"window_rule", "centred on the first sustained reversal"},
               {"first_sustained_rolling_s", 20.0},
               {"sustained_reversals_s", {41.72, 300.0}},
               {"sustained_reversals_per_10min", 1.0},
               {"first_reversal_s", 41.72},
               {"counting_s", 600.0},
               {"velocity_reversals", 32},
               {"phi_range", 12.735},
               {"phi_full_turn", true},
               {"phi_residual_median", 0.3592},
               {"window_holds_sustained_reversal", true}};
  s["runs"] = {{"fig3_speed",
                {{{"run", 0},
                  {"seed", 0},
                  {"mean_speed", 3.25},
                  {"mean_abs_omega_z", 0.5},
                  {"meta", "fig3_speed/run-00/meta.json"}},
                 {{"run", 1},
                  {"seed", 7},
                  {"mean_speed", 4.0},
                  {"mean_abs_omega_z", 0.25},
                  {"meta", "fig3_speed/run-01/meta.json"}}}},
               {"unguided",
                {{{"run", 0},
                  {"seed", 0},
                  {"mean_speed", nullptr},
                  {"mean_abs_omega_z", 0.125},
                  {"meta", "un guided/run-00/meta.json"}}}}};
  s["videos"] = {{"x<y",
                  {{"file", "videos/a&b's.mp4"},
                   {"run_dir", "videos/x-run-00"},
                   {"window_s", {1794.0, 1806.0}},
                   {"what", "run 'one' <&>"}}}};
  return s;
}

// The report states the claim and the criterion that summary.json says were checked (reproduce writes them from
// experiments.h's one table): change the criterion there and the report follows.
// The summary as the report reads it: through its record.
store::PaperSummary read(const json& j) { return store::PaperSummary::fromJson(j, "summary.json", sphereClaimKeys()); }
store::PaperSummary summary() { return read(summaryJson()); }
std::string reportMarkdown(const json& j) { return paper::reportMarkdown(read(j)); }
std::string reportHtml(const json& j) { return paper::reportHtml(read(j)); }
using paper::reportHtml;
using paper::reportMarkdown;

TEST(Report, StatesTheCriterionTheSummarySaysWasChecked) {
  json s = summaryJson();
  EXPECT_THAT(reportMarkdown(s), HasSubstr("criterion: ratio ≥ 1.8 and p < 0.01"));
  EXPECT_THAT(reportMarkdown(s), HasSubstr("criterion: ratio ≥ 3 and p < 0.01"));
  s["fig3"]["criterion"] = {{"min_ratio", 2.5}, {"max_p", 0.001}};
  s["fig3"]["claim"] = "a claim <in> the summary";
  const std::string md = reportMarkdown(s);
  EXPECT_THAT(md, HasSubstr("criterion: ratio ≥ 2.5 and p < 0.001"));
  EXPECT_THAT(md, Not(HasSubstr("criterion: ratio ≥ 1.8")));
  EXPECT_THAT(reportHtml(s), HasSubstr("a claim &lt;in&gt; the summary"));
  s["fig4"].erase("criterion");
  EXPECT_THAT(testing_support::errorOf<UserError>([&] { read(s); }),
              HasSubstr("summary.json: the claim 'fig4' has no object 'criterion'"))
      << "a summary without the criterion it was checked by is refused, not reported as n/a";
}

// The scale is stated in the unit that shows it (a 20-s quick run was "0 simulated minutes",
// a 60-s Barrel run "1 minutes").
TEST(Report, StatesTheScaleInTheUnitThatShowsIt) {
  json s = summaryJson();
  EXPECT_THAT(reportMarkdown(s), HasSubstr("Sphere runs of 60 simulated minutes per figure"));
  EXPECT_THAT(reportMarkdown(s), HasSubstr("a Barrel run of 20 simulated minutes."));
  s["scale"]["duration_s"] = 20.0;
  s["scale"]["barrel_duration_s"] = 60.0;
  EXPECT_THAT(reportMarkdown(s), HasSubstr("Sphere runs of 20 simulated seconds per figure"));
  EXPECT_THAT(reportMarkdown(s), HasSubstr("a Barrel run of 1 simulated minute."));
  s["scale"]["duration_s"] = 90.0;
  EXPECT_THAT(reportMarkdown(s), HasSubstr("Sphere runs of 90 simulated seconds per figure"));
}

TEST(Report, EscapesRunNamesAndPathsInTheHtml) {
  const std::string h = reportHtml(summary());
  EXPECT_THAT(h, HasSubstr("<code>gso reproduce --out /tmp/a&lt;b&amp;c&#39;d</code>"));
  EXPECT_THAT(h, HasSubstr("<li>run 3 (seed 3): diverged at &lt;t&gt; &amp; &#39;x&#39;</li>"));
  EXPECT_THAT(h, HasSubstr("<li><video controls preload='metadata' width='640' title='x&lt;y' "
                           "src='videos/a&amp;b&#39;s.mp4'></video><br><a href='videos/a&amp;b&#39;s.mp4'>x&lt;y</a>: "
                           "run &#39;one&#39; &lt;&amp;&gt;</li>"));
  for (const char* raw : {"a<b", "<t>", "'one'", "x<y", "a&b"}) EXPECT_THAT(h, Not(HasSubstr(raw))) << raw;
}

TEST(Report, EscapesRunNamesAndPathsInTheMarkdown) {
  const std::string md = reportMarkdown(summary());
  EXPECT_THAT(md, HasSubstr("`gso reproduce --out /tmp/a<b&c'd`")) << "a code span is literal";
  EXPECT_THAT(md, HasSubstr("- run 3 (seed 3): diverged at \\<t\\> & 'x'\n"));
  EXPECT_THAT(md, HasSubstr("- [x\\<y](videos/a&b's.mp4): run 'one' <&\\>\n"));
  EXPECT_THAT(md, HasSubstr("| guided: mean ± std of the run means of \\|v\\| | — | 3.731 ± 0.834 m/s (n = 20) |\n"))
      << "a pipe in a cell is escaped, or it would split the cell";
  json s = summaryJson();
  s["failures"][0]["error"] = "diverged\nat t = 3 s";
  EXPECT_THAT(reportMarkdown(s), HasSubstr("- run 3 (seed 3): diverged at t = 3 s\n")) << "one line per item";
}

TEST(Report, HasTheSameTablesImagesAndNumbersInBothFormats) {
  const std::string md = reportMarkdown(summary());
  const std::string h = reportHtml(summary());
  EXPECT_THAT(md, HasSubstr("![Fig. 3](figures/fig3.png) ([SVG](figures/fig3.svg), [PDF](figures/fig3.pdf))\n"));
  EXPECT_THAT(h, HasSubstr("<p><img alt='Fig. 3' src='figures/fig3.png'> (<a href='figures/fig3.svg'>SVG</a>, "
                           "<a href='figures/fig3.pdf'>PDF</a>)</p>"));
  EXPECT_THAT(md, HasSubstr("| ratio guided / unguided | about 2 | **2.03** |\n"));
  EXPECT_THAT(h, HasSubstr("<tr><td>ratio guided / unguided</td><td>about 2</td><td><strong>2.03</strong></td></tr>"));
  EXPECT_THAT(md, HasSubstr("t = 7.73, df = 37.1, p = **3.05e-09**"));
  EXPECT_THAT(md, HasSubstr("| velocity reverses | yes (100-160 s) | 32 reversals; figure window 12-72 s |\n"));
  EXPECT_THAT(md, HasSubstr("a sustained reversal in the window (checked by the analysis): **yes** |\n"));
  // The table of every run: one row per run, group by group, each linking its meta.json by a relative path.
  EXPECT_THAT(md, HasSubstr("| fig3\\_speed | 1 | 7 | 4.000 | 0.250 | [meta.json](fig3_speed/run-01/meta.json) |\n"));
  EXPECT_THAT(md, HasSubstr("| unguided | 0 | 0 | n/a | 0.125 | [meta.json](<un guided/run-00/meta.json>) |\n"));
  EXPECT_THAT(h, HasSubstr("<tr><td>fig3_speed</td><td>0</td><td>0</td><td>3.250</td><td>0.500</td>"
                           "<td><a href='fig3_speed/run-00/meta.json'>meta.json</a></td></tr>"));
  size_t tables = 0;
  for (size_t at = h.find("<table>"); at != std::string::npos; at = h.find("<table>", at + 1)) ++tables;
  EXPECT_EQ(tables, 4u);
  EXPECT_EQ(h.rfind("</body>\n</html>\n"), h.size() - 16);
  EXPECT_EQ(md.substr(md.size() - 2), ".\n") << "one newline at the end";
}

// A number that is not finite (a NaN p-value, written as null) shows as "n/a"; a missing one is refused by the
// reader with its field, so a misspelt key can never pass as "n/a".
TEST(Report, ANonFiniteNumberShowsAsNotAvailableAndAMissingOneIsRefused) {
  json s = summaryJson();
  s["fig4"]["p_value"] = nullptr;  // what a NaN becomes in summary.json
  s["fig4"]["hedges_g"] = nullptr;
  s["videos"] = json::object();
  s["failures"] = json::array();
  const std::string md = reportMarkdown(s);
  EXPECT_THAT(md, HasSubstr("p = **n/a**"));
  EXPECT_THAT(md, HasSubstr("| — | n/a \\[1.58, 3.21\\] |"));
  EXPECT_THAT(md, HasSubstr("## Failed runs\n\nNone.\n"));
  EXPECT_THAT(md, HasSubstr("Not rendered (--no-video)."));
  s["fig2"].erase("phi_range");
  s["fig2"]["phi_range_first_10min_rad"] = 12.735;
  EXPECT_THAT(testing_support::errorOf<UserError>([&] { read(s); }),
              HasSubstr("the Barrel's result 'fig2' has no number 'phi_range'"));
}

// The committed report (docs/results, scripts/publish-results) links only what the repository holds: every
// href and src of report.html and every link of report.md, its three clips included, names a file beside it.
TEST(Report, ThePublishedReportLinksOnlyWhatIsThere) {
  namespace fs = std::filesystem;
  const fs::path dir = fs::path(GSO_SOURCE_DIR) / "docs" / "results";
  const std::vector<std::pair<std::string, std::regex>> files{
      {"report.html", std::regex(R"re((?:href|src)=['"]([^'"]+)['"])re")},
      {"report.md", std::regex(R"re(\]\(([^)\s]+)\))re")}};
  for (const auto& [name, pattern] : files) {
    const std::string text = gso::testing_support::readFile((dir / name).string());
    int links = 0, videos = 0;
    for (std::sregex_iterator it(text.begin(), text.end(), pattern), end; it != end; ++it) {
      const std::string link = (*it)[1];
      if (link.rfind("http", 0) == 0 || link.rfind("#", 0) == 0 || link.rfind("data:", 0) == 0) continue;
      ++links;
      videos += link.size() > 4 && link.compare(link.size() - 4, 4, ".mp4") == 0;
      EXPECT_TRUE(fs::is_regular_file(dir / link)) << name << " links " << link << ", which docs/results lacks";
    }
    EXPECT_GT(links, 20) << name;
    EXPECT_GE(videos, 3) << name << ": the three clips";
  }
}

// The committed summary is a record of the current format, and the committed reports are what it says: regenerated
// by scripts/publish-results whenever either changes.
TEST(Report, ThePublishedReportIsItsSummarysReport) {
  const std::string dir = std::string(GSO_SOURCE_DIR) + "/docs/results/";
  const store::PaperSummary s = store::PaperSummary::fromJson(
      json::parse(testing_support::readFile(dir + "summary.json")), dir + "summary.json", sphereClaimKeys());
  EXPECT_EQ(paper::reportMarkdown(s), testing_support::readFile(dir + "report.md"));
  EXPECT_EQ(paper::reportHtml(s), testing_support::readFile(dir + "report.html"));
}

}  // namespace
}  // namespace gso::paper
