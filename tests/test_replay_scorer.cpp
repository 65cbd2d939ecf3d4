// The replay's pseudo-label scorer: a frame's clusters settled once no sample can name them
// any more give the same quality as keeping every cluster of the drive, the scorer then holds
// only the open frames, and a sample that names a settled frame is counted, not scored.

#include <catch2/catch.hpp>

#include <cstdint>
#include <vector>

#include "otl/core/arena.hpp"
#include "otl/replay/evaluation.hpp"

using otl::kitti::ClusterTruth;
using otl::label::SampleBatch;
using otl::label::SampleInfo;
using otl::replay::PseudoLabelScorer;

namespace {

ClusterTruth truth_of(std::int32_t class_id) {
  ClusterTruth t;
  t.class_id = class_id;
  t.label = class_id < 0 ? -1 : 0;
  return t;
}

/// A batch of samples (frame, cluster, label); features are one 0.
struct Batch {
  std::vector<unsigned char> storage = std::vector<unsigned char>(SampleBatch::required_bytes(16, 1) + 64);
  otl::Arena arena{storage.data(), storage.size()};
  SampleBatch batch;
  Batch() { REQUIRE(batch.init(arena, 16, 1) == otl::Status::ok); }
  SampleBatch& of(const std::vector<SampleInfo>& samples) {
    batch.clear();
    const float zero = 0.0F;
    for (const SampleInfo& s : samples) REQUIRE(batch.push(s, otl::Span<const float>(&zero, 1)) == otl::Status::ok);
    return batch;
  }
};

SampleInfo sample(std::uint32_t frame, std::uint32_t cluster, std::int32_t label) {
  SampleInfo s;
  s.frame = frame;
  s.cluster = cluster;
  s.label = label;
  return s;
}

}  // namespace

TEST_CASE("pseudo-label scorer: settled frames score as if kept, and the scorer holds only open frames",
          "[replay][scorer]") {
  PseudoLabelScorer kept;     // every cluster of the drive
  PseudoLabelScorer settled;  // frames settled as the replay does
  Batch b;
  std::size_t most_open = 0;
  // 50 frames of a car (cluster 0), background (1), an ignored object (2) and a pedestrian (3);
  // the car's samples come 3 frames late (a pending window), the pedestrian is never labelled.
  for (std::uint32_t f = 0; f < 50; ++f) {
    ClusterTruth ignored = truth_of(-1);
    ignored.ignored_object = true;
    const std::vector<ClusterTruth> truths{truth_of(0), truth_of(-1), ignored, truth_of(1)};
    std::vector<SampleInfo> samples;
    if (f >= 3) samples.push_back(sample(f - 3, 0, 0));
    if (f % 5 == 0) samples.push_back(sample(f, 1, 2));  // a label on background
    if (f % 7 == 0) samples.push_back(sample(f, 2, 0));  // on the ignored object: no truth
    for (PseudoLabelScorer* s : {&kept, &settled}) {
      s->add_frame(f, truths);
      s->add_samples(b.of(samples));
    }
    std::uint32_t truth = 0;
    if (f >= 3) CHECK(settled.truth(f - 3, 0, truth));  // the late sample's truth is still known
    settled.settle_before(f - std::min<std::uint32_t>(f, 2));  // the oldest frame still pending: f - 2
    most_open = std::max(most_open, settled.open_clusters());
  }
  CHECK(settled.late_samples() == 0);
  CHECK(settled.samples_without_truth() == kept.samples_without_truth());
  CHECK(settled.quality().matrix().rows() == kept.quality().matrix().rows());
  CHECK(most_open <= 3 * 3);  // 3 open frames of 3 clusters with truth, whatever the drive's length
  CHECK(kept.open_clusters() == 50 * 3);
  // Settling everything changes nothing either; settling backwards is a no-op.
  settled.settle_before(1000);
  settled.settle_before(10);
  CHECK(settled.open_clusters() == 0);
  CHECK(settled.quality().matrix().rows() == kept.quality().matrix().rows());
}

TEST_CASE("pseudo-label scorer: a sample of a settled frame is counted late, never scored silently",
          "[replay][scorer]") {
  PseudoLabelScorer scorer;
  Batch b;
  scorer.add_frame(4, {truth_of(0)});
  scorer.add_frame(5, {truth_of(2)});
  scorer.settle_before(5);
  std::uint32_t truth = 0;
  CHECK_FALSE(scorer.truth(4, 0, truth));
  CHECK(scorer.truth(5, 0, truth));
  CHECK(truth == 2);
  scorer.add_samples(b.of({sample(4, 0, 0), sample(5, 0, 2), sample(5, 9, 1)}));
  CHECK(scorer.late_samples() == 1);          // frame 4 was settled
  CHECK(scorer.samples_without_truth() == 1);  // frame 5, cluster 9: no truth given
  const otl::report::PseudoLabelQuality q = scorer.quality();
  CHECK(q.unlabelled_truth(0) == 1);  // the car of frame 4 counts as never labelled
  CHECK(q.labelled(2) == 1);
}
