#include "otl/report/exports.hpp"

#include <cmath>
#include <cstdio>
#include <cstdlib>

namespace otl::report {
namespace {

void append_float(std::string& out, float v) {
  if (!std::isfinite(v)) {
    out += "nan";
    return;
  }
  // The fewest significant digits (at most 9, enough for any float) that read back exactly.
  char buffer[32];
  for (int digits = 6; digits <= 9; ++digits) {
    std::snprintf(buffer, sizeof buffer, "%.*g", digits, static_cast<double>(v));
    if (std::strtof(buffer, nullptr) == v) break;
  }
  out += buffer;
}

}  // namespace

std::string pcd_ascii(const std::vector<LabelledPoint>& points) {
  const std::string n = std::to_string(points.size());
  std::string out =
      "# .PCD v0.7 - Point Cloud Data file format\n"
      "VERSION 0.7\n"
      "FIELDS x y z intensity label cluster\n"
      "SIZE 4 4 4 4 4 4\n"
      "TYPE F F F F I I\n"
      "COUNT 1 1 1 1 1 1\n"
      "WIDTH " + n + "\nHEIGHT 1\nVIEWPOINT 0 0 0 1 0 0 0\nPOINTS " + n + "\nDATA ascii\n";
  out.reserve(out.size() + points.size() * 64U);
  for (const LabelledPoint& p : points) {
    for (const float v : {p.x, p.y, p.z, p.intensity}) {
      append_float(out, v);
      out += ' ';
    }
    out += std::to_string(p.label) + ' ' + std::to_string(p.cluster) + '\n';
  }
  return out;
}

}  // namespace otl::report
