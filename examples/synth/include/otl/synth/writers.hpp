#pragma once
// Writers for the KITTI tracking layout (under the output directory DIR):
//   velodyne/<seq>/NNNNNN.bin           float32 LE x y z reflectance per point
//   label_02/<seq>.txt                  frame track type trunc occ alpha x1 y1 x2 y2 h w l x y z ry
//   calib/<seq>.txt                     tracking layout (P0:..P3:, R_rect, Tr_velo_cam, Tr_imu_velo)
//   oxts/<seq>.txt                      30 OXTS values a frame
//   detections/kitti_2d/<seq>.txt       KITTI tracking results: frame -1 type -1 -1 -10 x1 y1 x2 y2
//                                       -1 -1 -1 -1000 -1000 -1000 -10 score
//   detections/yolo_coco/<seq>.txt      YOLOv8 comma format: frame,-1,x1,y1,x2,y2,score,coco_class
//   scene.json                          seed, every parameter, the agents and a summary
// Text is printed with fixed precision, so equal inputs give equal bytes.

#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "otl/synth/generator.hpp"

namespace otl::synth {

/// Bytes of one velodyne .bin file.
std::string velodyne_bytes(const std::vector<PointXYZI>& points);
std::string label_line(int frame, const GtObject& object);
/// OXTS line of the IMU for this frame; acceleration from the previous frame's speed.
std::string oxts_line(const FrameOutput& frame, double previous_speed_mps, double period_s);
std::string kitti_detection_line(int frame, const Detection& detection);
std::string coco_detection_line(int frame, const Detection& detection);

/// Summary of a written drive (also in scene.json).
struct DriveStats {
  int frames = 0;
  std::uint64_t points = 0;
  std::uint64_t min_points = 0, max_points = 0;
  std::uint64_t labels = 0;
  std::uint64_t detections = 0;
  std::uint64_t bytes = 0;
  std::uint32_t crc32 = 0;  ///< CRC-32 over every file written, in write order
  int tracks_labelled = 0;
};

/// scene.json text.
std::string scene_json(const SynthConfig& config, const Traffic& traffic, const DriveStats& stats);

/// Called after each frame with (frames done, frames total).
using ProgressFn = std::function<void(int, int)>;

/// Generates and writes a whole drive.  False with a message on a bad config or an I/O error.
bool write_drive(const SynthConfig& config, const std::string& out_dir, const ProgressFn& progress,
                 DriveStats& stats, std::string& error);

}  // namespace otl::synth
