// The golden model files read on the Cortex-M7 (golden_check.hpp): the checks of
// tests/test_orf_golden.cpp and of the golden case of tests/capi/test_capi_vs_cpp.cpp that
// need no file system, with static buffers where the host tests use vectors.  The expected
// values are the host tests' own: probes.expected (embedded) and tests/golden_run.hpp.
#include "golden_check.hpp"

#include <cmath>
#include <cstring>

#include "golden_run.hpp"
#include "otl/core/arena.hpp"
#include "otl/core/crc32.hpp"
#include "otl/orf/compact_model.hpp"
#include "otl/orf/forest.hpp"
#include "otl/orf/format_version.hpp"
#include "otl/otl.h"

namespace otl_m7_golden {
namespace {

using otl::ConstByteSpan;
using otl::Status;
using otl::orf::ModelFileKind;
using otl::orf::Release;

/// The embedded file of that name (empty when embed_golden.cmake did not embed it).
ConstByteSpan golden(const char* name) {
  for (const GoldenFile& f : kFiles) {
    if (std::strcmp(f.name, name) == 0) return f.bytes;
  }
  return {};
}

const char* const kModelNames[] = {"model-v1.otlm", "model-v2.otlm"};
const char* const kCheckpointNames[] = {"checkpoint-v2.otlc", "checkpoint-v3.otlc", "checkpoint-v4.otlc"};

std::size_t probe_count() { return kExpected.size(); }
otl::Span<const float> probe(std::size_t i) { return kProbeRows.subspan(i * kProbeFeatures, kProbeFeatures); }

std::uint32_t stored_crc(ConstByteSpan b) {
  std::uint32_t v = 0;
  for (std::size_t i = 0; i < 4; ++i) v |= static_cast<std::uint32_t>(b[b.size() - 4 + i]) << (8 * i);
  return v;
}
bool crc_holds(ConstByteSpan b) { return b.size() > 4 && otl::crc32(b.first(b.size() - 4)) == stored_crc(b); }

bool same_bytes(ConstByteSpan a, ConstByteSpan b) {
  return !a.empty() && a.size() == b.size() && std::memcmp(a.data(), b.data(), a.size()) == 0;
}

bool text_is(const char* text, std::size_t length, const char* expected) {
  return length == std::strlen(expected) && std::strcmp(text, expected) == 0;
}

/// describe_writer() of bytes equals expected.
bool writer_text_is(ConstByteSpan bytes, const char* expected) {
  char text[128];
  const std::size_t n = otl::orf::describe_writer(bytes, text, sizeof text);
  return text_is(text, n, expected);
}

/// "otl 0.3.0" for the golden writer, as describe_writer() names a stamped file's writer.
bool names_golden_writer(ConstByteSpan bytes) {
  char expected[32] = "otl ";
  otl::orf::format_release(golden_run::kWriter, expected + 4, sizeof expected - 4);
  return writer_text_is(bytes, expected);
}

// The largest golden file is a checkpoint of about 24 KiB.
constexpr std::size_t kFileBufferBytes = 32U * 1024U;
alignas(8) std::uint8_t g_written[kFileBufferBytes];
alignas(8) std::uint8_t g_restamped[kFileBufferBytes];

/// A golden file of a stamped format as this build writes it: this release in the stamp,
/// resealed (the goldens keep the release that made them).  Empty when it does not fit.
ConstByteSpan restamped(ConstByteSpan golden_bytes) {
  const std::size_t n = golden_bytes.size();
  if (n > sizeof g_restamped || n < otl::orf::kReleaseStampAt + otl::orf::kReleaseStampBytes + 4U) return {};
  std::memcpy(g_restamped, golden_bytes.data(), n);
  otl::orf::write_release_stamp(g_restamped);
  const std::uint32_t crc = otl::crc32(ConstByteSpan(g_restamped, n - 4));
  for (std::size_t i = 0; i < 4; ++i) g_restamped[n - 4 + i] = static_cast<std::uint8_t>(crc >> (8 * i));
  return ConstByteSpan(g_restamped, n);
}

std::uint32_t check_files() {
  bool ok = kFiles.size() == 5U && probe_count() == golden_run::kProbes &&
            kProbeRows.size() == probe_count() * kProbeFeatures && kProbeFeatures == golden_run::kFeatures;
  for (const char* name : kModelNames) ok = ok && crc_holds(golden(name));
  for (const char* name : kCheckpointNames) ok = ok && crc_holds(golden(name));
  return ok ? 0U : kGoldenFiles;
}

/// Both compact models: header, writer, fingerprint, and the stored predictions.
std::uint32_t check_models() {
  std::uint32_t failures = 0;
  otl::orf::CompactModel models[2];
  for (std::uint16_t i = 0; i < 2; ++i) {
    otl::orf::CompactModel& m = models[i];
    if (m.open(golden(kModelNames[i])) != Status::ok || m.format_version() != i + 1U ||
        m.num_classes() != golden_run::kClasses || m.num_features() != golden_run::kFeatures ||
        m.num_trees() != golden_run::kTrees) {
      return kGoldenModelHeader | kGoldenModelWriter | kGoldenFingerprint | kGoldenModelPredictions;
    }
  }
  const ConstByteSpan v1 = golden(kModelNames[0]);
  const ConstByteSpan v2 = golden(kModelNames[1]);
  if (otl::orf::kCompactModelVersion != 2U) failures |= kGoldenModelHeader;

  const bool writers = models[1].writer_release() == golden_run::kWriter &&
                       otl::orf::identify_model_file(v2).writer == golden_run::kWriter && names_golden_writer(v2) &&
                       !models[0].writer_release().known() &&
                       writer_text_is(v1, "not recorded in compact model format 1 (written from otl 0.1.0 on)");
  if (!writers) failures |= kGoldenModelWriter;

  // Format 2 is format 1 with the stamp inserted: one forest, one fingerprint.
  if (models[0].fingerprint() != models[1].fingerprint() ||
      models[0].fingerprint() != otl::orf::content_fingerprint(v1)) {
    failures |= kGoldenFingerprint;
  }

  bool predictions = true;
  bool classes_vary = false;
  for (const otl::orf::CompactModel& m : models) {
    for (std::size_t p = 0; p < probe_count(); ++p) {
      float distribution[golden_run::kClasses] = {};
      std::uint32_t label = 99;
      predictions = predictions && m.predict(probe(p), otl::Span<float>(distribution), label) == Status::ok &&
                    label == kExpected[p].label &&
                    std::fabs(static_cast<double>(distribution[label]) - kExpected[p].confidence) <=
                        golden_run::kConfidenceTolerance;
      classes_vary = classes_vary || kExpected[p].label != kExpected[0].label;
    }
  }
  if (!predictions || !classes_vary) failures |= kGoldenModelPredictions;  // more than one class probed
  return failures;
}

std::uint32_t check_checkpoint_formats() {
  bool ok = true;
  const ConstByteSpan v4 = golden("checkpoint-v4.otlc");
  for (std::uint16_t version = 2; version <= 4; ++version) {
    const ConstByteSpan bytes = golden(kCheckpointNames[version - 2]);
    const otl::orf::FileFormat format = otl::orf::identify_model_file(bytes);
    const Release writer = version == otl::orf::kCheckpointVersion ? golden_run::kWriter : Release{};
    char unreadable[256];
    ok = ok && format.kind == ModelFileKind::checkpoint && format.version == version && format.writer == writer &&
         otl::orf::reads_format(ModelFileKind::checkpoint, version) &&
         otl::orf::describe_unreadable_format(bytes, unreadable, sizeof unreadable) == 0U;
    // The same run: the content after the framing is the format-4 file's.
    if (otl::orf::content_fingerprint(bytes) != otl::orf::content_fingerprint(v4)) return kGoldenFingerprint;
  }
  for (const char* name : kModelNames) {
    char unreadable[256];
    ok = ok && otl::orf::describe_unreadable_format(golden(name), unreadable, sizeof unreadable) == 0U;
  }
  ok = ok && otl::orf::kCheckpointVersion == 4U && names_golden_writer(v4) &&
       writer_text_is(golden("checkpoint-v2.otlc"), "not recorded in checkpoint format 2 (written from otl 0.2.0 on)");
  return ok ? 0U : kGoldenCheckpointFormat;
}

// Forest::required_bytes() of the golden run's config: at most its memory budget, 43288 bytes
// (make_golden.sh).
alignas(16) std::uint8_t g_forest_storage[48U * 1024U];
otl::orf::Forest g_forest;

/// Restores each golden checkpoint into a forest of its config; checks what the training run
/// left in it, that it writes the golden model and checkpoint again and predicts the classes.
std::uint32_t check_checkpoint_restores() {
  std::uint32_t failures = 0;
  for (const char* name : kCheckpointNames) {
    const ConstByteSpan bytes = golden(name);
    otl::orf::ForestConfig config;
    if (otl::orf::Forest::read_checkpoint_config(bytes, config) != Status::ok ||
        config.num_trees != golden_run::kTrees || config.num_random_tests != golden_run::kRandomTests ||
        config.seed != golden_run::kSeed || otl::orf::Forest::required_bytes(config) > sizeof g_forest_storage) {
      return kGoldenCheckpointRestore | kGoldenCheckpointRewrite | kGoldenForestPredictions;
    }
    otl::Arena arena(g_forest_storage, sizeof g_forest_storage);  // each checkpoint from a fresh forest
    if (g_forest.init(config, arena) != Status::ok || g_forest.restore_checkpoint(bytes) != Status::ok ||
        g_forest.stats().samples_learned != golden_run::kSamplesLearned) {
      return kGoldenCheckpointRestore | kGoldenCheckpointRewrite | kGoldenForestPredictions;
    }
    // One training run: decoding the checkpoint and encoding it again gives the golden model
    // and the format-4 checkpoint byte for byte, with this build's release in the stamp.
    std::size_t written = 0;
    const bool model_again =
        g_forest.write_compact_model(otl::ByteSpan(g_written), written) == Status::ok &&
        same_bytes(ConstByteSpan(g_written, written), restamped(golden("model-v2.otlm")));
    const bool checkpoint_again =
        g_forest.write_checkpoint(otl::ByteSpan(g_written), written) == Status::ok &&
        same_bytes(ConstByteSpan(g_written, written), restamped(golden("checkpoint-v4.otlc")));
    if (!model_again || !checkpoint_again) failures |= kGoldenCheckpointRewrite;
    for (std::size_t p = 0; p < probe_count(); ++p) {
      float distribution[golden_run::kClasses] = {};
      std::uint32_t label = 99;
      if (g_forest.predict(probe(p), otl::Span<float>(distribution), label) != Status::ok ||
          label != kExpected[p].label) {
        failures |= kGoldenForestPredictions;
      }
    }
  }
  return failures;
}

/// The golden case of test_capi_vs_cpp.cpp: both models through otl.h report the formats,
/// writers and fingerprint the C++ reader does and predict what it predicts, bit for bit;
/// the checkpoints are identified.
std::uint32_t check_capi() {
  alignas(OTL_MODEL_ALIGNMENT) static unsigned char handles[2][256];
  if (otl_model_required_bytes() > sizeof handles[0]) return kGoldenCapi;
  bool ok = true;
  for (std::uint32_t i = 0; i < 2; ++i) {
    const ConstByteSpan bytes = golden(kModelNames[i]);
    otl::orf::CompactModel cpp;
    otl_model* c = nullptr;
    otl_file_info info{};
    if (cpp.open(bytes) != Status::ok ||
        otl_model_open(handles[i], sizeof handles[i], bytes.data(), bytes.size(), &c) != OTL_OK ||
        otl_model_info(c, &info) != OTL_OK) {
      return kGoldenCapi;
    }
    const Release writer = cpp.writer_release();
    ok = ok && info.kind == OTL_FILE_COMPACT_MODEL && info.format_version == i + 1U &&
         info.writer_major == writer.major && info.writer_minor == writer.minor && info.writer_patch == writer.patch &&
         info.content_fingerprint == cpp.fingerprint();
    for (std::size_t p = 0; p < probe_count(); ++p) {
      float from_c[OTL_CLASS_COUNT];
      float from_cpp[OTL_CLASS_COUNT];
      std::int32_t c_class = -1;
      std::uint32_t cpp_class = 99;
      ok = ok &&
           otl_model_predict(c, probe(p).data(), OTL_FEATURE_COUNT, from_c, OTL_CLASS_COUNT, &c_class) == OTL_OK &&
           cpp.predict(probe(p), otl::Span<float>(from_cpp), cpp_class) == Status::ok &&
           c_class == static_cast<std::int32_t>(kExpected[p].label) && cpp_class == kExpected[p].label &&
           std::memcmp(from_c, from_cpp, sizeof from_c) == 0;
    }
  }
  for (std::uint32_t version = 2; version <= 4; ++version) {
    const ConstByteSpan bytes = golden(kCheckpointNames[version - 2]);
    const Release writer = otl::orf::identify_model_file(bytes).writer;
    otl_file_info info{};
    ok = ok && otl_identify_file(bytes.data(), bytes.size(), &info) == OTL_OK && info.kind == OTL_FILE_CHECKPOINT &&
         info.format_version == version && info.writer_major == writer.major && info.writer_minor == writer.minor &&
         info.writer_patch == writer.patch && info.content_fingerprint == otl::orf::content_fingerprint(bytes);
  }
  return ok ? 0U : kGoldenCapi;
}

}  // namespace

std::uint32_t self_test() noexcept {
  const std::uint32_t files = check_files();
  if (files != 0) return (kGoldenCapi << 1U) - 1U;  // nothing else can be read: every check failed
  return check_models() | check_checkpoint_formats() | check_checkpoint_restores() | check_capi();
}

}  // namespace otl_m7_golden
