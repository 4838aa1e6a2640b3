#include "paper/report.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstring>
#include <string_view>
#include <vector>

#include <fmt/format.h>

#include "paper/paper_claims.h"

namespace gso::paper {

namespace {

using nlohmann::json;

// The document: blocks of inline spans. Text is plain text in both outputs; every span is escaped by the
// writer of each format, so a run name or path containing markup characters stays text.
struct Span {
  enum class Kind { Text, Strong, Code, Link, Image, Video };
  Kind kind = Kind::Text;
  std::string text;    // what is shown; an image's alternative text; a video's link text where it cannot play
  std::string target;  // a link's, image's or video's address, relative to the report's folder
};
using Spans = std::vector<Span>;

Span text(std::string s) { return {Span::Kind::Text, std::move(s), {}}; }
Span strong(std::string s) { return {Span::Kind::Strong, std::move(s), {}}; }
Span code(std::string s) { return {Span::Kind::Code, std::move(s), {}}; }
Span link(std::string s, std::string target) { return {Span::Kind::Link, std::move(s), std::move(target)}; }
Span image(std::string alt, std::string src) { return {Span::Kind::Image, std::move(alt), std::move(src)}; }
Span video(std::string name, std::string src) { return {Span::Kind::Video, std::move(name), std::move(src)}; }

struct Block {
  enum class Kind { Title, Section, Paragraph, List, Table };
  Kind kind = Kind::Paragraph;
  std::vector<Spans> items;              // one for a title, section or paragraph; one per list item
  std::vector<std::vector<Spans>> rows;  // a table's rows of cells; the first is the header
};
using Document = std::vector<Block>;

Block title(Spans s) { return {Block::Kind::Title, {std::move(s)}, {}}; }
Block section(Spans s) { return {Block::Kind::Section, {std::move(s)}, {}}; }
Block paragraph(Spans s) { return {Block::Kind::Paragraph, {std::move(s)}, {}}; }
Block list(std::vector<Spans> items) { return {Block::Kind::List, std::move(items), {}}; }
Block table(std::vector<std::vector<Spans>> rows) { return {Block::Kind::Table, {}, std::move(rows)}; }

// --- reading summary.json: a missing value shows as "n/a" rather than stopping the report

const json& at(const json& j, const char* key) {
  static const json null;
  return j.is_object() && j.contains(key) ? j[key] : null;
}

double num(const json& j) { return j.is_number() ? j.get<double>() : NAN; }

std::string str(const json& j) {
  if (j.is_string()) return j.get<std::string>();
  return j.is_null() ? "n/a" : j.dump();
}

std::string count(const json& j) { return j.is_number_integer() ? std::to_string(j.get<long long>()) : "n/a"; }

std::string yesNo(const json& j) {
  if (!j.is_boolean()) return "n/a";
  return j.get<bool>() ? "yes" : "no";
}

std::string fmtNum(double v, int digits = 3) {
  if (!std::isfinite(v)) return "n/a";
  if (v != 0 && (std::abs(v) < 1e-3 || std::abs(v) >= 1e5)) return fmt::format("{:.{}e}", v, digits - 1);
  return fmt::format("{:.{}f}", v, digits);
}

// A simulated duration in the unit that shows it: whole minutes as minutes, anything else in seconds
// (a 20-s quick run is not "0 minutes").
std::string simulatedDuration(double seconds) {
  if (!std::isfinite(seconds)) return "n/a";
  if (seconds >= 60.0 && std::fmod(seconds, 60.0) == 0.0) {
    const double minutes = seconds / 60.0;
    return fmt::format("{} simulated minute{}", minutes, minutes == 1.0 ? "" : "s");
  }
  return fmt::format("{} simulated second{}", seconds, seconds == 1.0 ? "" : "s");
}

// --- the content

std::vector<std::vector<Spans>> comparisonTable(const json& f, const std::string& what, const std::string& unit,
                                                const std::string& claim, const std::string& criterion) {
  const json& g = at(f, "guided");
  const json& u = at(f, "unguided");
  const json& ci = at(f, "hedges_g_ci95");
  const json& ci_low = ci.is_array() && ci.size() == 2 ? ci[0] : json();
  const json& ci_high = ci.is_array() && ci.size() == 2 ? ci[1] : json();
  auto meanStd = [&](const json& group) {
    return fmt::format("{} ± {} {} (n = {})", fmtNum(num(at(group, "mean"))), fmtNum(num(at(group, "std"))), unit,
                       count(at(group, "n")));
  };
  return {
      {{}, {text("paper")}, {text("gso")}},
      {{text("claim")}, {text(claim)}, {text("criterion: " + criterion)}},
      {{text("guided: mean ± std of the run means of " + what)}, {text("—")}, {text(meanStd(g))}},
      {{text("unguided")}, {text("—")}, {text(meanStd(u))}},
      {{text("ratio guided / unguided")}, {text(str(at(f, "paper_ratio")))}, {strong(fmtNum(num(at(f, "ratio")), 2))}},
      {{text("Welch's t-test")},
       {text("\"significantly larger\"")},
       {text(fmt::format("t = {}, df = {}, p = ", fmtNum(num(at(f, "welch_t")), 2), fmtNum(num(at(f, "welch_df")), 1))),
        strong(fmtNum(num(at(f, "p_value")), 3))}},
      {{text("effect size (Hedges' g, 95 % CI)")},
       {text("—")},
       {text(fmt::format("{} [{}, {}]", fmtNum(num(at(f, "hedges_g")), 2), fmtNum(num(ci_low), 2),
                         fmtNum(num(ci_high), 2)))}},
      {{text("meets the criterion")}, {}, {strong(yesNo(at(f, "pass")))}},
  };
}

// "ratio ≥ 1.8 and p < 0.01" from a summary's {"min_ratio": 1.8, "max_p": 0.01}; "n/a" without one.
std::string criterionText(const json& c) {
  const json& ratio = at(c, "min_ratio");
  const json& p = at(c, "max_p");
  if (!ratio.is_number() || !p.is_number()) return "n/a";
  return fmt::format("ratio ≥ {} and p < {}", ratio.get<double>(), p.get<double>());
}

Spans figureLine(const std::string& alt, const std::string& name) {
  return {image(alt, "figures/" + name + ".png"),  text(" ("), link("SVG", "figures/" + name + ".svg"), text(", "),
          link("PDF", "figures/" + name + ".pdf"), text(")")};
}

// Every run of the reproduction, group by group, with a link to its meta.json (summary.json's "runs").
std::vector<std::vector<Spans>> runsTable(const json& runs) {
  std::vector<std::vector<Spans>> rows{{{text("group")},
                                        {text("run")},
                                        {text("seed")},
                                        {text("mean |v| [m/s]")},
                                        {text("mean |ω_z| [rad/s]")},
                                        {text("record")}}};
  if (!runs.is_object()) return rows;
  for (const auto& [group, list] : runs.items()) {
    if (!list.is_array()) continue;
    for (const json& r : list) {
      rows.push_back({{text(group)},
                      {text(count(at(r, "run")))},
                      {text(count(at(r, "seed")))},
                      {text(fmtNum(num(at(r, "mean_speed")), 3))},
                      {text(fmtNum(num(at(r, "mean_abs_omega_z")), 3))},
                      {link("meta.json", str(at(r, "meta")))}});
    }
  }
  return rows;
}

Document buildReport(const json& s) {
  const json& scale = at(s, "scale");
  const json& program = at(s, "program");
  const json& f2 = at(s, "fig2");
  const json& runs = at(scale, "runs");
  const std::string last_seed = runs.is_number_integer() ? std::to_string(runs.get<long long>() - 1) : "n/a";
  Document d;
  d.push_back(title({text("Reproduction of Martius, Herrmann & Der (2007), Figs. 2-4")}));
  d.push_back(paragraph(
      {text(fmt::format("Scale: {} + {} Sphere runs of {} per figure (seeds 0..{}), a Barrel run of {}. gso {} ({}). "
                        "Command: ",
                        count(runs), count(runs), simulatedDuration(num(at(scale, "duration_s"))), last_seed,
                        simulatedDuration(num(at(scale, "barrel_duration_s"))), str(at(program, "version")),
                        str(at(program, "git")))),
       code(str(at(s, "command"))), text(".")}));

  // The claims and the criteria they were checked by come from summary.json, which reproduce writes from
  // sphereClaims(): the report states what was checked.
  for (const SphereClaim& c : sphereClaims()) {
    const std::string title = c.title;
    d.push_back(section({text(title)}));
    d.push_back(paragraph(figureLine(title.substr(0, title.find(':')), c.figure)));
    const json& f = at(s, c.figure);
    d.push_back(table(comparisonTable(f, c.symbol, c.unit, str(at(f, "claim")), criterionText(at(f, "criterion")))));
  }

  d.push_back(section({text("Fig. 2: the Barrel's sweep")}));
  d.push_back(paragraph(figureLine("Fig. 2", "fig2")));
  d.push_back(paragraph({image("φ over the whole run", "figures/fig2_phi.png")}));
  const json& window = at(f2, "window_s");
  const json& w0 = window.is_array() && window.size() == 2 ? window[0] : json();
  const json& w1 = window.is_array() && window.size() == 2 ? window[1] : json();
  d.push_back(table({
      {{}, {text("paper")}, {text("gso (first 10 minutes)")}},
      {{text("φ runs through its whole range")},
       {text("yes, more or less periodically")},
       {text(fmt::format("range of unwrapped φ = {} rad (full turn: ",
                         fmtNum(num(at(f2, "phi_range_first_10min_rad")), 2))),
        strong(yesNo(at(f2, "phi_full_turn_first_10min"))), text(")")}},
      {{text("C is a scaled rotation")},
       {text("yes")},
       {text("median ‖non-rotational part‖ / ‖u R‖ = " +
             fmtNum(num(at(f2, "nonrotational_residual_median_first_10min")), 3))}},
      {{text("velocity reverses")},
       {text("yes (100-160 s)")},
       {text(fmt::format("{} reversals; figure window {}-{} s", count(at(f2, "velocity_reversals_first_10min")),
                         fmtNum(num(w0), 0), fmtNum(num(w1), 0)))}},
      {{text("the figure shows a reversal between rolling in opposite directions")},
       {text("yes: \"slows down and then inverts its velocity\"")},
       {text("a sustained reversal in the window (checked by the analysis): "),
        strong(yesNo(at(f2, "window_holds_sustained_reversal")))}},
  }));
  const json& sustained = at(f2, "sustained_reversals_s");
  d.push_back(paragraph({text(fmt::format(
      "Sustained rolling first from {} s; {} sustained reversals over the run ({} per 10 minutes). Window: {}.",
      num(at(f2, "first_sustained_rolling_s")) < 0 ? std::string("never")
                                                   : fmtNum(num(at(f2, "first_sustained_rolling_s")), 0),
      sustained.is_array() ? std::to_string(sustained.size()) : std::string("n/a"),
      fmtNum(num(at(f2, "sustained_reversals_per_10min")), 2), str(at(f2, "window_rule"))))}));

  d.push_back(section({text("Failed runs")}));
  const json& failures = at(s, "failures");
  if (!failures.is_array() || failures.empty()) {
    d.push_back(paragraph({text("None.")}));
  } else {
    std::vector<Spans> items;
    for (const json& f : failures) {
      items.push_back(
          {text(fmt::format("run {} (seed {}): {}", count(at(f, "run")), count(at(f, "seed")), str(at(f, "error"))))});
    }
    d.push_back(list(std::move(items)));
  }

  d.push_back(section({text("Videos of typical runs")}));
  const json& videos = at(s, "videos");
  if (!videos.is_object() || videos.empty()) {
    d.push_back(paragraph({text("Not rendered (--no-video).")}));
  } else {
    std::vector<Spans> items;
    for (const auto& [name, v] : videos.items()) {
      items.push_back(
          {video(name, str(at(v, "file"))), link(name, str(at(v, "file"))), text(": " + str(at(v, "what")))});
    }
    d.push_back(list(std::move(items)));
  }

  d.push_back(section({text("Every run")}));
  d.push_back(table(runsTable(at(s, "runs"))));

  d.push_back(section({text("Parameters")}));
  Spans params{text("Every parameter of every run is in its "), code("meta.json"), text("; the scenes are ")};
  const json& scenes = at(s, "scenes");
  if (scenes.is_array()) {
    for (size_t i = 0; i < scenes.size(); ++i) {
      if (i > 0) params.push_back(text(", "));
      params.push_back(code(str(scenes[i])));
    }
  }
  params.push_back(text(". Numbers in this report are those of "));
  params.push_back(code("summary.json"));
  params.push_back(text("."));
  d.push_back(paragraph(std::move(params)));
  return d;
}

// --- Markdown (CommonMark with GitHub's pipe tables)

// A backslash makes any ASCII punctuation literal. '&' and '<' are escaped only where they could start an
// entity or a tag, which keeps "p < 0.01" and "Herrmann & Der" readable in the file. Only the start of a
// block could still be read as markup ("- ", "1. "), and every block here starts with gso's own words.
std::string mdText(std::string_view s) {
  std::string o;
  for (size_t i = 0; i < s.size(); ++i) {
    const char ch = s[i];
    const char next = i + 1 < s.size() ? s[i + 1] : '\0';
    bool escape = ch != '\0' && std::strchr("\\`*_[]|>#~!", ch) != nullptr;
    if (ch == '<') {
      escape = std::isalpha(static_cast<unsigned char>(next)) || (next != '\0' && std::strchr("/!?", next));
    }
    if (ch == '&') {
      size_t k = i + 1;
      while (k < s.size() && (std::isalnum(static_cast<unsigned char>(s[k])) || s[k] == '#')) ++k;
      escape = k > i + 1 && k < s.size() && s[k] == ';';
    }
    if (escape) o += '\\';
    // A line break would end the paragraph, list item or table row.
    o += ch == '\n' || ch == '\r' ? ' ' : ch;
  }
  return o;
}

// A code span is fenced by more backticks than it contains in a row; inside a table a pipe still needs its
// backslash.
std::string mdCode(std::string_view s, bool in_table) {
  size_t run = 0, longest = 0;
  std::string body;
  for (const char ch : s) {
    run = ch == '`' ? run + 1 : 0;
    longest = std::max(longest, run);
    if (ch == '\n' || ch == '\r') {
      body += ' ';
    } else {
      if (ch == '|' && in_table) body += '\\';
      body += ch;
    }
  }
  const std::string fence(longest + 1, '`');
  const bool pad = !body.empty() && (body.front() == '`' || body.back() == '`');
  return fence + (pad ? " " : "") + body + (pad ? " " : "") + fence;
}

// Addresses with spaces, parentheses or angle brackets go inside <...>.
std::string mdTarget(std::string_view s) {
  if (s.find_first_of(" ()<>\\") == std::string_view::npos) return std::string(s);
  std::string o = "<";
  for (const char ch : s) {
    if (ch == '<' || ch == '>' || ch == '\\') o += '\\';
    o += ch;
  }
  return o + ">";
}

std::string markdown(const Spans& spans, bool in_table) {
  std::string o;
  for (const Span& s : spans) {
    switch (s.kind) {
      case Span::Kind::Text:
        o += mdText(s.text);
        break;
      case Span::Kind::Strong:
        o += "**" + mdText(s.text) + "**";
        break;
      case Span::Kind::Code:
        o += mdCode(s.text, in_table);
        break;
      case Span::Kind::Link:
        o += "[" + mdText(s.text) + "](" + mdTarget(s.target) + ")";
        break;
      case Span::Kind::Image:
        o += "![" + mdText(s.text) + "](" + mdTarget(s.target) + ")";
        break;
      case Span::Kind::Video:  // Markdown has no video; the link beside it remains
        break;
    }
  }
  return o;
}

std::string markdown(const Document& doc) {
  std::string o;
  for (const Block& b : doc) {
    switch (b.kind) {
      case Block::Kind::Title:
        o += "# " + markdown(b.items[0], false) + "\n\n";
        break;
      case Block::Kind::Section:
        o += "## " + markdown(b.items[0], false) + "\n\n";
        break;
      case Block::Kind::Paragraph:
        o += markdown(b.items[0], false) + "\n\n";
        break;
      case Block::Kind::List:
        for (const Spans& item : b.items) o += "- " + markdown(item, false) + "\n";
        o += "\n";
        break;
      case Block::Kind::Table:
        for (size_t r = 0; r < b.rows.size(); ++r) {
          o += "|";
          for (const Spans& cell : b.rows[r]) {
            const std::string c = markdown(cell, true);
            o += c.empty() ? " |" : " " + c + " |";
          }
          o += "\n";
          if (r == 0) {
            o += "|";
            for (size_t k = 0; k < b.rows[0].size(); ++k) o += "---|";
            o += "\n";
          }
        }
        o += "\n";
        break;
    }
  }
  o.pop_back();  // one newline at the end, not a blank line
  return o;
}

// --- HTML

// Escapes for text and for attribute values (the attributes are single-quoted).
std::string html(std::string_view s) {
  std::string o;
  for (const char ch : s) {
    switch (ch) {
      case '&':
        o += "&amp;";
        break;
      case '<':
        o += "&lt;";
        break;
      case '>':
        o += "&gt;";
        break;
      case '"':
        o += "&quot;";
        break;
      case '\'':
        o += "&#39;";
        break;
      default:
        o += ch;
    }
  }
  return o;
}

std::string html(const Spans& spans) {
  std::string o;
  for (const Span& s : spans) {
    switch (s.kind) {
      case Span::Kind::Text:
        o += html(s.text);
        break;
      case Span::Kind::Strong:
        o += "<strong>" + html(s.text) + "</strong>";
        break;
      case Span::Kind::Code:
        o += "<code>" + html(s.text) + "</code>";
        break;
      case Span::Kind::Link:
        o += "<a href='" + html(s.target) + "'>" + html(s.text) + "</a>";
        break;
      case Span::Kind::Image:
        o += "<img alt='" + html(s.text) + "' src='" + html(s.target) + "'>";
        break;
      case Span::Kind::Video:
        o += "<video controls preload='metadata' width='640' title='" + html(s.text) + "' src='" + html(s.target) +
             "'></video><br>";
        break;
    }
  }
  return o;
}

std::string html(const Document& doc) {
  std::string o =
      "<!DOCTYPE html>\n<html lang='en'>\n<head>\n<meta charset='utf-8'>\n<title>gso reproduction</title>\n"
      "<style>body{font-family:sans-serif;max-width:1100px;margin:2em auto}table{border-collapse:collapse}"
      "td,th{border:1px solid #ccc;padding:4px "
      "8px;text-align:left}img,video{max-width:100%}video{display:block}</style>\n</head>\n<body>\n";
  for (const Block& b : doc) {
    switch (b.kind) {
      case Block::Kind::Title:
        o += "<h1>" + html(b.items[0]) + "</h1>\n";
        break;
      case Block::Kind::Section:
        o += "<h2>" + html(b.items[0]) + "</h2>\n";
        break;
      case Block::Kind::Paragraph:
        o += "<p>" + html(b.items[0]) + "</p>\n";
        break;
      case Block::Kind::List:
        o += "<ul>\n";
        for (const Spans& item : b.items) o += "<li>" + html(item) + "</li>\n";
        o += "</ul>\n";
        break;
      case Block::Kind::Table:
        o += "<table>\n";
        for (size_t r = 0; r < b.rows.size(); ++r) {
          const char* cell = r == 0 ? "th" : "td";
          if (r == 0) o += "<thead>\n";
          if (r == 1) o += "<tbody>\n";
          o += "<tr>";
          for (const Spans& c : b.rows[r]) o += fmt::format("<{}>{}</{}>", cell, html(c), cell);
          o += "</tr>\n";
          if (r == 0) o += "</thead>\n";
        }
        if (b.rows.size() > 1) o += "</tbody>\n";
        o += "</table>\n";
        break;
    }
  }
  return o + "</body>\n</html>\n";
}

}  // namespace

std::string reportMarkdown(const nlohmann::json& summary) { return markdown(buildReport(summary)); }

std::string reportHtml(const nlohmann::json& summary) { return html(buildReport(summary)); }

}  // namespace gso::paper
