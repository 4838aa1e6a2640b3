// The report of `gso reproduce`: the paper's claims beside the measurements of summary.json, as Markdown
// (report.md) and as a standalone HTML page (report.html) with the same content. Both are written from one
// description of the document, each with its own escaping, so a run name or path shows as typed in both.
#pragma once

#include <string>

#include <nlohmann/json.hpp>

namespace gso::paper {

// `summary` is the content of summary.json (format gso-reproduce-1); a value that is missing or null (as a
// NaN is in the file) shows as "n/a".
std::string reportMarkdown(const nlohmann::json& summary);
std::string reportHtml(const nlohmann::json& summary);

}  // namespace gso::paper
