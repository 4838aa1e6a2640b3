#include "paper/report.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstring>
#include <map>
#include <string_view>
#include <vector>

#include <fmt/format.h>

#include "paper/experiments.h"
#include "store/metrics.h"

namespace gso::paper {

namespace {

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

// --- numbers: a value that is not finite (a NaN p-value, written to summary.json as null) shows as "n/a"

std::string yesNo(bool b) { return b ? "yes" : "no"; }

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

// "ratio ≥ 1.8 and p < 0.01": the criterion summary.json says was checked.
std::string criterionText(const store::ClaimResult& c) {
  return fmt::format("ratio ≥ {} and p < {}", c.min_ratio, c.max_p);
}

std::vector<std::vector<Spans>> comparisonTable(const store::ClaimResult& f, const store::MetricInfo& metric) {
  auto meanStd = [&](const store::GroupStatistics& group) {
    return fmt::format("{} ± {} {} (n = {})", fmtNum(group.mean), fmtNum(group.std), metric.unit, group.n);
  };
  return {
      {{}, {text("paper")}, {text("gso")}},
      {{text("claim")}, {text(f.claim)}, {text("criterion: " + criterionText(f))}},
      {{text(std::string("guided: mean ± std of the run means of ") + metric.symbol)},
       {text("—")},
       {text(meanStd(f.guided))}},
      {{text("unguided")}, {text("—")}, {text(meanStd(f.unguided))}},
      {{text("ratio guided / unguided")}, {text(f.paper_ratio)}, {strong(fmtNum(f.ratio, 2))}},
      {{text("Welch's t-test")},
       {text("\"significantly larger\"")},
       {text(fmt::format("t = {}, df = {}, p = ", fmtNum(f.welch_t, 2), fmtNum(f.welch_df, 1))),
        strong(fmtNum(f.p_value, 3))}},
      {{text("effect size (Hedges' g, 95 % CI)")},
       {text("—")},
       {text(fmt::format("{} [{}, {}]", fmtNum(f.hedges_g, 2), fmtNum(f.hedges_g_ci95[0], 2),
                         fmtNum(f.hedges_g_ci95[1], 2)))}},
      {{text(fmt::format("fraction of time spinning (|ω_z| > {} rad/s), guided / unguided", store::kSpinningSpeed))},
       {text(f.paper_spinning.empty() ? "—" : f.paper_spinning)},
       {text(fmt::format("{} / {}", fmtNum(f.guided.spin_fraction, 3), fmtNum(f.unguided.spin_fraction, 3)))}},
      {{text("meets the criterion")}, {}, {strong(yesNo(f.pass))}},
  };
}

Spans figureLine(const std::string& alt, const std::string& name) {
  return {image(alt, "figures/" + name + ".png"),  text(" ("), link("SVG", "figures/" + name + ".svg"), text(", "),
          link("PDF", "figures/" + name + ".pdf"), text(")")};
}

// Every run of the reproduction, group by group, with a link to its meta.json (summary.json's "runs").
std::vector<std::vector<Spans>> runsTable(const std::map<std::string, std::vector<store::RunRow>>& runs) {
  using store::Metric;
  std::vector<std::vector<Spans>> rows{
      {{text("group")},
       {text("run")},
       {text("seed")},
       {text(fmt::format("mean {} [{}]", store::metricInfo(Metric::MeanSpeed).symbol,
                         store::metricInfo(Metric::MeanSpeed).unit))},
       {text(fmt::format("mean {} [{}]", store::metricInfo(Metric::MeanAbsOmegaZ).symbol,
                         store::metricInfo(Metric::MeanAbsOmegaZ).unit))},
       {text("record")}}};
  for (const auto& [group, list] : runs) {
    for (const store::RunRow& r : list) {
      rows.push_back({{text(group)},
                      {text(std::to_string(r.run))},
                      {text(std::to_string(r.seed))},
                      {text(fmtNum(r.mean_speed, 3))},
                      {text(fmtNum(r.mean_abs_omega_z, 3))},
                      {link("meta.json", r.meta)}});
    }
  }
  return rows;
}

Document buildReport(const store::PaperSummary& s) {
  const store::BarrelResult& f2 = s.fig2;
  Document d;
  d.push_back(title({text("Reproduction of Martius, Herrmann & Der (2007), Figs. 2-4")}));
  d.push_back(paragraph(
      {text(fmt::format("Scale: {} + {} Sphere runs of {} per figure (seeds 0..{}), a Barrel run of {}. gso {} ({}). "
                        "Command: ",
                        s.scale.runs, s.scale.runs, simulatedDuration(s.scale.duration_s), s.scale.runs - 1,
                        simulatedDuration(s.scale.barrel_duration_s), s.program.version, s.program.git)),
       code(s.command), text(".")}));

  // The sections come from the table of the paper's experiments; the claims and the criteria they were checked by
  // from summary.json, which reproduce writes from that table: the report states what was checked.
  for (const SphereClaim& c : sphereClaims()) {
    const std::string title = c.title;
    d.push_back(section({text(title)}));
    d.push_back(paragraph(figureLine(title.substr(0, title.find(':')), c.figure)));
    d.push_back(table(comparisonTable(s.claims.at(c.figure), store::metricInfo(c.metric))));
  }

  d.push_back(section({text(kBarrel.title)}));
  d.push_back(paragraph(figureLine("Fig. 2", kBarrel.figure)));
  d.push_back(paragraph({image("φ over the whole run", std::string("figures/") + kBarrel.figure + "_phi.png")}));
  const std::string counted = f2.counting_s > 0 && std::fmod(f2.counting_s, 60.0) == 0.0
                                  ? fmt::format("first {} minutes", f2.counting_s / 60.0)
                                  : fmt::format("first {} s", f2.counting_s);
  d.push_back(table({
      {{}, {text("paper")}, {text("gso (" + counted + ")")}},
      {{text("φ runs through its whole range")},
       {text("yes, more or less periodically")},
       {text(fmt::format("range of unwrapped φ = {} rad (full turn: ", fmtNum(f2.phi_range, 2))),
        strong(yesNo(f2.phi_full_turn)), text(")")}},
      {{text("C is a scaled rotation")},
       {text("yes")},
       {text("median ‖non-rotational part‖ / ‖u R‖ = " + fmtNum(f2.phi_residual_median, 3))}},
      {{text("velocity reverses")},
       {text("yes (100-160 s)")},
       {text(fmt::format("{} reversals; figure window {}-{} s", f2.velocity_reversals, fmtNum(f2.window_s[0], 0),
                         fmtNum(f2.window_s[1], 0)))}},
      {{text("the figure shows a reversal between rolling in opposite directions")},
       {text("yes: \"slows down and then inverts its velocity\"")},
       {text("a sustained reversal in the window (checked by the analysis): "),
        strong(yesNo(f2.window_holds_sustained_reversal))}},
  }));
  d.push_back(paragraph({text(fmt::format(
      "Sustained rolling first from {} s; {} sustained reversals over the run ({} per 10 minutes). Window: {}.",
      f2.first_sustained_rolling_s < 0 ? std::string("never") : fmtNum(f2.first_sustained_rolling_s, 0),
      f2.sustained_reversals_s.size(), fmtNum(f2.sustained_reversal_rate, 2), f2.window_rule))}));

  d.push_back(section({text("Failed runs")}));
  if (s.failures.empty()) {
    d.push_back(paragraph({text("None.")}));
  } else {
    std::vector<Spans> items;
    for (const store::RunFailure& f : s.failures) {
      items.push_back({text(fmt::format("run {} (seed {}): {}", f.run, f.seed, f.error))});
    }
    d.push_back(list(std::move(items)));
  }

  d.push_back(section({text("Videos of typical runs")}));
  if (s.videos.empty()) {
    d.push_back(paragraph({text("Not rendered (--no-video).")}));
  } else {
    std::vector<Spans> items;
    for (const auto& [name, v] : s.videos)
      items.push_back({video(name, v.file), link(name, v.file), text(": " + v.what)});
    d.push_back(list(std::move(items)));
  }

  d.push_back(section({text("Every run")}));
  d.push_back(table(runsTable(s.runs)));

  d.push_back(section({text("Parameters")}));
  Spans params{text("Every parameter of every run is in its "), code("meta.json"), text("; the scenes are ")};
  for (size_t i = 0; i < s.scenes.size(); ++i) {
    if (i > 0) params.push_back(text(", "));
    params.push_back(code(s.scenes[i]));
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

std::string reportMarkdown(const store::PaperSummary& summary) { return markdown(buildReport(summary)); }

std::string reportHtml(const store::PaperSummary& summary) { return html(buildReport(summary)); }

}  // namespace gso::paper
