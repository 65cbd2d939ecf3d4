#include "otl/report/svg.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>

#include "otl/report/html.hpp"

namespace otl::report {

namespace {

const char* const kSeriesColours[] = {"#1f77b4", "#d62728", "#2ca02c", "#ff7f0e",
                                      "#9467bd", "#8c564b", "#e377c2", "#17becf"};
constexpr std::size_t kSeriesColourCount = sizeof kSeriesColours / sizeof kSeriesColours[0];

std::string fmt(double v) {
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "%.2f", v);
  return buffer;
}

std::string svg_open(std::uint32_t width, std::uint32_t height) {
  const std::string w = std::to_string(width);
  const std::string h = std::to_string(height);
  return "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"" + w +
         "\" height=\"" + h + "\" viewBox=\"0 0 " + w + " " + h + "\" font-family=\"sans-serif\" font-size=\"12\">\n" +
         "<rect width=\"100%\" height=\"100%\" fill=\"white\"/>\n";
}

std::string text_at(double x, double y, const std::string& text, const char* anchor, const std::string& extra = "") {
  return "<text x=\"" + fmt(x) + "\" y=\"" + fmt(y) + "\" text-anchor=\"" + anchor + "\"" + extra + ">" +
         html_escape(text) + "</text>\n";
}

std::string line(double x1, double y1, double x2, double y2, const char* stroke) {
  return "<line x1=\"" + fmt(x1) + "\" y1=\"" + fmt(y1) + "\" x2=\"" + fmt(x2) + "\" y2=\"" + fmt(y2) +
         "\" stroke=\"" + stroke + "\"/>\n";
}

struct Range {
  double lo = 0.0;
  double hi = 1.0;
};

/// Data range over all finite points of the series (x or y).
Range data_range(const std::vector<ChartSeries>& series, bool use_x) {
  Range r{std::numeric_limits<double>::infinity(), -std::numeric_limits<double>::infinity()};
  for (const ChartSeries& s : series) {
    const std::size_t n = std::min(s.x.size(), s.y.size());
    for (std::size_t i = 0; i < n; ++i) {
      if (!std::isfinite(s.x[i]) || !std::isfinite(s.y[i])) continue;
      const double v = use_x ? s.x[i] : s.y[i];
      r.lo = std::min(r.lo, v);
      r.hi = std::max(r.hi, v);
    }
  }
  return std::isfinite(r.lo) ? r : Range{0.0, 1.0};
}

/// Plot area and the map from data to pixels.
struct Frame {
  double left = 70.0;
  double top = 40.0;
  double right = 0.0;
  double bottom = 0.0;
  Range x;
  Range y;
  double px(double v) const { return left + (v - x.lo) / (x.hi - x.lo) * (right - left); }
  double py(double v) const { return bottom - (v - y.lo) / (y.hi - y.lo) * (bottom - top); }
};

std::string axes(const LineChart& chart, const Frame& f, const std::vector<double>& xt, const std::vector<double>& yt) {
  std::string out = "<g class=\"axes\">\n";
  out += line(f.left, f.bottom, f.right, f.bottom, "black");
  out += line(f.left, f.top, f.left, f.bottom, "black");
  const double x_step = xt.size() > 1 ? xt[1] - xt[0] : 1.0;
  const double y_step = yt.size() > 1 ? yt[1] - yt[0] : 1.0;
  for (double t : xt) {
    out += line(f.px(t), f.bottom, f.px(t), f.bottom + 5.0, "black");
    out += text_at(f.px(t), f.bottom + 18.0, tick_label(t, x_step), "middle");
  }
  for (double t : yt) {
    out += line(f.left, f.py(t), f.right, f.py(t), "#e6e6e6");
    out += line(f.left - 5.0, f.py(t), f.left, f.py(t), "black");
    out += text_at(f.left - 8.0, f.py(t) + 4.0, tick_label(t, y_step), "end");
  }
  out += text_at(0.5 * (f.left + f.right), f.bottom + 38.0, chart.x_label, "middle");
  const double mid_y = 0.5 * (f.top + f.bottom);
  out += text_at(16.0, mid_y, chart.y_label, "middle", " transform=\"rotate(-90 16 " + fmt(mid_y) + ")\"");
  out += text_at(0.5 * (f.left + f.right), 22.0, chart.title, "middle", " font-size=\"15\" font-weight=\"bold\"");
  return out + "</g>\n";
}

const char* series_colour(const ChartSeries& s, std::size_t position) {
  const std::size_t i = s.colour >= 0 ? static_cast<std::size_t>(s.colour) : position;
  return kSeriesColours[i % kSeriesColourCount];
}

const char* dash_attribute(const ChartSeries& s) { return s.dashed ? " stroke-dasharray=\"6 4\"" : ""; }

/// One polyline per run of finite points, plus a marker on every point.
std::string series_path(const ChartSeries& s, const Frame& f, const char* colour) {
  std::string out = "<g class=\"series\" stroke=\"" + std::string(colour) + "\" fill=\"" + colour + "\">\n<title>" +
                    html_escape(s.name) + "</title>\n";
  std::string points;
  const auto flush = [&]() {
    if (!points.empty()) {
      out += "<polyline fill=\"none\" stroke-width=\"2\"" + std::string(dash_attribute(s)) + " points=\"" + points +
             "\"/>\n";
    }
    points.clear();
  };
  const std::size_t n = std::min(s.x.size(), s.y.size());
  for (std::size_t i = 0; i < n; ++i) {
    if (!std::isfinite(s.x[i]) || !std::isfinite(s.y[i])) {
      flush();
      continue;
    }
    const double x = f.px(s.x[i]);
    const double y = f.py(std::min(f.y.hi, std::max(f.y.lo, s.y[i])));
    points += (points.empty() ? "" : " ") + fmt(x) + "," + fmt(y);
    out += "<circle cx=\"" + fmt(x) + "\" cy=\"" + fmt(y) + "\" r=\"2.5\"/>\n";
  }
  flush();
  return out + "</g>\n";
}

/// Width a sans-serif 12 px text takes at most (a generous 7 px a character, so a
/// browser's font never runs past the estimate).
double text_width_px(const std::string& text) { return 7.0 * static_cast<double>(text.size()); }

constexpr double kLegendRowPx = 20.0;
constexpr double kLegendSamplePx = 26.0;  // the line sample before each name
constexpr double kLegendGapPx = 18.0;
constexpr double kLegendMarginPx = 14.0;

struct LegendItem {
  double x = 0.0;
  int row = 0;
};

/// Entries left to right, wrapping to a new row when the next would pass the right margin.
std::vector<LegendItem> legend_layout(const LineChart& chart) {
  std::vector<LegendItem> items;
  const double right = static_cast<double>(chart.width_px) - kLegendMarginPx;
  double x = kLegendMarginPx;
  int row = 0;
  for (const ChartSeries& s : chart.series) {
    const double w = kLegendSamplePx + text_width_px(s.name);
    if (x > kLegendMarginPx && x + w > right) {
      x = kLegendMarginPx;
      ++row;
    }
    items.push_back(LegendItem{x, row});
    x += w + kLegendGapPx;
  }
  return items;
}

int legend_rows(const std::vector<LegendItem>& items) { return items.empty() ? 0 : items.back().row + 1; }

std::string legend(const LineChart& chart, const std::vector<LegendItem>& items, double top) {
  std::string out = "<g class=\"legend\">\n";
  for (std::size_t i = 0; i < chart.series.size(); ++i) {
    const ChartSeries& s = chart.series[i];
    const char* colour = series_colour(s, i);
    const double y = top + kLegendRowPx * static_cast<double>(items[i].row);
    out += "<line x1=\"" + fmt(items[i].x) + "\" y1=\"" + fmt(y - 4.0) + "\" x2=\"" + fmt(items[i].x + 20.0) +
           "\" y2=\"" + fmt(y - 4.0) + "\" stroke=\"" + colour + "\" stroke-width=\"3\"" + dash_attribute(s) + "/>\n";
    out += text_at(items[i].x + kLegendSamplePx, y, s.name, "start");
  }
  return out + "</g>\n";
}

}  // namespace

