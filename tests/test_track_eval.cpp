// The KITTI-style 3D MOT evaluation of `otl track` (examples/otl/mot_eval.hpp) against
// hand-computed cases: box geometry (3D IoU of oriented boxes), the Hungarian assignment,
// CLEAR MOT counts with the devkit's ID-switch / fragmentation rule, every ignore rule, and
// the sAMOTA / AMOTA threshold sweep.
#include <catch2/catch.hpp>

#include <cmath>
#include <vector>

#include "mot_eval.hpp"

namespace mot = otl::cli::mot;
using otl::kitti::Label;
using otl::kitti::ObjectType;

namespace {

/// A camera-frame box: bottom centre (x, 1.5, z), h 1.5, w 2, l 4, heading ry; a 100 px high
/// image box at column x (so DontCare and height rules are off unless a test sets them).
Label box(int id, double x, double z, ObjectType type = ObjectType::car, double score = 1.0, double ry = 0.0) {
  Label l;
  l.track_id = id;
  l.type = type;
  l.location = Eigen::Vector3d(x, 1.5, z);
  l.dimensions = Eigen::Vector3d(1.5, 2.0, 4.0);
  l.rotation_y = ry;
  l.box2 = otl::Box2{static_cast<float>(600.0 + 10.0 * x), 100.0F, static_cast<float>(650.0 + 10.0 * x), 200.0F};
  l.score = static_cast<float>(score);
  l.has_score = true;
  return l;
}

mot::FrameRecords frame(int f, std::vector<Label> truth, std::vector<Label> outputs) {
  mot::FrameRecords r;
  r.frame = f;
  r.truth = std::move(truth);
  r.outputs = std::move(outputs);
  return r;
}

}  // namespace

TEST_CASE("3D IoU of oriented boxes and the centre distance, by hand", "[track][eval]") {
  const Label a = box(1, 0.0, 10.0);
  CHECK(mot::iou_3d(a, a) == Approx(1.0));
  // 2 m along the length: bird's-eye overlap 2 x 2 = 4 m^2 of 8, volume 6 of 12 each: 6 / 18.
  CHECK(mot::iou_3d(a, box(2, 2.0, 10.0)) == Approx(1.0 / 3.0));
  // Half the height higher (camera y down): the same 1 / 3.
  Label up = a;
  up.location.y() -= 0.75;
  CHECK(mot::iou_3d(a, up) == Approx(1.0 / 3.0));
  // Turned by 90 degrees about its centre: a 2 x 2 cross section, again 1 / 3.
  CHECK(mot::iou_3d(a, box(3, 0.0, 10.0, ObjectType::car, 1.0, M_PI / 2.0)) == Approx(1.0 / 3.0));
  // Turned by pi: the same box.
  CHECK(mot::iou_3d(a, box(3, 0.0, 10.0, ObjectType::car, 1.0, M_PI)) == Approx(1.0));
  // Two unit cubes, one turned by 45 degrees: the octagon 2 (sqrt 2 - 1), IoU = sqrt 2 / 2.
  Label c = a;
  c.dimensions = Eigen::Vector3d(1.0, 1.0, 1.0);
  Label d = c;
  d.rotation_y = M_PI / 4.0;
  CHECK(mot::iou_3d(c, d) == Approx(std::sqrt(2.0) / 2.0).epsilon(1e-9));
  CHECK(mot::iou_3d(a, box(4, 10.0, 10.0)) == 0.0);
  CHECK(mot::centre_distance(a, box(5, 3.0, 14.0)) == Approx(5.0));
}

TEST_CASE("Hungarian assignment: minimum total cost, rectangular both ways", "[track][eval]") {
  std::vector<int> as;
  mot::hungarian({4, 1, 3, 2, 0, 5, 3, 2, 2}, 3, 3, as);  // optimum 1 + 2 + 2
  CHECK(as == std::vector<int>{1, 0, 2});
  mot::hungarian({5, 1, 9, 2, 8, 3}, 2, 3, as);  // rows 0 -> 1, 1 -> 0: 1 + 2
  CHECK(as == std::vector<int>{1, 0});
  // 3 rows, 2 columns [[5, 2], [1, 8], [3, 9]]: row 0 -> 1 (2) and row 1 -> 0 (1), row 2 left out.
  mot::hungarian({5, 2, 1, 8, 3, 9}, 3, 2, as);
  CHECK(as == std::vector<int>{1, 0, -1});
  // Gated pairs cost 1e9: the assignment keeps as many real pairs as possible.
  mot::hungarian({0.1, 1e9, 0.2, 0.3}, 2, 2, as);
  CHECK(as == std::vector<int>{0, 1});
  mot::hungarian({}, 0, 3, as);
  CHECK(as.empty());
}

