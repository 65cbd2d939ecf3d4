// Model format stability (issue 20): the golden compact models and checkpoints of the current
// and every earlier readable format (tests/data/golden, made by make_golden.sh) must keep
// reading, on every target, with the predictions stored beside them (the Cortex-M7 image runs
// the checks that need no file system: ports/baremetal/golden_check.cpp); the writer's release
// is read from the stamp of the newer formats; a file of another format version is refused with
// a sentence naming the writer's and this build's releases (docs/model-format.md).
#include <catch2/catch.hpp>

#include <cmath>
#include <cstdio>
#include <fstream>
#include <iterator>
#include <memory>
#include <sstream>
#include <string>
#include <vector>

#include "golden_run.hpp"
#include "otl/core/crc32.hpp"
#include "otl/core/version.hpp"
#include "otl/orf/compact_model.hpp"
#include "otl/orf/format_version.hpp"
#include "test_orf_support.hpp"

using otl::ConstByteSpan;
using otl::Status;

namespace {

using Bytes = std::vector<std::uint8_t>;

std::string golden_path(const std::string& name) { return std::string(OTL_GOLDEN_DIR) + "/" + name; }

Bytes read_golden(const std::string& name) {
  std::ifstream in(golden_path(name), std::ios::binary);
  INFO("golden file " << golden_path(name));
  REQUIRE(in.good());
  return Bytes(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
}

std::uint32_t stored_crc(const Bytes& b) {
  std::uint32_t v = 0;
  for (std::size_t i = 0; i < 4; ++i) v |= static_cast<std::uint32_t>(b[b.size() - 4 + i]) << (8 * i);
  return v;
}

/// The probes: LIBSVM rows of 61 features (1-based indices, missing = 0).
orf_test::Samples read_probes() {
  std::ifstream in(golden_path("probes.libsvm"));
  REQUIRE(in.good());
  orf_test::Samples s;
  s.num_features = golden_run::kFeatures;
  std::string line;
  while (std::getline(in, line)) {
    std::istringstream fields(line);
    std::uint32_t label = 0;
    fields >> label;
    std::vector<float> x(golden_run::kFeatures, 0.0F);
    std::string token;
    while (fields >> token) {
      const std::size_t colon = token.find(':');
      x[std::stoul(token.substr(0, colon)) - 1U] = std::stof(token.substr(colon + 1));
    }
    s.add(x, label);
  }
  return s;
}

struct Expected {
  std::uint32_t label;
  double confidence;
};
std::vector<Expected> read_expected() {
  std::ifstream in(golden_path("probes.expected"));
  REQUIRE(in.good());
  std::vector<Expected> e;
  Expected row{};
  while (in >> row.label >> row.confidence) e.push_back(row);
  return e;
}

/// A patched copy with the format version (u16 at offset 4 in both formats) and a fresh CRC.
Bytes with_version(const Bytes& b, std::uint16_t version) {
  Bytes patched = b;
  patched[4] = static_cast<std::uint8_t>(version);
  patched[5] = static_cast<std::uint8_t>(version >> 8);
  orf_test::reseal(patched);
  return patched;
}

std::string unreadable(const Bytes& b) {
  char text[256];
  const std::size_t n = otl::orf::describe_unreadable_format(orf_test::view(b), text, sizeof text);
  return std::string(text, n);
}

std::string writer_of(const Bytes& b) {
  char text[128];
  const std::size_t n = otl::orf::describe_writer(orf_test::view(b), text, sizeof text);
  return std::string(text, n);
}

/// A golden file of a stamped format as this build writes it: this release in the stamp,
/// resealed.  (The goldens keep the release that made them; everything else is the same.)
Bytes restamped(const Bytes& golden) {
  Bytes b = golden;
  otl::orf::write_release_stamp(b.data());
  orf_test::reseal(b);
  return b;
}

/// A patched copy with the writer's release in the stamp and a fresh CRC.
Bytes with_writer(const Bytes& b, otl::orf::Release r) {
  Bytes patched = b;
  const std::uint16_t fields[3] = {r.major, r.minor, r.patch};
  for (std::size_t i = 0; i < 3; ++i) {
    patched[otl::orf::kReleaseStampAt + 2 * i] = static_cast<std::uint8_t>(fields[i]);
    patched[otl::orf::kReleaseStampAt + 2 * i + 1] = static_cast<std::uint8_t>(fields[i] >> 8);
  }
  orf_test::reseal(patched);
  return patched;
}

constexpr otl::orf::Release kGoldenWriter = golden_run::kWriter;

/// Opens a golden compact model and checks it against the stored predictions.
void check_golden_model(const Bytes& bytes, std::uint16_t version) {
  CHECK(otl::crc32(ConstByteSpan(bytes.data(), bytes.size() - 4)) == stored_crc(bytes));
  otl::orf::CompactModel model;
  REQUIRE(model.open(orf_test::view(bytes)) == Status::ok);
  CHECK(model.format_version() == version);
  CHECK(model.num_classes() == golden_run::kClasses);
  CHECK(model.num_features() == golden_run::kFeatures);
  CHECK(model.num_trees() == golden_run::kTrees);
  const orf_test::Samples probes = read_probes();
  const std::vector<Expected> expected = read_expected();
  REQUIRE(probes.size() == golden_run::kProbes);
  REQUIRE(expected.size() == probes.size());
  bool classes_vary = false;
  for (std::size_t i = 0; i < probes.size(); ++i) {
    float distribution[3] = {};
    std::uint32_t label = 99;
    REQUIRE(model.predict(probes.row(i), otl::Span<float>(distribution, 3), label) == Status::ok);
    INFO("probe " << i);
    CHECK(label == expected[i].label);
    CHECK(std::fabs(static_cast<double>(distribution[label]) - expected[i].confidence) <=
          golden_run::kConfidenceTolerance);
    classes_vary = classes_vary || expected[i].label != expected[0].label;
  }
  CHECK(classes_vary);  // the probes exercise more than one class
}

}  // namespace

TEST_CASE("golden compact model (format 2, current): CRC, header, the writer's release and the stored predictions") {
  const Bytes bytes = read_golden("model-v2.otlm");
  check_golden_model(bytes, 2);
  otl::orf::CompactModel model;
  REQUIRE(model.open(orf_test::view(bytes)) == Status::ok);
  CHECK(model.writer_release() == kGoldenWriter);
  CHECK(otl::orf::identify_model_file(orf_test::view(bytes)).writer == kGoldenWriter);
  CHECK(writer_of(bytes) == "otl 0.3.0");
  CHECK(otl::orf::kCompactModelVersion == 2U);
}

TEST_CASE("golden compact model (format 1, otl 0.1.0 to 0.3.0): still read, the same forest as the format-2 golden") {
  const Bytes bytes = read_golden("model-v1.otlm");
  check_golden_model(bytes, 1);
  otl::orf::CompactModel model;
  REQUIRE(model.open(orf_test::view(bytes)) == Status::ok);
  CHECK_FALSE(model.writer_release().known());
  CHECK(writer_of(bytes) == "not recorded in compact model format 1 (written from otl 0.1.0 on)");
  // Format 2 is format 1 with the stamp inserted: one forest, one fingerprint.
  const Bytes v2 = read_golden("model-v2.otlm");
  CHECK(orf_test::without_release_stamp(v2, 1) == bytes);
  otl::orf::CompactModel current;
  REQUIRE(current.open(orf_test::view(v2)) == Status::ok);
  CHECK(model.fingerprint() == current.fingerprint());
  CHECK(model.fingerprint() == otl::orf::content_fingerprint(orf_test::view(bytes)));
}

/// Restores a golden checkpoint; checks what the training run left in it and that it gives
/// the golden model back.
std::unique_ptr<orf_test::OwnedForest> check_golden_checkpoint(const Bytes& bytes) {
  CHECK(otl::crc32(ConstByteSpan(bytes.data(), bytes.size() - 4)) == stored_crc(bytes));
  otl::orf::ForestConfig config;
  REQUIRE(otl::orf::Forest::read_checkpoint_config(orf_test::view(bytes), config) == Status::ok);
  CHECK(config.num_trees == golden_run::kTrees);
  CHECK(config.num_random_tests == golden_run::kRandomTests);
  CHECK(config.seed == golden_run::kSeed);
  auto owned = std::make_unique<orf_test::OwnedForest>(config);
  orf_test::OwnedForest& forest = *owned;
  REQUIRE(forest.forest.restore_checkpoint(orf_test::view(bytes)) == Status::ok);
  CHECK(forest.forest.stats().samples_learned == golden_run::kSamplesLearned);
  // The model and the checkpoint come from one training run: decoding the one and encoding
  // the other reproduces it exactly (feature map, every node, every quantized leaf), with this
  // build's release in the stamp.
  CHECK(orf_test::compact_bytes(forest.forest) == restamped(read_golden("model-v2.otlm")));
  // The full forest agrees with the stored classes on the probes.
  const orf_test::Samples probes = read_probes();
  const std::vector<Expected> expected = read_expected();
  for (std::size_t i = 0; i < probes.size(); ++i) {
    float distribution[3] = {};
    std::uint32_t label = 99;
    REQUIRE(forest.forest.predict(probes.row(i), otl::Span<float>(distribution, 3), label) == Status::ok);
    CHECK(label == expected[i].label);
  }
  return owned;
}

TEST_CASE("golden checkpoint (format 4, current): restores, writes itself and the golden model again") {
  const Bytes bytes = read_golden("checkpoint-v4.otlc");
  const otl::orf::FileFormat format = otl::orf::identify_model_file(orf_test::view(bytes));
  CHECK(format.version == otl::orf::kCheckpointVersion);
  CHECK(format.writer == kGoldenWriter);
  CHECK(writer_of(bytes) == "otl 0.3.0");
  const std::unique_ptr<orf_test::OwnedForest> forest = check_golden_checkpoint(bytes);
  CHECK(orf_test::checkpoint_bytes(forest->forest) == restamped(bytes));
}

TEST_CASE("golden checkpoints (format 3, and 2 as otl 0.2.0 wrote it): still read, written again as format 4") {
  const Bytes v4 = read_golden("checkpoint-v4.otlc");
  for (const std::uint16_t version : {std::uint16_t{3}, std::uint16_t{2}}) {
    const Bytes bytes = read_golden("checkpoint-v" + std::to_string(version) + ".otlc");
    INFO("checkpoint format " << version);
    CHECK(otl::orf::identify_model_file(orf_test::view(bytes)).version == version);
    CHECK_FALSE(otl::orf::identify_model_file(orf_test::view(bytes)).writer.known());
    // The same run: format 4 is format 3 with the stamp inserted.
    CHECK(orf_test::without_release_stamp(v4, version) == bytes);
    CHECK(otl::orf::content_fingerprint(orf_test::view(bytes)) == otl::orf::content_fingerprint(orf_test::view(v4)));
    const std::unique_ptr<orf_test::OwnedForest> forest = check_golden_checkpoint(bytes);
    CHECK(orf_test::checkpoint_bytes(forest->forest) == restamped(v4));
  }
  CHECK(writer_of(read_golden("checkpoint-v2.otlc")) == "not recorded in checkpoint format 2 (written from otl 0.2.0 on)");
}

TEST_CASE("a file of another format version is refused, naming both otl releases") {
  const Bytes model = read_golden("model-v2.otlm");
  const Bytes checkpoint = read_golden("checkpoint-v4.otlc");
  const std::string here = std::string("; this is otl ") + otl::kVersion;
  for (const char* name : {"model-v1.otlm", "model-v2.otlm", "checkpoint-v2.otlc", "checkpoint-v3.otlc", "checkpoint-v4.otlc"}) {
    INFO(name);
    CHECK(unreadable(read_golden(name)).empty());  // readable versions need no sentence
  }

  // A newer format names its writer from the stamp every later format keeps.
  const otl::orf::Release later{static_cast<std::uint16_t>(otl::orf::kThisRelease.major + 1U), 5, 1};
  const std::string later_text = std::to_string(later.major) + ".5.1";
  const Bytes future_model = with_writer(with_version(model, 3), later);
  otl::orf::CompactModel m;
  CHECK(m.open(orf_test::view(future_model)) == Status::unsupported_version);
  CHECK(unreadable(future_model) ==
        "compact model format 3 was written by otl " + later_text + here + ", which reads compact model formats 1, 2");
  // ... and without a plausible stamp it says what it knows.
  CHECK(unreadable(with_writer(future_model, otl::orf::Release{})) ==
        "compact model format 3 was written by an otl newer than this one" + here +
            ", which reads compact model formats 1, 2");
  CHECK(unreadable(with_writer(future_model, otl::orf::kThisRelease)) ==  // only a later release writes it
        "compact model format 3 was written by an otl newer than this one" + here +
            ", which reads compact model formats 1, 2");
  CHECK(unreadable(Bytes(future_model.begin(), future_model.begin() + 10)) ==
        "compact model format 3 was written by an otl newer than this one" + here +
            ", which reads compact model formats 1, 2");

  const Bytes future = with_writer(with_version(checkpoint, 5), later);
  otl::orf::ForestConfig config;
  CHECK(otl::orf::Forest::read_checkpoint_config(orf_test::view(future), config) == Status::unsupported_version);
  REQUIRE(otl::orf::Forest::read_checkpoint_config(orf_test::view(checkpoint), config) == Status::ok);
  orf_test::OwnedForest forest(config);
  CHECK(forest.forest.restore_checkpoint(orf_test::view(future)) == Status::unsupported_version);
  CHECK(unreadable(future) ==
        "checkpoint format 5 was written by otl " + later_text + here + ", which reads checkpoint formats 2, 3, 4");
  // Format 1 (otl 0.1.0's fixed pools) is named as such; 0 was never written.
  const Bytes old = with_version(read_golden("checkpoint-v3.otlc"), 1);
  CHECK(forest.forest.restore_checkpoint(orf_test::view(old)) == Status::unsupported_version);
  CHECK(unreadable(old) == "checkpoint format 1 was written by otl 0.1.0" + here + ", which reads checkpoint formats 2, 3, 4");
  CHECK(unreadable(with_version(old, 0)) ==
        "checkpoint format 0 is no format any otl wrote" + here + ", which reads checkpoint formats 2, 3, 4");
  CHECK(unreadable(with_version(model, 0)) ==
        "compact model format 0 is no format any otl wrote" + here + ", which reads compact model formats 1, 2");
  // The sentence is cut to the buffer, never overruns it.
  char small[8];
  CHECK(otl::orf::describe_unreadable_format(orf_test::view(future), small, sizeof small) == 7U);
  CHECK(std::string(small) == "checkpo");
  CHECK(otl::orf::describe_writer(orf_test::view(model), small, sizeof small) == 7U);
  CHECK(std::string(small) == "otl 0.3");
  CHECK(otl::orf::release_of_format(otl::orf::ModelFileKind::compact_model, 1) == std::string("0.1.0"));
  CHECK(otl::orf::release_of_format(otl::orf::ModelFileKind::compact_model, 3) == nullptr);
  char text[16];
  CHECK(otl::orf::format_release(otl::orf::kThisRelease, text, sizeof text) == std::string(otl::kVersion).size());
  CHECK(std::string(text) == otl::kVersion);
  // describe_refusal: the sentence for a version this build does not read, else the status name.
  char why[256];
  CHECK(otl::orf::describe_refusal(orf_test::view(old), Status::unsupported_version, why, sizeof why) > 0U);
  CHECK(std::string(why) == unreadable(old));
  otl::orf::describe_refusal(orf_test::view(checkpoint), Status::checksum_mismatch, why, sizeof why);
  CHECK(std::string(why) == "checksum_mismatch");
  for (const std::uint16_t v : {std::uint16_t{2}, std::uint16_t{3}, std::uint16_t{4}}) CHECK(otl::orf::reads_format(otl::orf::ModelFileKind::checkpoint, v));
  CHECK_FALSE(otl::orf::reads_format(otl::orf::ModelFileKind::checkpoint, 1));
  CHECK_FALSE(otl::orf::reads_format(otl::orf::ModelFileKind::checkpoint, 5));
  CHECK(otl::orf::reads_format(otl::orf::ModelFileKind::compact_model, 1));
  CHECK(otl::orf::reads_format(otl::orf::ModelFileKind::compact_model, 2));
  // Bytes of no model file: no writer, no fingerprint, no sentence.
  const Bytes text_file(64, 'x');
  CHECK(writer_of(text_file).empty());
  CHECK(otl::orf::content_fingerprint(orf_test::view(text_file)) == 0U);
  CHECK(unreadable(text_file).empty());
}