std::vector<double> nice_ticks(double lo, double hi, int target_count) {
  if (!std::isfinite(lo) || !std::isfinite(hi)) return {0.0, 1.0};
  if (lo > hi) std::swap(lo, hi);
  if (hi - lo < 1e-12 * std::max(1.0, std::fabs(hi))) {
    const double pad = std::fabs(lo) > 0.0 ? 0.1 * std::fabs(lo) : 1.0;
    lo -= pad;
    hi += pad;
  }
  const double raw_step = (hi - lo) / std::max(1, target_count - 1);
  const double magnitude = std::pow(10.0, std::floor(std::log10(raw_step)));
  double step = magnitude;
  for (const double m : {1.0, 2.0, 5.0, 10.0}) {
    step = m * magnitude;
    if (step >= raw_step) break;
  }
  std::vector<double> ticks;
  const double first = std::floor(lo / step);
  const double last = std::ceil(hi / step);
  for (double k = first; k <= last + 0.5; k += 1.0) ticks.push_back(k * step);
  return ticks;
}

std::string tick_label(double value, double step) {
  const double magnitude = std::fabs(step) > 0.0 && std::isfinite(step) ? std::floor(std::log10(std::fabs(step))) : 0.0;
  const int decimals = magnitude < 0.0 ? static_cast<int>(std::min(-magnitude, 12.0)) : 0;
  char buffer[48];
  std::snprintf(buffer, sizeof buffer, "%.*f", decimals, std::fabs(value) < 1e-12 * std::fabs(step) ? 0.0 : value);
  return buffer;
}

