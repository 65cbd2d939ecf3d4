// otl_m7_selftest: the bare-metal Cortex-M7 image that CI runs under qemu-system-arm.
//
// Runs every module's start-up self-test and prints one line per check over semihosting;
// main()'s return value becomes qemu's exit status (picolibc --crt0=semihost), so ctest
// sees PASS only when every check passed and no OTL_ASSERT fired on the way.
//
// A module adds its self-test with one line in kModuleSelfTests below.  The last row reads
// the golden model files, embedded at configure time (golden_check.hpp).

#include <cstdint>
#include <cstdio>

#include "golden_check.hpp"
#include "otl/cluster/self_test.hpp"
#include "otl/core/assert.hpp"
#include "otl/core/self_test.hpp"
#include "otl/core/span.hpp"
#include "otl/features/self_test.hpp"
#include "otl/label/self_test.hpp"
#include "otl/orf/self_test.hpp"
#include "otl/pipeline/self_test.hpp"
#include "otl/track/tracker.hpp"

namespace {

/// Name of one failure bit of a module's self-test result.
struct CheckName {
  std::uint32_t bit;
  const char* name;
};

/// A module's self-test: returns failure bits, 0 = all passed.  checks names the bits it
/// can report (may be empty: a nonzero result is then printed as raw bits).
struct ModuleSelfTest {
  const char* module;
  std::uint32_t (*run)();
  otl::Span<const CheckName> checks;
};

const CheckName kCoreChecks[] = {
    {otl::kSelfTestPcgReference, "pcg32 reference sequence"},
    {otl::kSelfTestRandomGolden, "random distributions golden fingerprint"},
    {otl::kSelfTestCrc, "crc32 check value"},
    {otl::kSelfTestContainers, "fixed-capacity containers"},
    {otl::kSelfTestByteIo, "little-endian byte reader/writer"},
    {otl::kSelfTestDetMath, "deterministic exp/log"},
};

const CheckName kOrfChecks[] = {
    {otl::orf::kSelfTestInit, "forest fits its static storage"},
    {otl::orf::kSelfTestModelWrite, "compact model written"},
    {otl::orf::kSelfTestModelRead, "compact model read back"},
    {otl::orf::kSelfTestPrediction, "toy data predicted from the compact model"},
    {otl::orf::kSelfTestCorruptionMissed, "flipped model bit rejected"},
};

const CheckName kTrackChecks[] = {
    {otl::track::kTrackSelfTestWeights, "unscented weights"},
    {otl::track::kTrackSelfTestUkfStatus, "UKF step status"},
    {otl::track::kTrackSelfTestUkfValues, "UKF step vs hand-computed"},
    {otl::track::kTrackSelfTestKalman, "Kalman update vs hand-computed"},
    {otl::track::kTrackSelfTestTracker, "five-frame tracker run"},
};

const CheckName kClusterChecks[] = {
    {otl::cluster::kClusterSelfTestInit, "grid clusterer init from a static arena"},
    {otl::cluster::kClusterSelfTestPartition, "grid clusters of the built-in scene"},
    {otl::cluster::kClusterSelfTestGeometry, "minimum-area box of a known rectangle"},
    {otl::cluster::kClusterSelfTestPreprocess, "range crop and z clip"},
};

const CheckName kFeaturesChecks[] = {
    {otl::features::kSelfTestEigenSolver, "3x3 eigen-decomposition"},
    {otl::features::kSelfTestPaperBox, "box descriptor, paper convention"},
    {otl::features::kSelfTestReferenceBox, "box descriptor, reference convention"},
    {otl::features::kSelfTestBadInput, "too few points and NaN reported"},
};

const CheckName kLabelChecks[] = {
    {otl::label::kLabelSelfTestProjection, "cube projected to its rectangle"},
    {otl::label::kLabelSelfTestClipping, "near-plane clipping"},
    {otl::label::kLabelSelfTestAnnotator, "two clusters, one detection"},
    {otl::label::kLabelSelfTestDiscriminator, "track accepted, pending sample emitted"},
    {otl::label::kLabelSelfTestSelector, "seeded class balance"},
    {otl::label::kLabelSelfTestSizeTemplate, "size templates"},
};

const CheckName kPipelineChecks[] = {
    {otl::pipeline::kPipelineSelfTestInit, "small pipeline fits its static buffer"},
    {otl::pipeline::kPipelineSelfTestStep, "12-frame drive processed"},
    {otl::pipeline::kPipelineSelfTestClusters, "both boxes clustered every frame"},
    {otl::pipeline::kPipelineSelfTestLabels, "camera labels and an accepted track"},
    {otl::pipeline::kPipelineSelfTestLearning, "samples learned, clusters predicted"},
    {otl::pipeline::kPipelineSelfTestModel, "compact model written"},
};

const CheckName kGoldenChecks[] = {
    {otl_m7_golden::kGoldenFiles, "five golden files embedded, CRCs hold"},
    {otl_m7_golden::kGoldenModelHeader, "compact models 1 and 2 open"},
    {otl_m7_golden::kGoldenModelWriter, "writer 0.3.0 stamped, none in format 1"},
    {otl_m7_golden::kGoldenFingerprint, "fingerprints equal across formats"},
    {otl_m7_golden::kGoldenModelPredictions, "both models give probes.expected"},
    {otl_m7_golden::kGoldenCheckpointFormat, "checkpoints 2, 3, 4 identified"},
    {otl_m7_golden::kGoldenCheckpointRestore, "checkpoints 2, 3, 4 restored"},
    {otl_m7_golden::kGoldenCheckpointRewrite, "restored forests write v2 and v4 again"},
    {otl_m7_golden::kGoldenForestPredictions, "restored forests predict the classes"},
    {otl_m7_golden::kGoldenCapi, "the same through otl.h"},
};

const ModuleSelfTest kModuleSelfTests[] = {
    {"core", &otl::core_self_test, kCoreChecks},
    {"orf", &otl::orf::self_test, kOrfChecks},
    {"track", &otl::track::self_test, kTrackChecks},
    {"cluster", &otl::cluster::self_test, kClusterChecks},
    {"features", &otl::features::self_test, kFeaturesChecks},
    {"label", &otl::label::self_test, kLabelChecks},
    {"pipeline", &otl::pipeline::self_test, kPipelineChecks},
    // Not a library self-test: the golden model files, read as the host tests read them.
    {"golden", &otl_m7_golden::self_test, kGoldenChecks},
};

int g_assert_failures = 0;

// OTL_ASSERT hook: count and report, then return (the library stays safe after a failed
// check), so one run reports every broken invariant instead of stopping at the first.
void count_and_print_assert(const char* file, int line, const char* expression) noexcept {
  ++g_assert_failures;
  std::printf("ASSERT %s:%d: %s\n", file, line, expression);
}

/// Runs one module's self-test and prints a line per named check; returns whether all passed.
bool run_and_report(const ModuleSelfTest& test) {
  const std::uint32_t failures = test.run();
  std::uint32_t named_bits = 0;
  for (const CheckName& check : test.checks) {
    named_bits |= check.bit;
    std::printf("[%s] %-40s %s\n", test.module, check.name, (failures & check.bit) != 0 ? "FAIL" : "ok");
  }
  const std::uint32_t unnamed_failures = failures & ~named_bits;
  if (unnamed_failures != 0) {
    std::printf("[%s] failure bits without a name: 0x%08lx\n", test.module,
                static_cast<unsigned long>(unnamed_failures));
  }
  return failures == 0;
}

}  // namespace

int main() {
  otl::set_assert_handler(&count_and_print_assert);
  std::printf("otl_m7_selftest: Cortex-M7 self-test (OTL_CHECK_LEVEL=%d)\n", OTL_CHECK_LEVEL);

  int failed_modules = 0;
  for (const ModuleSelfTest& test : kModuleSelfTests) {
    if (!run_and_report(test)) ++failed_modules;
  }
  std::printf("modules failed: %d, assert failures: %d\n", failed_modules, g_assert_failures);
  const bool passed = failed_modules == 0 && g_assert_failures == 0;
  std::printf("RESULT: %s\n", passed ? "PASS" : "FAIL");
  return passed ? 0 : 1;
}
