// The exported layout: 61 values, unique names, groups that tile the vector, LIBSVM 1..61.
#include <catch2/catch.hpp>

#include <cstring>
#include <set>
#include <string>

#include "otl/features/feature_layout.hpp"
#include "otl/features/self_test.hpp"

using namespace otl::features;

TEST_CASE("layout: 61 values split 1 + 1 + 6 + 6 + 20 + 27 in the paper's order") {
  REQUIRE(kFeatureGroupCount == 6);
  const std::size_t sizes[] = {1, 1, 6, 6, 20, 27};
  std::size_t next = 0;
  for (std::size_t g = 0; g < kFeatureGroupCount; ++g) {
    CHECK(kFeatureGroups[g].first == next);
    CHECK(kFeatureGroups[g].count == sizes[g]);
    next += kFeatureGroups[g].count;
  }
  CHECK(next == kFeatureCount);
  CHECK(kFeatureCount == 61);
}

TEST_CASE("layout: names are unique, non-empty and carry their group prefix") {
  std::set<std::string> seen;
  for (std::size_t g = 0; g < kFeatureGroupCount; ++g) {
    const std::string prefix = std::string("f") + std::to_string(g + 1) + "_";
    for (std::size_t i = kFeatureGroups[g].first; i < kFeatureGroups[g].first + kFeatureGroups[g].count; ++i) {
      INFO("index " << i << " name " << kFeatureNames[i]);
      CHECK(std::string(kFeatureNames[i]).rfind(prefix, 0) == 0);
      CHECK(seen.insert(kFeatureNames[i]).second);
    }
  }
  CHECK(seen.size() == kFeatureCount);
  CHECK(std::strcmp(kFeatureNames[kIndexSlices + 2 * 9 + 1], "f5_slice9_axis2") == 0);
  CHECK(std::strcmp(kFeatureNames[kIndexHistogram + 24], "f6_bin24") == 0);
  CHECK(std::strcmp(kFeatureNames[kIndexIntensityStd], "f6_intensity_std") == 0);
  CHECK(std::strcmp(kFeatureNames[kIndexIntensityMean], "f6_intensity_mean") == 0);
}

TEST_CASE("layout: LIBSVM indices run 1..61") {
  CHECK(libsvm_index(0) == 1);
  CHECK(libsvm_index(kFeatureCount - 1) == 61);
}

TEST_CASE("layout: the embedded self-test passes") { CHECK(self_test() == 0U); }
