// The page writer: text from files is escaped, results.md's tables become HTML tables, and the
// page references every figure it was given.
#include <gtest/gtest.h>

#include "tools/report/html.hpp"

namespace bcnav::tools::report {
namespace {

TEST(Html, EscapesMarkup) {
  EXPECT_EQ(html_escape("<a href=\"x\">&'</a>"),
            "&lt;a href=&quot;x&quot;&gt;&amp;&#39;&lt;/a&gt;");
}

TEST(Html, MarkdownTableBecomesAnEscapedHtmlTable) {
  const std::string h = markdown_to_html(
      "# Results\n\n| variant | MSE |\n|---|---:|\n| **b8** | 0.03 |\n| <b12> | 0.04 |\n\ntext & "
      "more\n"
      "- a bullet\n");
  EXPECT_NE(h.find("<h2>Results</h2>"), std::string::npos);
  EXPECT_NE(h.find("<th>variant</th><th>MSE</th>"), std::string::npos);
  EXPECT_NE(h.find("<td>b8</td><td>0.03</td>"), std::string::npos);
  EXPECT_NE(h.find("<td>&lt;b12&gt;</td>"), std::string::npos);
  EXPECT_EQ(h.find("---"), std::string::npos);  // the separator row is not a row
  EXPECT_NE(h.find("<p>text &amp; more</p>"), std::string::npos);
  EXPECT_NE(h.find("<li>a bullet</li>"), std::string::npos);
}

TEST(Html, PageReferencesEveryFigureAndEscapesText) {
  Page p;
  p.title = "report <1>";
  Section s;
  s.heading = "Figures & tables";
  s.paragraphs.push_back("run b8/seed1 failed: \"exit 3\"");
  s.figures = {{"a.png", "first"}, {"b c.png", "second <x>"}};
  p.sections.push_back(s);
  const std::string h = render_page(p);
  EXPECT_NE(h.find("<title>report &lt;1&gt;</title>"), std::string::npos);
  EXPECT_NE(h.find("Figures &amp; tables"), std::string::npos);
  EXPECT_NE(h.find("&quot;exit 3&quot;"), std::string::npos);
  EXPECT_NE(h.find("<img src=\"a.png\""), std::string::npos);
  EXPECT_NE(h.find("<img src=\"b c.png\""), std::string::npos);
  EXPECT_NE(h.find("second &lt;x&gt;"), std::string::npos);
  EXPECT_EQ(h.find("<x>"), std::string::npos);
}

}  // namespace
}  // namespace bcnav::tools::report
