// Simulated detector: over many frames, recall, precision, confusion and scores match the
// configuration within binomial tolerances (4 sigma); perfect and none modes.
#include <catch2/catch.hpp>

#include <cmath>
#include <map>

#include "otl/synth/detector.hpp"
#include "otl/synth/generator.hpp"

using namespace otl::synth;

namespace {

GtObject object(AgentClass cls, int track, double x1, double height, int occlusion = 0, int truncation = 0) {
  GtObject o;
  o.cls = cls;
  o.track_id = track;
  o.x1 = x1;
  o.x2 = x1 + height * (cls == AgentClass::car ? 1.6 : 0.5);
  o.y1 = 120.0;
  o.y2 = 120.0 + height;
  o.occlusion_level = occlusion;
  o.truncation_level = truncation;
  return o;
}

/// Binomial tolerance: 4 standard deviations of a proportion p over n trials.
double tolerance(double p, double n) { return 4.0 * std::sqrt(p * (1.0 - p) / n) + 1e-9; }

struct Counts {
  double gt = 0, detected = 0, as_other = 0;
};

}  // namespace

TEST_CASE("recall, confusion and precision match the configured rates", "[synth][detector]") {
  DetectorConfig config;  // paper defaults
  Detector detector(config);
  std::map<AgentClass, Counts> counts;
  std::map<DetectedClass, double> true_dets, all_dets;
  double tp_score = 0.0, fp_score = 0.0, tp_n = 0.0, fp_n = 0.0, tp_above_half = 0.0;
  const int frames = 6000;
  for (int f = 0; f < frames; ++f) {
    std::vector<GtObject> objects = {object(AgentClass::car, 1, 100.0, 60.0),
                                     object(AgentClass::van, 2, 400.0, 70.0),
                                     object(AgentClass::pedestrian, 3, 700.0, 80.0),
                                     object(AgentClass::cyclist, 4, 900.0, 70.0)};
    otl::Pcg32 rng(42, static_cast<std::uint64_t>(f));
    std::vector<Detection> dets;
    detector.detect(objects, rng, dets);
    for (const GtObject& o : objects) counts[o.cls].gt += 1;
    for (const Detection& d : dets) {
      all_dets[d.cls] += 1;
      if (d.source_track < 0) {
        fp_score += d.score;
        fp_n += 1;
        continue;
      }
      true_dets[d.cls] += 1;
      tp_score += d.score;
      tp_n += 1;
      tp_above_half += d.score > 0.5 ? 1 : 0;
      const GtObject& o = objects[static_cast<std::size_t>(d.source_track - 1)];
      counts[o.cls].detected += 1;
      if (d.cls != detected_class_of(o.cls)) counts[o.cls].as_other += 1;
      // Jittered box stays close to the truth (4 % of the size per edge).
      CHECK(std::fabs(d.x1 - o.x1) < 0.3 * (o.x2 - o.x1) + 1.0);
    }
  }
  const double n = frames;
  CHECK(counts[AgentClass::car].detected / n == Approx(config.car_recall).margin(tolerance(config.car_recall, n)));
  CHECK(counts[AgentClass::van].detected / n == Approx(config.car_recall).margin(tolerance(config.car_recall, n)));
  CHECK(counts[AgentClass::pedestrian].detected / n ==
        Approx(config.pedestrian_recall).margin(tolerance(config.pedestrian_recall, n)));
  CHECK(counts[AgentClass::cyclist].detected / n ==
        Approx(config.cyclist_recall).margin(tolerance(config.cyclist_recall, n)));
  const Counts& ped = counts[AgentClass::pedestrian];
  const Counts& cyc = counts[AgentClass::cyclist];
  CHECK(ped.as_other / ped.detected ==
        Approx(config.pedestrian_as_cyclist).margin(tolerance(config.pedestrian_as_cyclist, ped.detected)));
  CHECK(cyc.as_other / cyc.detected ==
        Approx(config.cyclist_as_pedestrian).margin(tolerance(config.cyclist_as_pedestrian, cyc.detected)));
  CHECK(counts[AgentClass::car].as_other == 0);
  // Precision = from-GT detections / all detections of the output class.
  const double car_p = true_dets[DetectedClass::car] / all_dets[DetectedClass::car];
  const double ped_p = true_dets[DetectedClass::pedestrian] / all_dets[DetectedClass::pedestrian];
  const double cyc_p = true_dets[DetectedClass::cyclist] / all_dets[DetectedClass::cyclist];
  CHECK(car_p == Approx(config.car_precision).margin(tolerance(config.car_precision, all_dets[DetectedClass::car])));
  CHECK(ped_p == Approx(config.pedestrian_precision)
                     .margin(tolerance(config.pedestrian_precision, all_dets[DetectedClass::pedestrian])));
  CHECK(cyc_p == Approx(config.cyclist_precision)
                     .margin(tolerance(config.cyclist_precision, all_dets[DetectedClass::cyclist])));
  // Scores: true detections mostly above the pipeline's 0.5 threshold, false ones lower.
  CHECK(tp_score / tp_n > fp_score / fp_n + 0.2);
  CHECK(tp_above_half / tp_n == Approx(0.986).margin(0.01));  // P(N(2.2, 1) > 0)
}

