// Cross-platform golden values: synthetic clusters from the seeded PRNG (its draws are the
// same bits everywhere) described on x86-64 and recorded below; every platform (host,
// qemu aarch64/armhf) must reproduce them within 1e-5 of each block's magnitude.
#include <catch2/catch.hpp>

#include <cmath>
#include <vector>

#include "otl/core/random.hpp"
#include "test_features_support.hpp"

using namespace otl::features;

namespace {

/// A car-, a pedestrian- and a clutter-like cluster: uniform points in boxes, from Pcg32 only.
std::vector<std::vector<otl::PointXYZI>> golden_clusters() {
  otl::Pcg32 rng(20211U, 4U);
  const auto in_box = [&](int n, float cx, float cy, float cz, float lx, float ly, float lz) {
    std::vector<otl::PointXYZI> out;
    for (int i = 0; i < n; ++i) {
      out.push_back({cx + lx * (rng.uniform_float() - 0.5F), cy + ly * (rng.uniform_float() - 0.5F),
                     cz + lz * (rng.uniform_float() - 0.5F), rng.uniform_float()});
    }
    return out;
  };
  return {in_box(300, 14.0F, -3.0F, -0.9F, 4.2F, 1.8F, 1.5F), in_box(60, 7.5F, 2.5F, -0.85F, 0.6F, 0.5F, 1.7F),
          in_box(9, -30.0F, 41.0F, -1.2F, 0.7F, 0.4F, 0.3F)};
}

// Recorded on x86-64 (g++ 12, -O2 -ffp-contract=off) from the clusters above.
const float kPaper[3][kFeatureCount] = {
    {
        300.0F, 12.22929F, 1.452407F, -0.0858963579F, -0.0433732904F, 0.274147302F, -0.0065079215F,
        0.196672603F, 0.470819801F, 0.0858963579F, 0.0433732904F, 1.64907944F, 0.0065079215F, 1.72655416F,
        4.05655766F, 1.7037499F, 3.97171116F, 1.74511456F, 3.83504486F, 1.73384643F, 3.46885204F, 1.61846256F,
        4.07502222F, 1.7468102F, 3.96266603F, 1.37976885F, 3.89843225F, 1.80075359F, 4.15084934F, 1.69928694F,
        3.83158064F, 1.75160205F, 4.15304661F, 1.73188591F, 0.043333333F, 0.0366666652F, 0.0266666673F,
        0.0333333351F, 0.0333333351F, 0.0466666669F, 0.043333333F, 0.0533333346F, 0.0366666652F, 0.0333333351F,
        0.0399999991F, 0.0233333334F, 0.0366666652F, 0.043333333F, 0.0700000003F, 0.0466666669F, 0.0366666652F,
        0.0399999991F, 0.0299999993F, 0.0599999987F, 0.0399999991F, 0.0466666669F, 0.0333333351F,
        0.0233333334F, 0.043333333F, 0.277832299F, 0.502441883F
    },
    {
        60.0F, 7.62563372F, 0.0350303277F, -0.00171459129F, -0.0127917631F, 0.0231169965F, 0.000313983386F,
        0.24816595F, 0.271282941F, 0.00171459129F, 0.0127917631F, 0.28319627F, -0.000313983386F, 0.0581473224F,
        0.648327827F, 0.313624769F, 0.236854881F, 0.0494120121F, 0.642539263F, 0.20204778F, 0.546019554F,
        0.0996587723F, 0.389884174F, 0.160710588F, 0.415262729F, 0.414420247F, 0.389490843F, 0.404355615F,
        0.547903776F, 0.437689364F, 0.455753744F, 0.326511174F, 0.682411849F, 0.305225313F, 0.0500000007F,
        0.0166666675F, 0.0333333351F, 0.0F, 0.0666666701F, 0.0500000007F, 0.0166666675F, 0.0833333358F,
        0.0166666675F, 0.0666666701F, 0.0F, 0.0166666675F, 0.0666666701F, 0.0500000007F, 0.0166666675F,
        0.0166666675F, 0.0333333351F, 0.0500000007F, 0.0333333351F, 0.0333333351F, 0.0500000007F,
        0.0333333351F, 0.0500000007F, 0.0833333358F, 0.0666666701F, 0.297528118F, 0.547640741F
    },
    {
        9.0F, 50.5906143F, 0.0268073417F, 0.00671904022F, -0.00055635121F, 0.00629708357F, 0.00264688837F,
        0.0068674353F, 0.0131645203F, -0.00671904022F, 0.00055635121F, 0.0336747766F, -0.00264688837F,
        0.0331044272F, 0.0F, 0.0F, 0.0F, 0.0F, 0.0F, 0.0F, 0.0F, 0.0F, 0.0F, 0.0F, 0.0F, 0.0F, 0.0F, 0.0F,
        0.0F, 0.0F, 0.0F, 0.0F, 0.444126606F, 0.0309110451F, 0.111111112F, 0.0F, 0.0F, 0.111111112F, 0.0F,
        0.0F, 0.0F, 0.0F, 0.111111112F, 0.0F, 0.222222224F, 0.0F, 0.0F, 0.0F, 0.0F, 0.0F, 0.0F, 0.0F,
        0.111111112F, 0.0F, 0.0F, 0.0F, 0.111111112F, 0.111111112F, 0.111111112F, 0.279341698F, 0.551211476F
    },
};
const float kReference[3][kFeatureCount] = {
    {
        300.0F, 12.22929F, 197.404007F, -42.5800972F, -12.7614784F, 9.52214718F, 2.7731657F, 1.02510369F,
        138.942505F, -0.0F, -0.0F, 496.21698F, -0.0F, 518.776672F, 4.05655766F, 1.7037499F, 3.97171116F,
        1.74511456F, 3.83504486F, 1.73384643F, 3.46885204F, 1.61846256F, 4.07502222F, 1.7468102F, 3.96266603F,
        1.37976885F, 3.89843225F, 1.80075359F, 4.15084934F, 1.69928694F, 3.83158064F, 1.75160205F, 4.15304661F,
        1.73188591F, 13.0F, 11.0F, 8.0F, 10.0F, 10.0F, 14.0F, 13.0F, 16.0F, 11.0F, 10.0F, 12.0F, 7.0F, 11.0F,
        13.0F, 21.0F, 14.0F, 11.0F, 12.0F, 9.0F, 18.0F, 12.0F, 14.0F, 10.0F, 7.0F, 13.0F, 0.277832299F,
        0.502441883F
    },
    {
        60.0F, 7.62563372F, 56.8796539F, 19.0345612F, -6.03404999F, 6.43236113F, -2.02814817F, 0.66579783F,
        3.44289494F, -0.0F, -0.0F, 16.3077946F, -0.0F, 17.0069027F, 0.648327827F, 0.313624769F, 0.236854881F,
        0.0494120121F, 0.642539263F, 0.20204778F, 0.546019554F, 0.0996587723F, 0.389884174F, 0.160710588F,
        0.415262729F, 0.414420247F, 0.389490843F, 0.404355615F, 0.547903776F, 0.437689364F, 0.455753744F,
        0.326511174F, 0.682411849F, 0.305225313F, 3.0F, 1.0F, 2.0F, 0.0F, 4.0F, 3.0F, 1.0F, 5.0F, 1.0F, 4.0F,
        0.0F, 1.0F, 4.0F, 3.0F, 1.0F, 1.0F, 2.0F, 3.0F, 2.0F, 2.0F, 3.0F, 2.0F, 3.0F, 5.0F, 4.0F, 0.297528118F,
        0.547640741F
    },
    {
        9.0F, 50.5906143F, 896.685669F, -1227.52905F, 35.820137F, 1680.50366F, -49.0379982F, 1.43355429F,
        0.100413978F, -0.0F, -0.0F, 0.282659948F, -0.0F, 0.336419523F, 0.0F, 0.0F, 0.0F, 0.0F, 0.0F, 0.0F,
        0.0F, 0.0F, 0.0F, 0.0F, 0.0F, 0.0F, 0.0F, 0.0F, 0.0F, 0.0F, 0.0F, 0.0F, 0.444126606F, 0.0309110451F,
        1.0F, 0.0F, 0.0F, 1.0F, 0.0F, 0.0F, 0.0F, 0.0F, 1.0F, 0.0F, 2.0F, 0.0F, 0.0F, 0.0F, 0.0F, 0.0F, 0.0F,
        0.0F, 1.0F, 0.0F, 0.0F, 0.0F, 1.0F, 1.0F, 1.0F, 0.279341698F, 0.551211476F
    },
};

/// Each block (f1, f2, f3, f4, f5, f6 histogram, f6 std, f6 mean) within 1e-5 of its magnitude.
void check_golden(const test::Features& got, const float* want) {
  for (std::size_t g = 0; g < kFeatureGroupCount; ++g) {
    double scale = 0.0;
    const FeatureGroup& group = kFeatureGroups[g];
    for (std::size_t i = group.first; i < group.first + group.count; ++i) scale = std::max(scale, std::fabs(double{want[i]}));
    for (std::size_t i = group.first; i < group.first + group.count; ++i) {
      INFO(kFeatureNames[i] << ": got " << got[i] << ", golden " << want[i]);
      CHECK(std::fabs(double{got[i]} - double{want[i]}) <= 1e-5 * scale);
    }
  }
}

}  // namespace

TEST_CASE("golden: synthetic clusters reproduce the x86-64 values on this platform") {
  const auto clusters = golden_clusters();
  for (std::size_t c = 0; c < clusters.size(); ++c) {
    INFO("cluster " << c);
    const auto paper = test::describe(clusters[c], Convention::paper);
    const auto reference = test::describe(clusters[c], Convention::reference);
    REQUIRE(paper.status == otl::Status::ok);
    REQUIRE(reference.status == otl::Status::ok);
    check_golden(paper.f, kPaper[c]);
    check_golden(reference.f, kReference[c]);
  }
}
