#include <catch2/catch.hpp>

#include <cmath>

#include "otl/report/svg.hpp"
#include "test_report_support.hpp"

using namespace otl::report;

namespace {

std::size_t occurrences(const std::string& text, const std::string& what) {
  std::size_t n = 0;
  for (std::size_t at = text.find(what); at != std::string::npos; at = text.find(what, at + 1)) ++n;
  return n;
}

LineChart learning_curve() {
  LineChart chart;
  chart.title = "Learning curve";
  chart.x_label = "samples learned";
  chart.y_label = "score";
  chart.fixed_y_range = true;
  ChartSeries f1{"macro-F1", {100, 200, 300, 400}, {0.31, 0.45, 0.52, 0.58}};
  ChartSeries acc{"accuracy", {100, 200, 300, 400}, {0.60, 0.71, 0.74, 0.79}};
  chart.series = {f1, acc};
  return chart;
}

}  // namespace

TEST_CASE("the tiny XML checker catches what it should", "[report][svg]") {
  std::string why;
  CHECK(test::is_well_formed_xml("<?xml version=\"1.0\"?>\n<svg a=\"1\"><g><rect/></g><!-- c --></svg>", "svg", why));
  CHECK_FALSE(test::is_well_formed_xml("<svg><g></svg>", "svg", why));
  CHECK_FALSE(test::is_well_formed_xml("<svg><g></g>", "svg", why));
  CHECK_FALSE(test::is_well_formed_xml("<svg a=1></svg>", "svg", why));
  CHECK_FALSE(test::is_well_formed_xml("<svg>a & b</svg>", "svg", why));
  CHECK_FALSE(test::is_well_formed_xml("<svg></svg><svg></svg>", "svg", why));
  CHECK(test::is_well_formed_xml("<svg>a &amp; b &#39;</svg>", "svg", why));
}

TEST_CASE("line chart: every series axes legend well-formed", "[report][svg]") {
  const std::string svg = line_chart_svg(learning_curve());
  std::string why;
  INFO(why);
  CHECK(test::is_well_formed_xml(svg, "svg", why));
  CHECK(occurrences(svg, "<polyline") == 2);
  CHECK(occurrences(svg, "<circle") == 8);
  CHECK(occurrences(svg, ">macro-F1</text>") == 1);  // legend entry
  CHECK(occurrences(svg, ">accuracy</text>") == 1);
  CHECK(svg.find(">samples learned</text>") != std::string::npos);
  CHECK(svg.find(">Learning curve</text>") != std::string::npos);
  // Fixed 0..1 y axis: ticks 0, 0.2, ..., 1.
  for (const char* tick : {">0.0</text>", ">0.2</text>", ">1.0</text>"}) CHECK(svg.find(tick) != std::string::npos);
  CHECK(svg.find(">400</text>") != std::string::npos);  // x ticks from the data
}

TEST_CASE("line chart: gaps escaping empty charts", "[report][svg]") {
  LineChart chart = learning_curve();
  chart.series[0].y[2] = NAN;  // a gap splits the polyline
  chart.series[1].name = "acc <held-out> & \"quoted\"";
  chart.title = "R&D";
  std::string svg = line_chart_svg(chart);
  std::string why;
  CHECK(test::is_well_formed_xml(svg, "svg", why));
  INFO(why);
  CHECK(occurrences(svg, "<polyline") == 3);
  CHECK(occurrences(svg, "<circle") == 7);
  CHECK(svg.find("acc &lt;held-out&gt; &amp; &quot;quoted&quot;") != std::string::npos);
  LineChart empty;
  svg = line_chart_svg(empty);
  CHECK(test::is_well_formed_xml(svg, "svg", why));
  CHECK(occurrences(svg, "<polyline") == 0);
  LineChart flat;
  flat.series = {ChartSeries{"one point", {5.0}, {2.0}}};
  CHECK(test::is_well_formed_xml(line_chart_svg(flat), "svg", why));
}

