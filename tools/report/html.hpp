// The report page: a small document model (sections of paragraphs, tables and figures) rendered
// as one HTML file with its style inline, so the folder opens anywhere without a server; images
// stay separate PNGs referenced by relative path.
#pragma once

#include <string>
#include <string_view>
#include <vector>

namespace bcnav::tools::report {

// &, <, >, " and ' as entities: run ids, world names and error texts come from files.
std::string html_escape(std::string_view s);

// The subset of Markdown that results.md uses: "#" headings, pipe tables (with the "|---|"
// separator row), bullet lines and paragraphs. Everything is escaped; nothing else is
// interpreted.
std::string markdown_to_html(std::string_view md);

// A table from rows of cells (already plain text; escaped here). The first row is the header.
std::string html_table(const std::vector<std::vector<std::string>>& rows);

struct Figure {
  std::string file;  // relative to the page
  std::string caption;
};

struct Section {
  std::string heading;
  std::vector<std::string> paragraphs;  // plain text, escaped when rendered
  std::string html;                     // trusted, already-rendered HTML (tables)
  std::vector<Figure> figures;
};

struct Page {
  std::string title;
  std::vector<Section> sections;
};

std::string render_page(const Page& page);
// Throws std::runtime_error naming the file when it cannot be written.
void write_page(const Page& page, const std::string& path);

}  // namespace bcnav::tools::report