TEST_CASE("difficulty lowers recall by the configured factors", "[synth][detector]") {
  DetectorConfig config;
  Detector detector(config);
  const GtObject easy = object(AgentClass::car, 1, 100.0, 60.0);
  const GtObject partly = object(AgentClass::car, 1, 100.0, 60.0, 1);
  const GtObject largely_truncated_small = object(AgentClass::car, 1, 100.0, 20.0, 2, 1);
  CHECK(detector.detection_probability(easy) == Approx(config.car_recall));
  CHECK(detector.detection_probability(partly) == Approx(config.car_recall * config.partly_occluded_factor));
  CHECK(detector.detection_probability(largely_truncated_small) ==
        Approx(config.car_recall * config.largely_occluded_factor * config.truncated_factor * config.small_factor));
  // And the measured rate follows the factor.
  double detected = 0.0;
  const int n = 8000;
  for (int f = 0; f < n; ++f) {
    otl::Pcg32 rng(3, static_cast<std::uint64_t>(f));
    std::vector<Detection> dets;
    detector.detect({partly}, rng, dets);
    for (const Detection& d : dets) detected += d.source_track == 1 ? 1 : 0;
  }
  const double p = config.car_recall * config.partly_occluded_factor;
  CHECK(detected / n == Approx(p).margin(tolerance(p, n)));
}

TEST_CASE("perfect detector reports every object exactly, none reports nothing", "[synth][detector]") {
  DetectorConfig config;
  config.mode = DetectorConfig::Mode::perfect;
  Detector perfect(config);
  std::vector<GtObject> objects = {object(AgentClass::car, 1, 100.0, 60.0, 2, 1),
                                   object(AgentClass::pedestrian, 2, 700.0, 15.0),
                                   object(AgentClass::cyclist, 3, 900.0, 70.0)};
  otl::Pcg32 rng(1);
  std::vector<Detection> dets;
  perfect.detect(objects, rng, dets);
  REQUIRE(dets.size() == 3);
  for (std::size_t i = 0; i < 3; ++i) {
    CHECK(dets[i].source_track == objects[i].track_id);
    CHECK(dets[i].cls == detected_class_of(objects[i].cls));
    CHECK(dets[i].x1 == Approx(objects[i].x1).margin(0.005));
    CHECK(dets[i].y2 == Approx(objects[i].y2).margin(0.005));
  }
  config.mode = DetectorConfig::Mode::none;
  Detector none(config);
  none.detect(objects, rng, dets);
  CHECK(dets.empty());
}

TEST_CASE("on generated drives the detection count follows the per-object probabilities", "[synth][detector][slow]") {
  SynthConfig config;
  config.frames = 80;
  config.sensor.azimuth_step_deg = 1.0;
  config.scene.cars = 20;
  config.scene.pedestrians = 20;
  config.scene.cyclists = 10;
  Generator generator(config);
  Detector detector(config.detector);
  FrameOutput frame;
  double expected = 0.0, variance = 0.0, detected = 0.0, boxes_inside = 0.0;
  for (int f = 0; f < config.frames; ++f) {
    generator.generate(frame);
    for (const GtObject& o : frame.objects) {
      const double p = detector.detection_probability(o);
      expected += p;
      variance += p * (1.0 - p);
    }
    for (const Detection& d : frame.detections) {
      if (d.source_track < 0) continue;
      detected += 1;
      boxes_inside += (d.x1 >= 0 && d.x2 <= kImageWidth - 1 && d.y1 >= 0 && d.y2 <= kImageHeight - 1) ? 1 : 0;
    }
  }
  REQUIRE(expected > 100.0);
  CHECK(std::fabs(detected - expected) < 4.0 * std::sqrt(variance));
  CHECK(boxes_inside == detected);
}

TEST_CASE("false-positive rates above the Poisson sampler's lambda cap are not truncated", "[synth][detector]") {
  DetectorConfig config;
  config.pedestrian_precision = 0.05;  // lambda = 100 x 0.719 x 19 = 1366 a frame, over the cap of 64
  Detector detector(config);
  std::vector<GtObject> objects;
  for (int i = 0; i < 100; ++i) objects.push_back(object(AgentClass::pedestrian, i + 1, 5.0 * i, 80.0));
  double expected_true = 0.0;
  for (const GtObject& o : objects) {
    expected_true += detector.detection_probability(o) * detector.class_probability(o.cls, DetectedClass::pedestrian);
  }
  const double lambda = expected_true * (1.0 - 0.05) / 0.05;
  REQUIRE(lambda > 10.0 * otl::Pcg32::kMaxPoissonLambda);
  double false_positives = 0.0;
  const int frames = 200;
  for (int f = 0; f < frames; ++f) {
    otl::Pcg32 rng(9, static_cast<std::uint64_t>(f));
    std::vector<Detection> dets;
    detector.detect(objects, rng, dets);
    for (const Detection& d : dets) false_positives += (d.source_track < 0 && d.cls == DetectedClass::pedestrian) ? 1 : 0;
  }
  CHECK(false_positives / frames == Approx(lambda).margin(4.0 * std::sqrt(lambda / frames)));
}
