#include <catch2/catch.hpp>

#include <sys/stat.h>

#include <cstdio>

#include "otl/posix/file.hpp"
#include "otl/report/html.hpp"
#include "test_report_support.hpp"

using namespace otl::report;

namespace {

void write_text(const std::string& path, const std::string& text) {
  std::string error;
  REQUIRE(otl::posix::write_file_atomic(path, text.data(), text.size(), error));
}

}  // namespace

TEST_CASE("html escaping", "[report][html]") {
  CHECK(html_escape("a <b> & \"c\" 'd'") == "a &lt;b&gt; &amp; &quot;c&quot; &#39;d&#39;");
  CHECK(html_escape("plain") == "plain");
  CHECK(html_escape("") == "");
}

TEST_CASE("html report: title tables and images all text escaped", "[report][html]") {
  HtmlReport report("otl replay <0000>");
  report.add_heading("Numbers & more");
  report.add_paragraph("held-out: last 20 %");
  report.add_key_values("summary", {{"frames", "154"}, {"<script>", "x"}});
  report.add_matrix("confusion", "true \\ predicted", {"car", "pedestrian"}, {"car", "pedestrian"},
                    {{"5", "1"}, {"2", "3"}});
  report.add_image("bird's-eye view, frame 12", "bev/frame_000012.png");
  report.add_image("learning curve", "learning_curve.svg");
  const std::string html = report.html();
  CHECK(html.find("<title>otl replay &lt;0000&gt;</title>") != std::string::npos);
  CHECK(html.find("<h2>Numbers &amp; more</h2>") != std::string::npos);
  CHECK(html.find("<th>&lt;script&gt;</th>") != std::string::npos);
  CHECK(html.find("<script>") == std::string::npos);
  CHECK(html.find("<td>154</td>") != std::string::npos);
  CHECK(html.find("<th>true \\ predicted</th><th>car</th><th>pedestrian</th>") != std::string::npos);
  CHECK(html.find("<img src=\"bev/frame_000012.png\" alt=\"bird&#39;s-eye view, frame 12\">") != std::string::npos);
  CHECK(report.images() == std::vector<std::string>{"bev/frame_000012.png", "learning_curve.svg"});
  CHECK(referenced_files(html) == report.images());
}

TEST_CASE("referenced_files keeps local files only", "[report][html]") {
  const std::string html =
      "<img src=\"a.png\"><img src='b.svg?v=2'><a href=\"https://example.com/x.png\">x</a>"
      "<a href=\"#top\">t</a><img SRC=c&amp;d.png><a href=\"mailto:x@y\">m</a><img src=\"data:image/png;base64,AA\">"
      "<a href=\"//cdn/x.js\">c</a><img src=\"a.png\"><a href=\"e.html#part\">e</a><p data-src=\"no.png\">";
  CHECK(referenced_files(html) == std::vector<std::string>{"a.png", "b.svg", "c&d.png", "e.html"});
  CHECK(referenced_files("").empty());
}

TEST_CASE("missing_references lists pictures that do not exist", "[report][html]") {
  const std::string dir = test::temp_dir();
  HtmlReport report("r");
  report.add_image("present", "present.png");
  report.add_image("absent", "absent.svg");
  report.add_image("absolute", dir + "/present.png");
  write_text(dir + "/index.html", report.html());
  write_text(dir + "/present.png", "png");
  CHECK(missing_references(dir + "/index.html") == std::vector<std::string>{"absent.svg"});
  write_text(dir + "/absent.svg", "<svg/>");
  CHECK(missing_references(dir + "/index.html").empty());
  CHECK(missing_references(dir + "/nope.html") == std::vector<std::string>{dir + "/nope.html"});
  // A directory named like a picture is not a picture.
  HtmlReport with_dir("d");
  with_dir.add_image("dir", "sub");
  REQUIRE(mkdir((dir + "/sub").c_str(), 0700) == 0);
  write_text(dir + "/index.html", with_dir.html());
  CHECK(missing_references(dir + "/index.html") == std::vector<std::string>{"sub"});
  for (const char* f : {"/index.html", "/present.png", "/absent.svg"}) CHECK(std::remove((dir + f).c_str()) == 0);
  CHECK(rmdir((dir + "/sub").c_str()) == 0);
  CHECK(rmdir(dir.c_str()) == 0);
}
