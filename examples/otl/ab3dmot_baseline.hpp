#pragma once
// Baseline for `otl track --tracker ab3dmot`: the AB3DMOT algorithm (Weng, Wang, Held, Kitani,
// "3D Multi-Object Tracking: A Baseline and New Evaluation Metrics", IROS 2020) written
// independently from the paper and the documented defaults of its KITTI PointRCNN Car
// configuration, so that otl's tracker can be compared with it on the same frames, the same
// detections and the same evaluator.  Host code (double precision, std::vector); it is a
// measuring stick, not an ECU component.  docs/design/track.md, "Baseline: AB3DMOT", gives
// every equation and parameter.
//
// Per frame: every track's 3D Kalman filter (state x, y, z, theta, l, w, h, vx, vy, vz;
// constant velocity, one step per frame) is predicted; detections and predictions are paired
// by the Hungarian method on the affinity GIoU-3D, a pair needing affinity >= giou_threshold;
// a matched track's heading is turned by pi when it is more than 90 deg from the detection's
// (and unwrapped next to it) before the Kalman update; every unmatched detection starts a
// track; a track is output while time_since_update < max_age and (hits >= min_hits or the
// tracker has run at most min_hits frames); it dies at time_since_update >= max_age.

#include <cstdint>
#include <vector>

#include <Eigen/Core>

#include "otl/core/geometry.hpp"

namespace otl::cli::ab3dmot {

struct Config {
  double giou_threshold = -0.2;  ///< a pair needs GIoU-3D >= this (AB3DMOT KITTI PointRCNN Car)
  int min_hits = 3;              ///< associations before a track is output
  int max_age = 2;               ///< frames without association before a track dies
  double initial_var = 10.0;           ///< P0 of x, y, z, theta, l, w, h
  double initial_velocity_var = 1e4;   ///< P0 of vx, vy, vz (unobserved at birth)
  double process_var = 1.0;            ///< Q of x .. h
  double process_velocity_var = 0.01;  ///< Q of vx, vy, vz
  double measurement_var = 1.0;        ///< R (identity)
};

/// A detection in the tracking frame (z up; box centre is the geometric centre).
struct Detection {
  otl::Box3 box;
  float score = 0.0F;
};

struct Output {
  std::uint32_t id = 0;
  otl::Box3 box;        ///< filtered box, tracking frame
  float score = 0.0F;   ///< score of the last associated detection
};

/// Generalised IoU of two 3D boxes (z up): I / U - (C - U) / C with C the volume of the
/// smallest enclosing shape (convex hull of both bird's-eye rectangles x the union of the
/// vertical extents).  In [-1, 1].
double giou_3d(const otl::Box3& a, const otl::Box3& b) noexcept;

class Tracker {
 public:
  explicit Tracker(const Config& config = Config()) : config_(config) {}
  /// One frame (call once per frame, also with no detections); outputs replaced.
  void step(const std::vector<Detection>& detections, std::vector<Output>& outputs);
  std::size_t live_tracks() const noexcept { return tracks_.size(); }

 private:
  using State = Eigen::Matrix<double, 10, 1>;  ///< x, y, z (box bottom), theta, l, w, h, vx, vy, vz
  using Covariance = Eigen::Matrix<double, 10, 10>;
  struct Track {
    State x;
    Covariance p;
    std::uint32_t id = 0;
    int hits = 1;
    int time_since_update = 0;
    float score = 0.0F;
  };
  Track birth(const Detection& d);
  void predict(Track& t) const;
  void update(Track& t, const Detection& d) const;
  static otl::Box3 box_of(const State& x) noexcept;

  Config config_;
  std::vector<Track> tracks_;
  std::uint32_t next_id_ = 1;
  int frame_count_ = 0;
};

}  // namespace otl::cli::ab3dmot
