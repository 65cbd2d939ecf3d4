#include "otl/synth/writers.hpp"

#include <algorithm>
#include <cerrno>
#include <cstdarg>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <set>

#include "otl/core/crc32.hpp"
#include "otl/core/det_math.hpp"
#include "otl/synth/det_trig.hpp"

namespace otl::synth {
namespace {

std::string format(const char* fmt, ...) __attribute__((format(printf, 1, 2)));
std::string format(const char* fmt, ...) {
  char buffer[512];
  va_list args;
  va_start(args, fmt);
  const int n = std::vsnprintf(buffer, sizeof buffer, fmt, args);
  va_end(args);
  return std::string(buffer, n > 0 ? std::min(static_cast<std::size_t>(n), sizeof buffer - 1) : 0);
}

void put_u32_le(std::string& out, std::uint32_t v) {
  for (int i = 0; i < 4; ++i) out.push_back(static_cast<char>((v >> (8 * i)) & 0xFFU));
}

// KITTI's OXTS -> Mercator convention (devkit convertOxtsToPose), inverted.
constexpr double kEarthRadius_m = 6378137.0;
constexpr double kOriginLat_deg = 49.011212804408;  // tracking 0000, frame 0
constexpr double kOriginLon_deg = 8.4228850417969;
constexpr double kOriginAlt_m = 112.83492279053;

void world_to_latlon(double x, double y, double& lat, double& lon) {
  const double scale = det_cos(deg_to_rad(kOriginLat_deg));
  const double mx0 = scale * kOriginLon_deg * kPi * kEarthRadius_m / 180.0;
  const double half = deg_to_rad(90.0 + kOriginLat_deg) / 2.0;
  const double my0 = scale * kEarthRadius_m * det_log(det_sin(half) / det_cos(half));
  lon = (mx0 + x) * 180.0 / (kPi * kEarthRadius_m * scale);
  lat = 360.0 / kPi * det_atan(det_exp((my0 + y) / (scale * kEarthRadius_m))) - 90.0;
}

class OutputFiles {
 public:
  OutputFiles(DriveStats& stats, std::string& error) : stats_(stats), error_(error) {}
  bool write(const std::filesystem::path& path, const std::string& bytes) {
    std::FILE* f = std::fopen(path.string().c_str(), "wb");
    if (f == nullptr) return fail(path, std::strerror(errno));
    const bool ok = std::fwrite(bytes.data(), 1, bytes.size(), f) == bytes.size();
    const bool closed = std::fclose(f) == 0;
    if (!ok || !closed) return fail(path, "write failed");
    crc_.update(bytes.data(), bytes.size());
    stats_.bytes += bytes.size();
    stats_.crc32 = crc_.value();
    return true;
  }

