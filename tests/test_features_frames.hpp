#pragma once
// TEST-ONLY real-data helpers for the features tests and bench: read a KITTI velodyne .bin,
// average it on a 0.1 m voxel grid, and group it into clusters with a crude grid flood
// fill (height band instead of ground removal, 8-connected 0.5 m cells).  This is NOT the
// otl segmentor (lib/cluster); it only produces realistic point groups to describe.

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <unordered_map>
#include <vector>

#include "otl/core/geometry.hpp"

namespace otl::features::test {

/// The shared KITTI sample directory ($OTL_DATA_DIR, else the build's default), "" if absent.
inline std::string data_dir() {
  const char* env = std::getenv("OTL_DATA_DIR");
  std::string dir = env != nullptr ? env : OTL_DEFAULT_DATA_DIR;
  std::FILE* probe = std::fopen((dir + "/README.md").c_str(), "rb");
  if (probe == nullptr) return "";
  std::fclose(probe);
  return dir;
}

/// Every real velodyne frame of the sample (relative paths).
inline std::vector<std::string> frame_paths(const std::string& dir) {
  std::vector<std::string> out;
  char name[96];
  for (int f = 100; f <= 129; ++f) {
    std::snprintf(name, sizeof name, "/tracking/training/velodyne/0000/%06d.bin", f);
    out.push_back(dir + name);
  }
  for (int f = 0; f <= 2; ++f) {
    std::snprintf(name, sizeof name, "/object/training/velodyne/%06d.bin", f);
    out.push_back(dir + name);
    std::snprintf(name, sizeof name, "/raw/2011_09_26/2011_09_26_drive_unknown_sync/velodyne_points/data/%010d.bin", f);
    out.push_back(dir + name);
  }
  out.push_back(dir + "/object/training/velodyne_reduced/000134.bin");
  return out;
}

inline std::vector<PointXYZI> read_velodyne(const std::string& path) {
  std::vector<PointXYZI> points;
  std::FILE* file = std::fopen(path.c_str(), "rb");
  if (file == nullptr) return points;
  PointXYZI p;
  while (std::fread(&p, sizeof p, 1, file) == 1) points.push_back(p);
  std::fclose(file);
  return points;
}

inline std::int64_t cell_key(std::int64_t ix, std::int64_t iy, std::int64_t iz = 0) {
  return (ix + (1 << 20)) * (std::int64_t{1} << 42) + (iy + (1 << 20)) * (std::int64_t{1} << 21) + iz + (1 << 20);
}

inline std::int64_t cell_of(float v, float size) { return static_cast<std::int64_t>(std::floor(v / size)); }

/// Points with 2 m <= horizontal range <= 60 m and z in [-1.4, 1.0] m (above the road for
/// a sensor 1.73 m up), averaged per 0.1 m voxel (position and intensity), in first-seen order.
inline std::vector<PointXYZI> crop_and_voxelize(const std::vector<PointXYZI>& frame) {
  const float leaf = 0.1F;
  std::unordered_map<std::int64_t, std::size_t> slot;
  std::vector<double> sums;  // x, y, z, i, count per voxel
  for (const PointXYZI& p : frame) {
    const float r = std::sqrt(p.x * p.x + p.y * p.y);
    if (!(r >= 2.0F && r <= 60.0F && p.z >= -1.4F && p.z <= 1.0F)) continue;
    const auto key = cell_key(cell_of(p.x, leaf), cell_of(p.y, leaf), cell_of(p.z, leaf));
    const auto it = slot.emplace(key, sums.size() / 5).first;
    if (it->second * 5 == sums.size()) sums.insert(sums.end(), 5, 0.0);
    double* s = &sums[it->second * 5];
    s[0] += double{p.x};
    s[1] += double{p.y};
    s[2] += double{p.z};
    s[3] += double{p.intensity};
    s[4] += 1.0;
  }
  std::vector<PointXYZI> out;
  for (std::size_t v = 0; v * 5 < sums.size(); ++v) {
    const double* s = &sums[v * 5];
    out.push_back({static_cast<float>(s[0] / s[4]), static_cast<float>(s[1] / s[4]), static_cast<float>(s[2] / s[4]),
                   static_cast<float>(s[3] / s[4])});
  }
  return out;
}

/// Clusters in compressed-row form (cluster k = indices[offsets[k] .. offsets[k + 1])).
struct Clusters {
  std::vector<std::uint32_t> indices;
  std::vector<std::uint32_t> offsets{0};
  std::size_t count() const { return offsets.size() - 1; }
};

/// 8-connected components of occupied 0.5 m x-y cells, largest first, at most max_points each
/// (larger groups, e.g. building walls, are split into consecutive chunks).
inline Clusters group_cells(const std::vector<PointXYZI>& points, std::size_t max_points = 100000) {
  const float cell = 0.5F;
  std::unordered_map<std::int64_t, std::vector<std::uint32_t>> cells;
  for (std::uint32_t i = 0; i < points.size(); ++i) {
    cells[cell_key(cell_of(points[i].x, cell), cell_of(points[i].y, cell))].push_back(i);
  }
  std::unordered_map<std::int64_t, bool> visited;
  std::vector<std::vector<std::uint32_t>> groups;
  for (std::uint32_t seed = 0; seed < points.size(); ++seed) {
    const std::int64_t sx = cell_of(points[seed].x, cell);
    const std::int64_t sy = cell_of(points[seed].y, cell);
    if (visited[cell_key(sx, sy)]) continue;
    visited[cell_key(sx, sy)] = true;
    std::vector<std::pair<std::int64_t, std::int64_t>> stack{{sx, sy}};
    std::vector<std::uint32_t> group;
    while (!stack.empty()) {
      const auto [cx, cy] = stack.back();
      stack.pop_back();
      const auto& members = cells[cell_key(cx, cy)];
      group.insert(group.end(), members.begin(), members.end());
      for (std::int64_t dx = -1; dx <= 1; ++dx) {
        for (std::int64_t dy = -1; dy <= 1; ++dy) {
          const auto key = cell_key(cx + dx, cy + dy);
          const auto it = cells.find(key);
          if (it == cells.end() || visited[key]) continue;
          visited[key] = true;
          stack.push_back({cx + dx, cy + dy});
        }
      }
    }
    std::sort(group.begin(), group.end());
    for (std::size_t begin = 0; begin < group.size(); begin += max_points) {
      const std::size_t end = std::min(group.size(), begin + max_points);
      groups.emplace_back(group.begin() + static_cast<std::ptrdiff_t>(begin),
                          group.begin() + static_cast<std::ptrdiff_t>(end));
    }
  }
  std::stable_sort(groups.begin(), groups.end(), [](const auto& a, const auto& b) { return a.size() > b.size(); });
  Clusters out;
  for (const auto& g : groups) {
    out.indices.insert(out.indices.end(), g.begin(), g.end());
    out.offsets.push_back(static_cast<std::uint32_t>(out.indices.size()));
  }
  return out;
}

}  // namespace otl::features::test
