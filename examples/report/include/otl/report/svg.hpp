#pragma once
// SVG pictures for the report: a line chart (learning curve: macro-F1 and accuracy against
// samples learned) and a confusion-matrix heat map.  Returned as text; the caller writes it
// (e.g. ports/posix write_file_atomic).  Host code.

#include <cstdint>
#include <string>
#include <vector>

#include "otl/report/metrics.hpp"

namespace otl::report {

struct ChartSeries {
  std::string name;
  std::vector<double> x;  ///< same length as y; non-finite points leave a gap
  std::vector<double> y;
  int colour = -1;        ///< index into the palette; -1: the series' position
  bool dashed = false;    ///< a dashed line (e.g. a second measure of the same comparator)
};

struct LineChart {
  std::string title;
  std::string x_label;
  std::string y_label;
  std::vector<ChartSeries> series;
  std::uint32_t width_px = 720;
  std::uint32_t height_px = 420;  ///< the plot's height; the legend below adds its rows
  bool fixed_y_range = false;  ///< true: [y_min, y_max] (e.g. 0..1 for scores); false: from the data
  double y_min = 0.0;
  double y_max = 1.0;
};

/// Axes with ticks and labels, one polyline (with point markers) per series, and the legend
/// below the plot inside the picture: entries flow into as many rows as the width needs
/// (the SVG grows by those rows), so no entry is ever cut off.
std::string line_chart_svg(const LineChart& chart);

/// K x K heat map: cells shaded by the row-normalised count (the recall of the true class),
/// each cell showing its count; rows = true class, columns = predicted.  class_names may be
/// shorter than K (missing names become the class id).
std::string confusion_svg(const ConfusionMatrix& matrix, const std::vector<std::string>& class_names,
                          const std::string& title);

/// About target_count "nice" tick positions (1, 2 or 5 times a power of ten) covering
/// [lo, hi]; lo == hi gives a small range around it; non-finite input gives {0, 1}.
std::vector<double> nice_ticks(double lo, double hi, int target_count);

/// A tick label with as many decimals as the tick step needs ("0.2", "1500").
std::string tick_label(double value, double step);

}  // namespace otl::report
