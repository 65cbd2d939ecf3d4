// The fixed-size 3x3 symmetric eigen solver against Eigen's double solver.
#include <catch2/catch.hpp>

#include <cmath>

#include "otl/core/random.hpp"
#include "otl/features/symmetric_eigen3.hpp"
#include "test_features_support.hpp"

using otl::features::detail::Sym3;
using otl::features::detail::symmetric_eigen3;
using otl::features::test::Mat3d;

namespace {

Mat3d full(const Sym3& s) {
  Mat3d m;
  m << s.xx, s.xy, s.xz, s.xy, s.yy, s.yz, s.xz, s.yz, s.zz;
  return m;
}

Sym3 random_symmetric(otl::Pcg32& rng, float scale) {
  const auto u = [&] { return scale * (2.0F * rng.uniform_float() - 1.0F); };
  return Sym3{u(), u(), u(), u(), u(), u()};
}

/// A scatter-like (positive semi-definite) matrix: R diag(values) Rᵀ.
Sym3 with_spectrum(const otl::Mat3f& rotation, float a, float b, float c) {
  const otl::Mat3f m = rotation * otl::Vec3f(a, b, c).asDiagonal() * rotation.transpose();
  return Sym3{m(0, 0), m(0, 1), m(0, 2), m(1, 1), m(1, 2), m(2, 2)};
}

/// Values sorted decreasing, vectors orthonormal, A v = λ v, and the fixed sign rule.
void check_decomposition(const Sym3& a) {
  const auto e = symmetric_eigen3(a);
  const Mat3d m = full(a);
  const double scale = std::max(1e-30, m.cwiseAbs().maxCoeff());
  CHECK(e.values(0) >= e.values(1));
  CHECK(e.values(1) >= e.values(2));
  const Eigen::SelfAdjointEigenSolver<Mat3d> truth(m);
  for (int k = 0; k < 3; ++k) {
    CHECK(std::fabs(double{e.values(k)} - truth.eigenvalues()(2 - k)) <= 2e-6 * scale);
    const Eigen::Vector3d v = e.vectors.col(k).cast<double>();
    CHECK(std::fabs(v.norm() - 1.0) < 1e-6);
    CHECK((m * v - static_cast<double>(e.values(k)) * v).norm() <= 4e-6 * scale);
    int largest = 0;
    for (int r = 1; r < 3; ++r) {
      if (std::fabs(v(r)) > std::fabs(v(largest))) largest = r;
    }
    CHECK(v(largest) > 0.0);
  }
  CHECK((e.vectors.transpose() * e.vectors - otl::Mat3f::Identity()).cwiseAbs().maxCoeff() < 1e-6F);
  // `rotated` is Vᵀ A V: its diagonal is the eigenvalues, its off-diagonal round-off.
  CHECK(e.rotated.xx == e.values(0));
  CHECK(e.rotated.yy == e.values(1));
  CHECK(e.rotated.zz == e.values(2));
  CHECK(double{std::fabs(e.rotated.xy) + std::fabs(e.rotated.xz) + std::fabs(e.rotated.yz)} <= 1e-6 * scale);
}

}  // namespace

TEST_CASE("eigen3: random symmetric matrices match the double solver") {
  otl::Pcg32 rng(2021U, 3U);
  for (int trial = 0; trial < 500; ++trial) {
    INFO("trial " << trial);
    check_decomposition(random_symmetric(rng, trial % 2 == 0 ? 1.0F : 1000.0F));
  }
}

TEST_CASE("eigen3: scatter-like matrices with spread, repeated and zero eigenvalues") {
  otl::Pcg32 rng(7U, 1U);
  const float spectra[][3] = {{100.0F, 1.0F, 0.01F}, {5.0F, 5.0F, 1.0F}, {3.0F, 1.0F, 1.0F},
                              {2.0F, 2.0F, 2.0F},    {1.0F, 0.0F, 0.0F}, {1e4F, 1e-4F, 0.0F}};
  for (const auto& s : spectra) {
    for (int trial = 0; trial < 20; ++trial) {
      const otl::Vec3f axis(rng.uniform_float() - 0.5F, rng.uniform_float() - 0.5F, rng.uniform_float() + 0.1F);
      const otl::Mat3f r = Eigen::AngleAxisf(6.0F * rng.uniform_float(), axis.normalized()).toRotationMatrix();
      INFO("spectrum " << s[0] << " " << s[1] << " " << s[2] << " trial " << trial);
      check_decomposition(with_spectrum(r, s[0], s[1], s[2]));
    }
  }
}

TEST_CASE("eigen3: diagonal and zero matrices need no rotation and sort by value") {
  const auto e = symmetric_eigen3(Sym3{1.0F, 0.0F, 0.0F, 3.0F, 0.0F, 2.0F});
  CHECK(e.values(0) == 3.0F);
  CHECK(e.values(1) == 2.0F);
  CHECK(e.values(2) == 1.0F);
  CHECK(e.vectors.col(0) == otl::Vec3f(0.0F, 1.0F, 0.0F));
  CHECK(e.vectors.col(1) == otl::Vec3f(0.0F, 0.0F, 1.0F));
  CHECK(e.vectors.col(2) == otl::Vec3f(1.0F, 0.0F, 0.0F));
  const auto zero = symmetric_eigen3(Sym3{});
  CHECK(zero.values == otl::Vec3f::Zero());
  CHECK(zero.vectors == otl::Mat3f::Identity());  // ties keep index order
}

TEST_CASE("eigen3: the sign rule makes the largest component positive, first index on a tie") {
  // [[2 1 0] [1 2 0] [0 0 5]]: the third vector is ±(1, -1, 0)/√2, a tie between x and y.
  const auto e = symmetric_eigen3(Sym3{2.0F, 1.0F, 0.0F, 2.0F, 0.0F, 5.0F});
  CHECK(e.vectors(0, 2) > 0.0F);
  CHECK(e.vectors(1, 2) < 0.0F);
  const auto flipped = symmetric_eigen3(Sym3{2.0F, -1.0F, 0.0F, 2.0F, 0.0F, 5.0F});
  CHECK(flipped.vectors(0, 1) > 0.0F);  // (1, -1, 0)/√2 is now the λ = 3 vector
  CHECK(flipped.vectors(1, 1) < 0.0F);
}

TEST_CASE("eigen3: same input, same bits") {
  otl::Pcg32 rng(99U);
  const Sym3 a = random_symmetric(rng, 10.0F);
  const auto first = symmetric_eigen3(a);
  const auto second = symmetric_eigen3(a);
  CHECK(first.values == second.values);
  CHECK(first.vectors == second.vectors);
}