TEST_CASE("CLEAR MOT counts, devkit ID switches and fragmentations on a hand-made sequence", "[track][eval]") {
  // GT 1 at x 0, GT 2 at x 8, frames 0..4.  Output 10 follows GT 1 until output 11 takes it
  // over at frame 2; output 20 follows GT 2 but misses frame 1; output 30 is a false positive.
  std::vector<mot::FrameRecords> seq;
  for (int f = 0; f < 5; ++f) {
    std::vector<Label> out = {box(f < 2 ? 10 : 11, 0.0, 10.0)};
    if (f != 1) out.push_back(box(20, 8.0, 20.0));
    if (f == 3) out.push_back(box(30, -10.0, 10.0));
    seq.push_back(frame(f, {box(1, 0.0, 10.0), box(2, 8.0, 20.0)}, out));
  }
  const mot::ClearMot m = mot::evaluate(seq, mot::EvalOptions{});
  CHECK(m.gt == 10);
  CHECK(m.tp == 9);
  CHECK(m.fn == 1);
  CHECK(m.fp == 1);
  // GT 1: 10 10 11 11 11 -> one switch, one fragmentation (at frame 2).  GT 2: 20 - 20 20 20
  // -> no switch (same id), one fragmentation (resumed at frame 2).
  CHECK(m.id_switches == 1);
  CHECK(m.fragmentations == 2);
  CHECK(m.mismatches == 1);
  CHECK(m.mota() == Approx(1.0 - 3.0 / 10.0));
  CHECK(m.motp() == Approx(1.0));
  CHECK(m.mostly_tracked == 1);  // GT 1: 5 / 5
  CHECK(m.partly_tracked == 1);  // GT 2: 4 / 5 is not > 0.8
  CHECK(m.mostly_lost == 0);
  CHECK(m.trajectories == 2);
  CHECK(m.output_ids == 4);
}

TEST_CASE("The devkit's ID switch needs the frame before tracked, CLEAR MOT mismatches do not", "[track][eval]") {
  // GT 1: output 10, a missed frame, output 11.
  std::vector<mot::FrameRecords> seq = {frame(0, {box(1, 0.0, 10.0)}, {box(10, 0.0, 10.0)}),
                                        frame(1, {box(1, 0.0, 10.0)}, {}),
                                        frame(2, {box(1, 0.0, 10.0)}, {box(11, 0.0, 10.0)})};
  const mot::ClearMot m = mot::evaluate(seq, mot::EvalOptions{});
  CHECK(m.id_switches == 0);
  CHECK(m.fragmentations == 1);
  CHECK(m.mismatches == 1);
  CHECK(m.fn == 1);
  CHECK(m.mota() == Approx(1.0 - 1.0 / 3.0));
}

TEST_CASE("Ignore rules: Van, truncation, occlusion, DontCare, minimum height, other classes", "[track][eval]") {
  Label van = box(2, 8.0, 20.0, ObjectType::van);
  Label truncated = box(3, -8.0, 15.0);
  truncated.truncated = 1.0F;
  Label occluded = box(4, 16.0, 30.0);
  occluded.occluded = 3;
  Label dont_care;
  dont_care.type = ObjectType::dont_care;
  dont_care.box2 = otl::Box2{0.0F, 0.0F, 400.0F, 400.0F};
  Label low = box(13, 30.0, 40.0);  // unmatched, 20 px high
  low.box2.y2 = low.box2.y1 + 20.0F;
  Label in_dont_care = box(14, -30.0, 40.0);  // unmatched, its image box inside the DontCare area
  in_dont_care.box2 = otl::Box2{100.0F, 100.0F, 200.0F, 300.0F};
  const std::vector<mot::FrameRecords> seq = {
      frame(0, {box(1, 0.0, 10.0), van, truncated, occluded, dont_care},
            {box(11, 0.0, 10.0), box(12, 8.0, 20.0), low, in_dont_care, box(15, 0.0, 10.0, ObjectType::pedestrian),
             box(16, 0.0, 60.0), box(17, -40.0, 60.0, ObjectType::van)})};
  mot::EvalOptions o;
  mot::ClearMot m = mot::evaluate(seq, o);
  CHECK(m.gt == 1);
  CHECK(m.tp == 1);
  CHECK(m.fn == 0);
  CHECK(m.fp == 1);               // output 16 only
  CHECK(m.ignored_gt == 3);       // the van (matched by 12), the truncated and the occluded car
  CHECK(m.ignored_outputs == 4);  // 12 (on the van), 13 (low), 14 (DontCare), 17 (an unmatched van)
  CHECK(m.outputs == 6);          // the pedestrian output is not loaded for car
  CHECK(m.mota() == Approx(0.0));
  o.dont_care = false;
  m = mot::evaluate(seq, o);
  CHECK(m.fp == 2);
  CHECK(m.mota() == Approx(-1.0));
  o.max_truncation = 1;  // the truncated car is now evaluated: a miss
  o.max_occlusion = 3;   // and the occluded one
  m = mot::evaluate(seq, o);
  CHECK(m.gt == 3);
  CHECK(m.fn == 2);
}

