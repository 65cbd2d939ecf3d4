#include "otl/synth/detector.hpp"

#include <algorithm>
#include <cmath>

#include "otl/core/det_math.hpp"

namespace otl::synth {
namespace {

double round_to(double v, double step) noexcept { return std::floor(v / step + 0.5) * step; }

double sigmoid(double logit) noexcept { return 1.0 / (1.0 + det_exp(-logit)); }

double clamp(double v, double lo, double hi) noexcept { return v < lo ? lo : (v > hi ? hi : v); }

/// Rounds, clips to the image and keeps at least one pixel of width and height.
void finish_box(Detection& d) noexcept {
  const double w = kImageWidth - 1;
  const double h = kImageHeight - 1;
  d.x1 = round_to(clamp(d.x1, 0.0, w - 1.0), 0.01);
  d.y1 = round_to(clamp(d.y1, 0.0, h - 1.0), 0.01);
  d.x2 = round_to(clamp(d.x2, d.x1 + 1.0, w), 0.01);
  d.y2 = round_to(clamp(d.y2, d.y1 + 1.0, h), 0.01);
  d.score = round_to(clamp(d.score, 0.0001, 0.9999), 0.0001);
}

}  // namespace

const char* kitti_type(DetectedClass cls) noexcept {
  switch (cls) {
    case DetectedClass::car: return "Car";
    case DetectedClass::pedestrian: return "Pedestrian";
    case DetectedClass::cyclist: return "Cyclist";
  }
  return "DontCare";
}

int coco_id(DetectedClass cls) noexcept {
  switch (cls) {
    case DetectedClass::car: return 2;
    case DetectedClass::pedestrian: return 0;
    case DetectedClass::cyclist: return 1;
  }
  return -1;
}

DetectedClass detected_class_of(AgentClass cls) noexcept {
  switch (cls) {
    case AgentClass::pedestrian: return DetectedClass::pedestrian;
    case AgentClass::cyclist: return DetectedClass::cyclist;
    default: return DetectedClass::car;
  }
}

double Detector::recall(DetectedClass cls) const noexcept {
  if (config_.mode == DetectorConfig::Mode::perfect) return 1.0;
  switch (cls) {
    case DetectedClass::pedestrian: return config_.pedestrian_recall;
    case DetectedClass::cyclist: return config_.cyclist_recall;
    default: return config_.car_recall;
  }
}

double Detector::precision(DetectedClass cls) const noexcept {
  if (config_.mode == DetectorConfig::Mode::perfect) return 1.0;
  switch (cls) {
    case DetectedClass::pedestrian: return config_.pedestrian_precision;
    case DetectedClass::cyclist: return config_.cyclist_precision;
    default: return config_.car_precision;
  }
}

double Detector::detection_probability(const GtObject& object) const noexcept {
  if (config_.mode == DetectorConfig::Mode::none) return 0.0;
  double p = recall(detected_class_of(object.cls));
  if (config_.mode == DetectorConfig::Mode::perfect) return p;
  if (object.occlusion_level == 1) p *= config_.partly_occluded_factor;
  if (object.occlusion_level >= 2) p *= config_.largely_occluded_factor;
  if (object.truncation_level >= 1) p *= config_.truncated_factor;
  if (object.y2 - object.y1 < config_.small_height_px) p *= config_.small_factor;
  return p;
}

double Detector::class_probability(AgentClass cls, DetectedClass as) const noexcept {
  const DetectedClass own = detected_class_of(cls);
  if (config_.mode == DetectorConfig::Mode::perfect) return as == own ? 1.0 : 0.0;
  double swap = 0.0;
  if (cls == AgentClass::pedestrian) swap = config_.pedestrian_as_cyclist;
  if (cls == AgentClass::cyclist) swap = config_.cyclist_as_pedestrian;
  if (as == own) return 1.0 - swap;
  const bool other = (own == DetectedClass::pedestrian && as == DetectedClass::cyclist) ||
                     (own == DetectedClass::cyclist && as == DetectedClass::pedestrian);
  return other ? swap : 0.0;
}

Detection Detector::false_positive(DetectedClass cls, Pcg32& rng) const {
  // A box of the class's typical shape standing on the road plane somewhere in the image.
  struct Shape {
    double min_h, max_h, min_aspect, max_aspect, object_height_m;
  };
  static constexpr Shape kShapes[] = {{22.0, 130.0, 1.1, 2.4, 1.5}, {28.0, 150.0, 0.32, 0.5, 1.75},
                                      {28.0, 130.0, 0.55, 1.0, 1.7}};
  const Shape& shape = kShapes[static_cast<int>(cls)];
  const double h = shape.min_h + (shape.max_h - shape.min_h) * rng.uniform_double();
  const double w = h * (shape.min_aspect + (shape.max_aspect - shape.min_aspect) * rng.uniform_double());
  const double u = kImageWidth * rng.uniform_double();
  const double bottom = 172.854 + h * (1.73 / shape.object_height_m) * (0.8 + 0.4 * rng.uniform_double());
  Detection d;
  d.cls = cls;
  d.x1 = u - 0.5 * w;
  d.x2 = u + 0.5 * w;
  d.y1 = bottom - h;
  d.y2 = bottom;
  d.score = sigmoid(config_.false_logit_mean + config_.false_logit_sigma * rng.normal());
  d.source_track = -1;
  finish_box(d);
  return d;
}

void Detector::detect(const std::vector<GtObject>& objects, Pcg32& rng, std::vector<Detection>& out) const {
  out.clear();
  if (config_.mode == DetectorConfig::Mode::none) return;
  const bool perfect = config_.mode == DetectorConfig::Mode::perfect;
  constexpr DetectedClass kClasses[] = {DetectedClass::car, DetectedClass::pedestrian, DetectedClass::cyclist};
  double expected_true[3] = {0.0, 0.0, 0.0};
  for (const GtObject& object : objects) {
    const double p = detection_probability(object);
    for (DetectedClass c : kClasses) expected_true[static_cast<int>(c)] += p * class_probability(object.cls, c);
    // Always draw the same number of variates per object, so one object's fate does not
    // shift the random stream of the next.
    const double u_detect = rng.uniform_double();
    const double u_class = rng.uniform_double();
    const double n[5] = {rng.normal(), rng.normal(), rng.normal(), rng.normal(), rng.normal()};
    if (u_detect >= p) continue;
    Detection d;
    const DetectedClass own = detected_class_of(object.cls);
    d.cls = own;
    for (DetectedClass c : kClasses) {  // at most one other class has a non-zero probability
      if (c != own && u_class < class_probability(object.cls, c)) d.cls = c;
    }
    const double w = object.x2 - object.x1;
    const double h = object.y2 - object.y1;
    const double jitter = perfect ? 0.0 : config_.box_jitter;
    d.x1 = object.x1 + jitter * w * n[0];
    d.y1 = object.y1 + jitter * h * n[1];
    d.x2 = object.x2 + jitter * w * n[2];
    d.y2 = object.y2 + jitter * h * n[3];
    d.score = perfect ? 1.0 : sigmoid(config_.true_logit_mean + config_.true_logit_sigma * n[4]);
    d.source_track = object.track_id;
    finish_box(d);
    out.push_back(d);
  }
  if (perfect) return;
  for (DetectedClass c : kClasses) {
    const double pr = precision(c);
    // Pcg32::poisson takes lambda <= 64: a sum of Poisson draws is Poisson of the sum.
    double lambda = expected_true[static_cast<int>(c)] * (1.0 - pr) / pr;
    std::uint32_t count = 0;
    for (; lambda > Pcg32::kMaxPoissonLambda; lambda -= Pcg32::kMaxPoissonLambda) {
      count += rng.poisson(Pcg32::kMaxPoissonLambda);
    }
    if (lambda > 0.0) count += rng.poisson(lambda);
    for (std::uint32_t i = 0; i < count; ++i) out.push_back(false_positive(c, rng));
  }
}

}  // namespace otl::synth
