#include "tools/report/html.hpp"

#include <algorithm>
#include <fstream>
#include <sstream>
#include <stdexcept>

namespace bcnav::tools::report {

std::string html_escape(std::string_view s) {
  std::string out;
  out.reserve(s.size());
  for (char c : s) {
    switch (c) {
      case '&':
        out += "&amp;";
        break;
      case '<':
        out += "&lt;";
        break;
      case '>':
        out += "&gt;";
        break;
      case '"':
        out += "&quot;";
        break;
      case '\'':
        out += "&#39;";
        break;
      default:
        out += c;
    }
  }
  return out;
}

namespace {

std::string trim(std::string_view s) {
  const auto b = s.find_first_not_of(" \t\r");
  if (b == std::string_view::npos) return {};
  const auto e = s.find_last_not_of(" \t\r");
  return std::string(s.substr(b, e - b + 1));
}

std::vector<std::string> split_row(const std::string& line) {
  std::string s = trim(line);
  if (!s.empty() && s.front() == '|') s.erase(0, 1);
  if (!s.empty() && s.back() == '|') s.pop_back();
  std::vector<std::string> cells;
  std::string cur;
  for (char c : s) {
    if (c == '|') {
      cells.push_back(trim(cur));
      cur.clear();
    } else {
      cur += c;
    }
  }
  cells.push_back(trim(cur));
  return cells;
}

bool is_separator(const std::string& line) {
  const std::string s = trim(line);
  if (s.empty()) return false;
  for (char c : s) {
    if (c != '|' && c != '-' && c != ':' && c != ' ') return false;
  }
  return s.find('-') != std::string::npos;
}

// `**x**` and backticks are common in results.md; drop the markers rather than show them.
std::string plain(std::string s) {
  std::string out;
  for (std::size_t i = 0; i < s.size(); ++i) {
    if (s[i] == '`') continue;
    if (s[i] == '*' && i + 1 < s.size() && s[i + 1] == '*') {
      ++i;
      continue;
    }
    out += s[i];
  }
  return out;
}

}  // namespace

std::string html_table(const std::vector<std::vector<std::string>>& rows) {
  std::ostringstream o;
  o << "<table>\n";
  for (std::size_t r = 0; r < rows.size(); ++r) {
    o << "<tr>";
    const char* tag = r == 0 ? "th" : "td";
    for (const auto& c : rows[r]) o << '<' << tag << '>' << html_escape(c) << "</" << tag << '>';
    o << "</tr>\n";
  }
  o << "</table>\n";
  return o.str();
}

std::string markdown_to_html(std::string_view md) {
  std::ostringstream o;
  std::vector<std::string> lines;
  {
    std::string cur;
    for (char c : md) {
      if (c == '\n') {
        lines.push_back(cur);
        cur.clear();
      } else {
        cur += c;
      }
    }
    if (!cur.empty()) lines.push_back(cur);
  }
  bool in_list = false;
  for (std::size_t i = 0; i < lines.size(); ++i) {
    const std::string s = trim(lines[i]);
    const bool bullet = s.size() > 1 && (s[0] == '-' || s[0] == '*') && s[1] == ' ';
    if (in_list && !bullet) {
      o << "</ul>\n";
      in_list = false;
    }
    if (s.empty()) continue;
    if (s.front() == '|') {
      std::vector<std::vector<std::string>> rows;
      for (; i < lines.size() && !trim(lines[i]).empty() && trim(lines[i]).front() == '|'; ++i) {
        if (is_separator(lines[i])) continue;
        auto cells = split_row(lines[i]);
        for (auto& c : cells) c = plain(c);
        rows.push_back(std::move(cells));
      }
      --i;
      o << html_table(rows);
    } else if (s.front() == '#') {
      std::size_t level = s.find_first_not_of('#');
      if (level == std::string::npos) level = s.size();
      const std::size_t h = std::min<std::size_t>(level + 1, 6);  // the page owns <h1>
      o << "<h" << h << '>' << html_escape(plain(trim(s.substr(level)))) << "</h" << h << ">\n";
    } else if (bullet) {
      if (!in_list) o << "<ul>\n";
      in_list = true;
      o << "<li>" << html_escape(plain(s.substr(2))) << "</li>\n";
    } else {
      o << "<p>" << html_escape(plain(s)) << "</p>\n";
    }
  }
  if (in_list) o << "</ul>\n";
  return o.str();
}

std::string render_page(const Page& page) {
  std::ostringstream o;
  o << "<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n<title>"
    << html_escape(page.title) << "</title>\n<style>\n"
    << "body{font-family:sans-serif;margin:2em auto;max-width:1500px;padding:0 1em;color:#222}\n"
    << "table{border-collapse:collapse;margin:1em 0;font-size:0.9em}\n"
    << "th,td{border:1px solid #bbb;padding:3px 8px;text-align:right}\n"
    << "th{background:#eee}\nfigure{margin:1.5em 0}\nimg{max-width:100%;border:1px solid #ddd}\n"
    << "figcaption{color:#555;font-size:0.9em}\nnav a{margin-right:1em}\n</style>\n</head>\n"
    << "<body>\n<h1>" << html_escape(page.title) << "</h1>\n<nav>";
  for (std::size_t i = 0; i < page.sections.size(); ++i) {
    o << "<a href=\"#s" << i << "\">" << html_escape(page.sections[i].heading) << "</a>";
  }
  o << "</nav>\n";
  for (std::size_t i = 0; i < page.sections.size(); ++i) {
    const Section& s = page.sections[i];
    o << "<section id=\"s" << i << "\">\n<h2>" << html_escape(s.heading) << "</h2>\n";
    for (const auto& p : s.paragraphs) o << "<p>" << html_escape(p) << "</p>\n";
    o << s.html;
    for (const auto& f : s.figures) {
      o << "<figure><a href=\"" << html_escape(f.file) << "\"><img src=\"" << html_escape(f.file)
        << "\" alt=\"" << html_escape(f.caption) << "\"></a><figcaption>" << html_escape(f.caption)
        << "</figcaption></figure>\n";
    }
    o << "</section>\n";
  }
  o << "</body>\n</html>\n";
  return o.str();
}

void write_page(const Page& page, const std::string& path) {
  std::ofstream f(path, std::ios::binary | std::ios::trunc);
  if (!f) throw std::runtime_error(path + ": cannot open for writing");
  f << render_page(page);
  f.close();
  if (!f) throw std::runtime_error(path + ": write failed");
}

}  // namespace bcnav::tools::report