TEST_CASE("IoU threshold and centre-distance matching select different pairs", "[track][eval]") {
  // The output is 1.5 m off along the box length: bird's-eye overlap 2.5 x 2 of 8: IoU 5 / 11.
  const std::vector<mot::FrameRecords> seq = {frame(0, {box(1, 0.0, 10.0)}, {box(10, 1.5, 10.0)})};
  mot::EvalOptions o;
  o.min_iou = 0.25;
  CHECK(mot::evaluate(seq, o).tp == 1);
  CHECK(mot::evaluate(seq, o).motp() == Approx(5.0 / 11.0));
  o.min_iou = 0.7;
  CHECK(mot::evaluate(seq, o).tp == 0);
  CHECK(mot::evaluate(seq, o).fp == 1);
  o.matching = mot::Matching::centre_distance;
  o.max_distance_m = 2.0;
  CHECK(mot::evaluate(seq, o).tp == 1);
  CHECK(mot::evaluate(seq, o).motp() == Approx(1.5));
  o.max_distance_m = 1.0;
  CHECK(mot::evaluate(seq, o).tp == 0);
}

TEST_CASE("sAMOTA, AMOTA and the best MOTA over the score sweep, by hand", "[track][eval]") {
  // Four cars found by tracks scored 4, 3, 2, 1 and a false positive scored 2.5.
  std::vector<Label> truth, out;
  for (int i = 0; i < 4; ++i) {
    truth.push_back(box(i + 1, 8.0 * i, 20.0));
    out.push_back(box(10 + i, 8.0 * i, 20.0, ObjectType::car, 4.0 - i));
  }
  out.push_back(box(20, -20.0, 40.0, ObjectType::car, 2.5));
  const std::vector<mot::FrameRecords> seq = {frame(0, truth, out)};

  std::vector<double> thresholds, recalls;
  mot::sweep_thresholds({1.0, 3.0, 4.0, 2.0}, 4, 4, thresholds, recalls);
  CHECK(thresholds == std::vector<double>{4.0, 3.0, 2.0, 1.0});
  CHECK(recalls == std::vector<double>{0.25, 0.5, 0.75, 1.0});

  const mot::Sweep s = mot::evaluate_sweep(seq, mot::EvalOptions{}, 4);
  REQUIRE(s.points.size() == 4);
  // r = 1/4: score >= 4: TP 1, FN 3: MOTA 1/4, sMOTA 1 - (3 - 3/4 * 4) / (1/4 * 4) = 1.
  CHECK(s.points[0].counts.mota() == Approx(0.25));
  CHECK(s.points[0].counts.smota() == Approx(1.0));
  // r = 1/2: TP 2, FN 2: MOTA 1/2, sMOTA 1.
  CHECK(s.points[1].counts.smota() == Approx(1.0));
  // r = 3/4: score >= 2 keeps the false positive too: TP 3, FN 1, FP 1: MOTA 1/2, sMOTA 2/3.
  CHECK(s.points[2].counts.mota() == Approx(0.5));
  CHECK(s.points[2].counts.smota() == Approx(2.0 / 3.0));
  // r = 1: everything: MOTA 3/4 = sMOTA.
  CHECK(s.points[3].counts.smota() == Approx(0.75));
  CHECK(s.samota == Approx((1.0 + 1.0 + 2.0 / 3.0 + 0.75) / 4.0));
  CHECK(s.amota == Approx((0.25 + 0.5 + 0.5 + 0.75) / 4.0));
  CHECK(s.amotp == Approx(1.0));
  CHECK(s.best_threshold == Approx(1.0));
  CHECK(s.best.mota() == Approx(0.75));
  CHECK(s.all.mota() == Approx(0.75));

  // Without the last car no threshold reaches recall 1: that step counts 0.
  std::vector<Label> three(out.begin() + 0, out.begin() + 3);
  three.push_back(out[4]);
  const mot::Sweep t = mot::evaluate_sweep({frame(0, truth, three)}, mot::EvalOptions{}, 4);
  REQUIRE(t.points.size() == 3);
  CHECK(t.samota == Approx((1.0 + 1.0 + 2.0 / 3.0) / 4.0));
}

TEST_CASE("A track's score is its mean over the sequence, the threshold removes whole tracks", "[track][eval]") {
  // Output 10 scored 3 then 1 (mean 2) on GT 1; output 11 scored 2.5 once on GT 2.
  const std::vector<mot::FrameRecords> seq = {
      frame(0, {box(1, 0.0, 10.0), box(2, 8.0, 20.0)}, {box(10, 0.0, 10.0, ObjectType::car, 3.0)}),
      frame(1, {box(1, 0.0, 10.0), box(2, 8.0, 20.0)},
            {box(10, 0.0, 10.0, ObjectType::car, 1.0), box(11, 8.0, 20.0, ObjectType::car, 2.5)})};
  mot::EvalOptions o;
  o.score_threshold = 2.2;  // keeps 11 only
  mot::ClearMot m = mot::evaluate(seq, o);
  CHECK(m.tp == 1);
  CHECK(m.fn == 3);
  o.score_threshold = 2.0;  // keeps both
  m = mot::evaluate(seq, o);
  CHECK(m.tp == 3);
  CHECK(m.tp_scores == std::vector<double>{2.0, 2.0, 2.5});
}
