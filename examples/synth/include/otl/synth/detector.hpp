#pragma once
// Simulated 2D camera detector (the stand-in for the paper's EfficientDet-D2).
//
// Per ground-truth object: detected with probability recall(class) x difficulty factors
// (occlusion, truncation, small boxes); a detected pedestrian is reported as a cyclist
// with pedestrian_as_cyclist (and the reverse); vans are reported as cars.  Each edge of
// the box moves by N(0, box_jitter x size).  False positives of output class c arrive as
// Poisson(lambda_c) per frame with lambda_c = E[true detections of c this frame] x
// (1 - precision_c) / precision_c, so that true / all = precision_c over many frames.
// Scores: sigmoid(N(mean, sigma)) of a logit, high for true and low for false detections.

#include <cstdint>
#include <vector>

#include "otl/core/random.hpp"
#include "otl/synth/camera.hpp"
#include "otl/synth/config.hpp"

namespace otl::synth {

/// The detector's three output classes (KITTI names Car / Pedestrian / Cyclist).
enum class DetectedClass : std::uint8_t { car, pedestrian, cyclist };
const char* kitti_type(DetectedClass cls) noexcept;
/// COCO id as YOLOv8 writes it: 2 car, 0 person, 1 bicycle.
int coco_id(DetectedClass cls) noexcept;
/// The class an agent is when correctly detected (van -> car).
DetectedClass detected_class_of(AgentClass cls) noexcept;

struct Detection {
  DetectedClass cls = DetectedClass::car;
  double x1 = 0.0, y1 = 0.0, x2 = 0.0, y2 = 0.0;  ///< pixels, rounded to 0.01
  double score = 0.0;                             ///< (0, 1), rounded to 0.0001
  int source_track = -1;  ///< the GT track it detects; -1: false positive
};

class Detector {
 public:
  explicit Detector(const DetectorConfig& config) : config_(config) {}

  /// Probability that this object gets a detection (of any class).
  double detection_probability(const GtObject& object) const noexcept;
  /// P(reported as `as` | detected), for an object of class `cls`.
  double class_probability(AgentClass cls, DetectedClass as) const noexcept;

  /// Detections for one frame's ground truth (appended to out after out.clear()).
  void detect(const std::vector<GtObject>& objects, Pcg32& rng, std::vector<Detection>& out) const;

 private:
  double recall(DetectedClass cls) const noexcept;
  double precision(DetectedClass cls) const noexcept;
  Detection false_positive(DetectedClass cls, Pcg32& rng) const;

  DetectorConfig config_;
};

}  // namespace otl::synth