TEST_CASE("nice ticks and their labels", "[report][svg]") {
  const std::vector<double> unit = nice_ticks(0.0, 1.0, 6);
  REQUIRE(unit.size() == 6);
  for (std::size_t i = 0; i < unit.size(); ++i) CHECK(unit[i] == Approx(0.2 * static_cast<double>(i)).margin(1e-12));
  const std::vector<double> samples = nice_ticks(0.0, 1000.0, 6);
  CHECK(samples.front() == 0.0);
  CHECK(samples.back() == 1000.0);
  CHECK(samples[1] == 200.0);
  const std::vector<double> odd = nice_ticks(13.0, 87.0, 5);
  CHECK(odd.front() <= 13.0);
  CHECK(odd.back() >= 87.0);
  CHECK(odd[1] - odd[0] == 20.0);
  const std::vector<double> same = nice_ticks(5.0, 5.0, 5);
  CHECK(same.front() < 5.0);
  CHECK(same.back() > 5.0);
  CHECK(nice_ticks(NAN, 1.0, 5) == std::vector<double>{0.0, 1.0});
  CHECK(tick_label(0.2, 0.2) == "0.2");
  CHECK(tick_label(0.05, 0.05) == "0.05");
  CHECK(tick_label(1500.0, 500.0) == "1500");
  CHECK(tick_label(1e-17, 0.2) == "0.0");
}

TEST_CASE("confusion heat map: counts class names shading", "[report][svg]") {
  ConfusionMatrix m(3);
  m.add(kCar, kCar, 50);
  m.add(kCar, kPedestrian, 3);
  m.add(kPedestrian, kPedestrian, 7);
  m.add(kCyclist, kCar, 2);
  const std::string svg = confusion_svg(m, {"car", "pedestrian"}, "learned <held-out>");
  std::string why;
  CHECK(test::is_well_formed_xml(svg, "svg", why));
  INFO(why);
  CHECK(occurrences(svg, "<rect") == 1 + 9);
  for (const char* count : {">50</text>", ">3</text>", ">7</text>", ">2</text>"}) CHECK(svg.find(count) != std::string::npos);
  CHECK(occurrences(svg, ">0</text>") == 5);
  CHECK(occurrences(svg, ">car</text>") == 2);
  CHECK(occurrences(svg, ">pedestrian</text>") == 2);
  CHECK(occurrences(svg, ">2</text>") == 3);  // the count and the unnamed class id "2" twice
  CHECK(svg.find("learned &lt;held-out&gt;") != std::string::npos);
  CHECK(svg.find("fill=\"#08306b\"") != std::string::npos);  // a full row (pedestrian: 7 of 7): darkest
  CHECK(svg.find("fill=\"#ffffff\"") != std::string::npos);  // empty cells: white
  CHECK(test::is_well_formed_xml(confusion_svg(ConfusionMatrix(0), {}, ""), "svg", why));
}

TEST_CASE("line chart: the legend is inside the picture, in rows below the plot", "[report][svg]") {
  LineChart chart = learning_curve();
  chart.width_px = 600;
  for (int k = 0; k < 6; ++k) {
    chart.series.push_back(ChartSeries{"a rather long series name number " + std::to_string(k), {100, 400}, {0.2, 0.3},
                                       k % 3, k % 2 == 1});
  }
  const std::string svg = line_chart_svg(chart);
  std::string why;
  CHECK(test::is_well_formed_xml(svg, "svg", why));
  const std::size_t h_at = svg.find("height=\"");
  const double height = std::stod(svg.substr(h_at + 8));
  CHECK(height > static_cast<double>(chart.height_px));  // grown by the legend's rows
  const std::size_t legend = svg.find("<g class=\"legend\">");
  REQUIRE(legend != std::string::npos);
  std::size_t entries = 0;
  for (std::size_t at = svg.find("<text x=\"", legend); at != std::string::npos; at = svg.find("<text x=\"", at + 1)) {
    const double x = std::stod(svg.substr(at + 9));
    const double y = std::stod(svg.substr(svg.find("y=\"", at) + 3));
    const std::size_t open = svg.find('>', at) + 1;
    const std::string name = svg.substr(open, svg.find("</text>", open) - open);
    CHECK(x + 7.0 * static_cast<double>(name.size()) <= 600.0);  // the end of the text is inside
    CHECK(y > static_cast<double>(chart.height_px));             // below the plot and its x label
    CHECK(y < height);
    ++entries;
  }
  CHECK(entries == chart.series.size());
  CHECK(occurrences(svg, "stroke-dasharray") == 2U * 3U);  // 3 dashed series: line + legend sample
}
