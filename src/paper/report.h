// The report of `gso reproduce`: the paper's claims beside the measurements of summary.json, as Markdown
// (report.md) and as a standalone HTML page (report.html) with the same content. Both are written from one
// description of the document, each with its own escaping, so a run name or path shows as typed in both.
#pragma once

#include <string>

#include "store/paper_record.h"

namespace gso::paper {

// `summary` is what summary.json holds (store::PaperSummary); a number that is not finite shows as "n/a".
std::string reportMarkdown(const store::PaperSummary& summary);
std::string reportHtml(const store::PaperSummary& summary);

}  // namespace gso::paper