 private:
  bool fail(const std::filesystem::path& path, const char* why) {
    error_ = "cannot write " + path.string() + ": " + why;
    return false;
  }
  DriveStats& stats_;
  std::string& error_;
  Crc32 crc_;
};

std::string json_number(double v) { return format("%.10g", v); }

}  // namespace

std::string velodyne_bytes(const std::vector<PointXYZI>& points) {
  std::string out;
  out.reserve(points.size() * 16);
  for (const PointXYZI& p : points) {
    for (float v : {p.x, p.y, p.z, p.intensity}) {
      std::uint32_t bits = 0;
      std::memcpy(&bits, &v, sizeof bits);
      put_u32_le(out, bits);
    }
  }
  return out;
}

std::string label_line(int frame, const GtObject& o) {
  return format("%d %d %s %d %d %.6f %.6f %.6f %.6f %.6f %.6f %.6f %.6f %.6f %.6f %.6f %.6f\n", frame, o.track_id,
                kitti_type(o.cls), o.truncation_level, o.occlusion_level, o.alpha, o.x1, o.y1, o.x2, o.y2, o.height,
                o.width, o.length, o.location[0], o.location[1], o.location[2], o.rotation_y);
}

std::string oxts_line(const FrameOutput& frame, double previous_speed_mps, double period_s) {
  const double* t = KittiCalibration::tracking_0000().tr_imu_velo;
  // IMU origin in the velodyne frame is the translation of Tr_imu_velo (X_velo = R X_imu + t).
  double ix = 0.0, iy = 0.0, iz = 0.0;
  frame.pose.to_world(t[3], t[7], t[11], ix, iy, iz);
  double lat = 0.0, lon = 0.0;
  world_to_latlon(ix, iy, lat, lon);
  const double v = frame.ego_speed_mps;
  const double yaw = frame.ego_yaw_rad;
  const double vn = v * det_sin(yaw);
  const double ve = v * det_cos(yaw);
  const double af = (v - previous_speed_mps) / period_s;
  constexpr double kGravity = 9.81;
  return format("%.13f %.13f %.11f 0 0 %.13f %.13f %.13f %.13f 0 0 %.13f 0 %.5f %.13f 0 %.5f 0 0 0 0 0 0 "
                "0.49229361157748 0.068883960397178 4 10 4 4 0\n",
                lat, lon, kOriginAlt_m + iz, yaw, vn, ve, v, af, kGravity, af, kGravity);
}

std::string kitti_detection_line(int frame, const Detection& d) {
  return format("%d -1 %s -1 -1 -10.000000 %.2f %.2f %.2f %.2f -1 -1 -1 -1000 -1000 -1000 -10 %.4f\n", frame,
                kitti_type(d.cls), d.x1, d.y1, d.x2, d.y2, d.score);
}

std::string coco_detection_line(int frame, const Detection& d) {
  return format("%d,-1,%.2f,%.2f,%.2f,%.2f,%.4f,%d\n", frame, d.x1, d.y1, d.x2, d.y2, d.score, coco_id(d.cls));
}

std::string scene_json(const SynthConfig& c, const Traffic& traffic, const DriveStats& stats) {
  const SensorConfig& s = c.sensor;
  const SceneConfig& sc = c.scene;
  const DetectorConfig& d = c.detector;
  std::string j = "{\n";
  j += "  \"generator\": \"otl synth\",\n  \"format_version\": 1,\n";
  j += format("  \"seed\": %llu,\n  \"sequence\": \"%s\",\n  \"frames\": %d,\n",
              static_cast<unsigned long long>(c.seed), c.sequence.c_str(), c.frames);
  j += "  \"calibration\": \"KITTI tracking training 0000 (built-in copy)\",\n";
  j += format("  \"image\": {\"width\": %d, \"height\": %d},\n", kImageWidth, kImageHeight);
  auto field = [&](const char* name, double v, bool last = false) {
    j += format("    \"%s\": %s%s\n", name, json_number(v).c_str(), last ? "" : ",");
  };
  j += "  \"sensor\": {\n";
  field("beams", s.beams);
  field("elevation_top_deg", s.elevation_top_deg);
  field("elevation_split_deg", s.elevation_split_deg);
  field("elevation_bottom_deg", s.elevation_bottom_deg);
  field("azimuth_step_deg", s.azimuth_step_deg);
  field("min_range_m", s.min_range_m);
  field("max_range_m", s.max_range_m);
  field("mount_height_m", s.mount_height_m);
  field("range_noise_m", s.range_noise_m);
  field("dropout_probability", s.dropout_probability);
  field("intensity_scale", s.intensity_scale, true);
  j += "  },\n  \"scene\": {\n";
  field("cars", sc.cars);
  field("pedestrians", sc.pedestrians);
  field("cyclists", sc.cyclists);
  field("parked_cars", sc.parked_cars);
  field("van_fraction", sc.van_fraction);
  field("late_entry_fraction", sc.late_entry_fraction);
  field("early_exit_fraction", sc.early_exit_fraction);
  field("stop_and_go_fraction", sc.stop_and_go_fraction);
  field("constant_turn_fraction", sc.constant_turn_fraction);
  field("crossing_fraction", sc.crossing_fraction);
  field("pedestrian_gait", sc.pedestrian_gait ? 1 : 0);
  field("ego_speed_mps", sc.ego_speed_mps);
  field("frame_period_s", sc.frame_period_s);
  field("ground_slope", sc.ground_slope);
  field("bump_amplitude_m", sc.bump_amplitude_m);
  field("bump_cell_m", sc.bump_cell_m);
  field("road_half_width_m", sc.road_half_width_m);
  field("curb_height_m", sc.curb_height_m);
  field("sidewalk_width_m", sc.sidewalk_width_m);
  field("pole_spacing_m", sc.pole_spacing_m);
  field("tree_spacing_m", sc.tree_spacing_m);
  field("wall_gap_probability", sc.wall_gap_probability);
  field("plaza", sc.plaza ? 1 : 0);
  field("plaza_start_m", sc.plaza_start_m);
  field("plaza_length_m", sc.plaza_length_m);
  field("object_scale", sc.object_scale);
  field("object_height_scale", sc.object_height_scale);
  field("entry_window_fraction", sc.entry_window_fraction);
  field("retire_distance_m", sc.retire_distance_m, true);
  j += format("  },\n  \"detector\": {\n    \"mode\": \"%s\",\n", to_string(d.mode));
  field("car_recall", d.car_recall);
  field("car_precision", d.car_precision);
  field("pedestrian_recall", d.pedestrian_recall);
  field("pedestrian_precision", d.pedestrian_precision);
  field("cyclist_recall", d.cyclist_recall);
  field("cyclist_precision", d.cyclist_precision);
  field("pedestrian_as_cyclist", d.pedestrian_as_cyclist);
  field("cyclist_as_pedestrian", d.cyclist_as_pedestrian);
  field("partly_occluded_factor", d.partly_occluded_factor);
  field("largely_occluded_factor", d.largely_occluded_factor);
  field("truncated_factor", d.truncated_factor);
  field("small_factor", d.small_factor);
  field("small_height_px", d.small_height_px);
  field("box_jitter", d.box_jitter);
  field("true_logit_mean", d.true_logit_mean);
  field("true_logit_sigma", d.true_logit_sigma);
  field("false_logit_mean", d.false_logit_mean);
  field("false_logit_sigma", d.false_logit_sigma, true);
  j += "  },\n  \"agents\": [\n";
  const std::vector<Agent>& agents = traffic.agents();
  for (std::size_t i = 0; i < agents.size(); ++i) {
    const Agent& a = agents[i];
    j += format("    {\"track_id\": %d, \"type\": \"%s\", \"motion\": \"%s\", \"length\": %s, \"width\": %s, "
                "\"height\": %s, \"desired_speed_mps\": %s, \"birth_frame\": %d, \"death_frame\": %d}%s\n",
                a.track_id, kitti_type(a.cls), to_string(a.motion), json_number(a.length).c_str(),
                json_number(a.width).c_str(), json_number(a.height).c_str(), json_number(a.desired_speed).c_str(),
                a.birth_frame, a.death_frame, i + 1 < agents.size() ? "," : "");
  }
  j += "  ],\n";
  j += format("  \"summary\": {\"frames\": %d, \"points\": %llu, \"min_points\": %llu, \"max_points\": %llu, "
              "\"labels\": %llu, \"tracks_labelled\": %d, \"detections\": %llu}\n}\n",
              stats.frames, static_cast<unsigned long long>(stats.points),
              static_cast<unsigned long long>(stats.min_points), static_cast<unsigned long long>(stats.max_points),
              static_cast<unsigned long long>(stats.labels), stats.tracks_labelled,
              static_cast<unsigned long long>(stats.detections));
  return j;
}

bool write_drive(const SynthConfig& config, const std::string& out_dir, const ProgressFn& progress,
                 DriveStats& stats, std::string& error) {
  error = config.validate();
  if (!error.empty()) return false;
  namespace fs = std::filesystem;
  const fs::path root(out_dir);
  const fs::path velodyne = root / "velodyne" / config.sequence;
  const bool detections = config.detector.mode != DetectorConfig::Mode::none;
  std::error_code ec;
  for (const fs::path& dir : {velodyne, root / "label_02", root / "calib", root / "oxts"}) {
    fs::create_directories(dir, ec);
    if (ec) {
      error = "cannot create " + dir.string() + ": " + ec.message();
      return false;
    }
  }
  if (detections) {
    fs::create_directories(root / "detections" / "kitti_2d", ec);
    if (!ec) fs::create_directories(root / "detections" / "yolo_coco", ec);
    if (ec) {
      error = "cannot create " + (root / "detections").string() + ": " + ec.message();
      return false;
    }
  }
  stats = DriveStats{};
  OutputFiles files(stats, error);
  Generator generator(config);
  FrameOutput frame;
  std::string labels, oxts, kitti, coco;
  std::set<int> tracks;
  double previous_speed = config.scene.ego_speed_mps;
  for (int f = 0; f < config.frames; ++f) {
    generator.generate(frame);
    if (!files.write(velodyne / format("%06d.bin", f), velodyne_bytes(frame.sweep.points))) return false;
    const std::uint64_t n = frame.sweep.points.size();
    stats.points += n;
    stats.min_points = f == 0 ? n : std::min(stats.min_points, n);
    stats.max_points = std::max(stats.max_points, n);
    for (const GtObject& o : frame.objects) {
      labels += label_line(f, o);
      tracks.insert(o.track_id);
    }
    stats.labels += frame.objects.size();
    oxts += oxts_line(frame, previous_speed, config.scene.frame_period_s);
    previous_speed = frame.ego_speed_mps;
    for (const Detection& d : frame.detections) {
      kitti += kitti_detection_line(f, d);
      coco += coco_detection_line(f, d);
    }
    stats.detections += frame.detections.size();
    stats.frames = f + 1;
    if (progress) progress(f + 1, config.frames);
  }
  stats.tracks_labelled = static_cast<int>(tracks.size());
  const std::string txt = config.sequence + ".txt";
  if (!files.write(root / "label_02" / txt, labels)) return false;
  if (!files.write(root / "calib" / txt, KittiCalibration::tracking_0000().tracking_text())) return false;
  if (!files.write(root / "oxts" / txt, oxts)) return false;
  if (detections) {
    if (!files.write(root / "detections" / "kitti_2d" / txt, kitti)) return false;
    if (!files.write(root / "detections" / "yolo_coco" / txt, coco)) return false;
  }
  // scene.json is not part of the checksum it reports.
  const std::uint32_t crc = stats.crc32;
  const std::uint64_t bytes = stats.bytes;
  if (!files.write(root / "scene.json", scene_json(config, generator.traffic(), stats))) return false;
  stats.crc32 = crc;
  stats.bytes = bytes;
  return true;
}

}  // namespace otl::synth