std::string line_chart_svg(const LineChart& chart) {
  Frame f;
  f.right = static_cast<double>(chart.width_px) - 24.0;
  f.bottom = static_cast<double>(chart.height_px) - 55.0;
  f.right = std::max(f.right, f.left + 10.0);
  f.bottom = std::max(f.bottom, f.top + 10.0);
  const std::vector<LegendItem> items = legend_layout(chart);
  const double legend_top = static_cast<double>(chart.height_px) + 6.0;
  const auto height =
      static_cast<std::uint32_t>(legend_top + kLegendRowPx * static_cast<double>(legend_rows(items)) + 4.0);
  const Range x = data_range(chart.series, true);
  const bool fixed_y = chart.fixed_y_range && chart.y_min < chart.y_max;
  const Range y = fixed_y ? Range{chart.y_min, chart.y_max} : data_range(chart.series, false);
  const std::vector<double> xt = nice_ticks(x.lo, x.hi, 6);
  const std::vector<double> yt = nice_ticks(y.lo, y.hi, 6);
  f.x = Range{xt.front(), xt.back()};
  f.y = fixed_y ? y : Range{yt.front(), yt.back()};  // a fixed range is kept exactly
  std::vector<double> y_ticks;
  for (double t : yt) {
    if (t >= f.y.lo - 1e-9 && t <= f.y.hi + 1e-9) y_ticks.push_back(t);
  }
  std::string out = svg_open(chart.width_px, items.empty() ? chart.height_px : height);
  out += axes(chart, f, xt, y_ticks);
  for (std::size_t i = 0; i < chart.series.size(); ++i) {
    out += series_path(chart.series[i], f, series_colour(chart.series[i], i));
  }
  out += legend(chart, items, legend_top);
  return out + "</svg>\n";
}

std::string confusion_svg(const ConfusionMatrix& matrix, const std::vector<std::string>& class_names,
                          const std::string& title) {
  const std::size_t k = matrix.classes();
  const double cell = 70.0;
  const double left = 120.0;
  const double top = 80.0;
  const auto width = static_cast<std::uint32_t>(left + cell * static_cast<double>(k) + 30.0);
  const auto height = static_cast<std::uint32_t>(top + cell * static_cast<double>(k) + 50.0);
  const auto name = [&](std::size_t i) { return i < class_names.size() ? class_names[i] : std::to_string(i); };
  std::string out = svg_open(std::max(width, 300U), height);
  out += text_at(left + 0.5 * cell * static_cast<double>(k), 22.0, title, "middle", " font-size=\"15\" font-weight=\"bold\"");
  out += text_at(left + 0.5 * cell * static_cast<double>(k), 46.0, "predicted", "middle", " font-style=\"italic\"");
  const double mid_rows = top + 0.5 * cell * static_cast<double>(k);
  out += text_at(16.0, mid_rows, "true", "middle",
                 " font-style=\"italic\" transform=\"rotate(-90 16 " + fmt(mid_rows) + ")\"");
  for (std::size_t r = 0; r < k; ++r) {
    const double y = top + cell * static_cast<double>(r);
    out += text_at(left - 8.0, y + 0.5 * cell + 4.0, name(r), "end");
    out += text_at(left + cell * (static_cast<double>(r) + 0.5), top - 8.0, name(r), "middle");
    const std::uint64_t row_total = matrix.truth_count(static_cast<std::uint32_t>(r));
    for (std::size_t c = 0; c < k; ++c) {
      const std::uint64_t n = matrix.count(static_cast<std::uint32_t>(r), static_cast<std::uint32_t>(c));
      const double share = row_total == 0 ? 0.0 : static_cast<double>(n) / static_cast<double>(row_total);
      // White to dark blue; text turns white on dark cells.
      const auto channel = [share](double full) { return static_cast<int>(std::lround(255.0 - share * (255.0 - full))); };
      char fill[16];
      std::snprintf(fill, sizeof fill, "#%02x%02x%02x", channel(8.0), channel(48.0), channel(107.0));
      const double x = left + cell * static_cast<double>(c);
      out += "<rect x=\"" + fmt(x) + "\" y=\"" + fmt(y) + "\" width=\"" + fmt(cell) + "\" height=\"" + fmt(cell) +
             "\" fill=\"" + fill + "\" stroke=\"#999999\"/>\n";
      out += text_at(x + 0.5 * cell, y + 0.5 * cell + 4.0, std::to_string(n), "middle",
                     share > 0.5 ? " fill=\"white\"" : " fill=\"black\"");
    }
  }
  const double below = top + cell * static_cast<double>(k);
  out += text_at(10.0, below + 22.0, "rows: true class, columns: predicted", "start", " font-size=\"10\"");
  out += text_at(10.0, below + 36.0, "shade: share of the true class's row", "start", " font-size=\"10\"");
  return out + "</svg>\n";
}

}  // namespace otl::report
