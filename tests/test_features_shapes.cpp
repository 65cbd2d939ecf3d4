// Analytic shapes (a box grid, a sphere shell, a line, planes) and their moved copies:
// which values each convention must keep, and which it must change.
#include <catch2/catch.hpp>

#include <cmath>
#include <vector>

#include "test_features_support.hpp"

using namespace otl::features;
using otl::PointXYZI;
using otl::RigidTransform;
using otl::Vec3f;
using test::Features;

namespace {

/// nx x ny x nz grid with spacing d starting at `corner`; intensities cycle through 7 values.
std::vector<PointXYZI> box_grid(int nx, int ny, int nz, float d, const Vec3f& corner) {
  std::vector<PointXYZI> out;
  for (int i = 0; i < nx; ++i) {
    for (int j = 0; j < ny; ++j) {
      for (int k = 0; k < nz; ++k) {
        const float intensity = static_cast<float>((i + 2 * j + 3 * k) % 7) / 8.0F;
        out.push_back({corner.x() + d * static_cast<float>(i), corner.y() + d * static_cast<float>(j),
                       corner.z() + d * static_cast<float>(k), intensity});
      }
    }
  }
  return out;
}

/// n points spread evenly on a sphere of radius r (Fibonacci lattice).
std::vector<PointXYZI> sphere_shell(int n, float r, const Vec3f& centre) {
  std::vector<PointXYZI> out;
  const double golden = M_PI * (3.0 - std::sqrt(5.0));
  for (int i = 0; i < n; ++i) {
    const double z = 1.0 - 2.0 * (i + 0.5) / n;
    const double rho = std::sqrt(1.0 - z * z);
    const double phi = golden * i;
    out.push_back({centre.x() + r * static_cast<float>(rho * std::cos(phi)),
                   centre.y() + r * static_cast<float>(rho * std::sin(phi)), centre.z() + r * static_cast<float>(z),
                   static_cast<float>(i % 5) / 4.0F});
  }
  return out;
}

/// Relative closeness, with `scale` as the magnitude of the block the values belong to.
bool near(double got, double want, double scale, double rel = 1e-4) {
  return std::fabs(got - want) <= rel * scale + 1e-6;
}

double block_scale(const Features& f, std::size_t first, std::size_t count) {
  double scale = 0.0;
  for (std::size_t i = first; i < first + count; ++i) scale = std::max(scale, std::fabs(static_cast<double>(f[i])));
  return scale;
}

void check_block_equal(const Features& a, const Features& b, std::size_t first, std::size_t count,
                       double rel = 1e-4) {
  const double scale = std::max(block_scale(a, first, count), block_scale(b, first, count));
  for (std::size_t i = first; i < first + count; ++i) {
    INFO(kFeatureNames[i] << ": " << a[i] << " vs " << b[i]);
    CHECK(near(b[i], a[i], scale, rel));
  }
}

bool block_differs(const Features& a, const Features& b, std::size_t first, std::size_t count, double by) {
  for (std::size_t i = first; i < first + count; ++i) {
    if (std::fabs(static_cast<double>(a[i]) - static_cast<double>(b[i])) > by) return true;
  }
  return false;
}

otl::Mat3f sym_matrix(const Features& f, std::size_t first) {
  otl::Mat3f m;
  m << f[first], f[first + 1], f[first + 2], f[first + 1], f[first + 3], f[first + 4], f[first + 2], f[first + 4],
      f[first + 5];
  return m;
}

void check_matrix_near(const otl::Mat3f& got, const otl::Mat3f& want) {
  const double scale = want.cwiseAbs().maxCoeff();
  for (int r = 0; r < 3; ++r) {
    for (int c = 0; c < 3; ++c) {
      INFO("(" << r << ", " << c << "): " << got(r, c) << " vs " << want(r, c));
      CHECK(near(got(r, c), want(r, c), scale));
    }
  }
}

const Vec3f kUp(0.0F, 0.0F, 1.0F);
const RigidTransform kShift = test::rigid(kUp, 0.0F, Vec3f(20.0F, -5.0F, 0.5F));
const RigidTransform kYaw = test::rigid(kUp, 0.7F, Vec3f::Zero());  // about the sensor
const RigidTransform kTilt = test::rigid(Vec3f(1.0F, 0.0F, 0.0F), 0.5F, Vec3f::Zero());

std::vector<std::vector<PointXYZI>> shapes() {
  return {box_grid(9, 5, 4, 0.25F, Vec3f(10.0F, 2.0F, -1.5F)), sphere_shell(400, 0.8F, Vec3f(-12.0F, 6.0F, -0.5F))};
}

}  // namespace

TEST_CASE("shapes: box grid has the analytic covariance, inertia and slices") {
  // Per axis, n points spaced d apart have variance d²(n² - 1)/12.
  const double vx = 0.0625 * 80 / 12;
  const double vy = 0.0625 * 24 / 12;
  const double vz = 0.0625 * 15 / 12;
  const auto box = box_grid(9, 5, 4, 0.25F, Vec3f(10.0F, 2.0F, -1.5F));
  const double n = static_cast<double>(box.size());
  const auto paper = test::describe(box, Convention::paper);
  const auto reference = test::describe(box, Convention::reference);
  REQUIRE(paper.status == otl::Status::ok);
  REQUIRE(reference.status == otl::Status::ok);
  const double paper_want[12] = {vx, 0, 0, vy, 0, vz, vy + vz, 0, 0, vx + vz, 0, vx + vy};
  for (std::size_t i = 0; i < 12; ++i) {
    INFO(kFeatureNames[kIndexCovariance + i]);
    CHECK(near(paper.f[kIndexCovariance + i], paper_want[i], vx));
    const double ref_f4 = i < 6 ? 0.0 : paper_want[i] * n;
    if (i >= 6) CHECK(near(reference.f[kIndexCovariance + i], ref_f4, n * vx));
  }
  // The four z levels 0, 0.25, 0.5, 0.75 m above z_min fall in slices 0, 3, 6 and 9
  // (h = 0.075 m), each a 9 x 5 grid: 2 m along its first axis, 1 m along its second.
  for (std::size_t k = 0; k < kSliceCount; ++k) {
    const bool occupied = k == 0 || k == 3 || k == 6 || k == 9;
    INFO("slice " << k);
    CHECK(paper.f[kIndexSlices + 2 * k] == Approx(occupied ? 2.0 : 0.0).margin(1e-5));
    CHECK(paper.f[kIndexSlices + 2 * k + 1] == Approx(occupied ? 1.0 : 0.0).margin(1e-5));
  }
}

TEST_CASE("shapes: sphere shell is isotropic, its caps are its narrowest slices") {
  const float r = 0.8F;
  const auto shell = sphere_shell(400, r, Vec3f(-12.0F, 6.0F, -0.5F));
  const auto d = test::describe(shell, Convention::paper);
  REQUIRE(d.status == otl::Status::ok);
  const otl::Mat3f cov = sym_matrix(d.f, kIndexCovariance);
  const otl::Mat3f inertia = sym_matrix(d.f, kIndexInertia);
  CHECK((cov - otl::Mat3f::Identity() * (r * r / 3.0F)).cwiseAbs().maxCoeff() < 0.01F * r * r);
  CHECK((inertia - otl::Mat3f::Identity() * (2.0F * r * r / 3.0F)).cwiseAbs().maxCoeff() < 0.01F * r * r);
  CHECK(d.f[kIndexSlices + 0] < d.f[kIndexSlices + 8]);
  CHECK(d.f[kIndexSlices + 18] < d.f[kIndexSlices + 10]);
  CHECK(d.f[kIndexSlices + 8] == Approx(2.0 * double{r}).epsilon(0.03));  // slice 4 is near the equator
}

TEST_CASE("shapes: a vertical line fills every slice with a segment of no width") {
  std::vector<PointXYZI> line;
  for (int k = 0; k <= 40; ++k) line.push_back({5.0F, -3.0F, -1.5F + 0.125F * static_cast<float>(k), 0.5F});
  for (Convention convention : {Convention::paper, Convention::reference}) {
    const auto d = test::describe(line, convention);
    REQUIRE(d.status == otl::Status::ok);
    // h = 0.5 m: 4 points (0.375 m) per slice, 5 points (0.5 m) in slice 9 with the top one.
    for (std::size_t k = 0; k < kSliceCount; ++k) {
      INFO("slice " << k);
      CHECK(d.f[kIndexSlices + 2 * k] == Approx(k == 9 ? 0.5 : 0.375).epsilon(1e-5));
      CHECK(d.f[kIndexSlices + 2 * k + 1] == Approx(0.0).margin(1e-6));
    }
  }
  const auto paper = test::describe(line, Convention::paper);
  const double vz = 0.015625 * (41 * 41 - 1) / 12.0;
  CHECK(paper.f[kIndexCovariance + 5] == Approx(vz).epsilon(1e-5));
  CHECK(paper.f[kIndexInertia + 0] == Approx(vz).epsilon(1e-5));
  CHECK(paper.f[kIndexInertia + 5] == Approx(0.0).margin(1e-6));
}

TEST_CASE("shapes: horizontal plane and line are flat (20 zero slice values), a vertical plane is not") {
  const auto horizontal = box_grid(6, 4, 1, 0.2F, Vec3f(8.0F, 1.0F, -1.0F));
  std::vector<PointXYZI> horizontal_line;
  for (int i = 0; i < 12; ++i) horizontal_line.push_back({3.0F + 0.1F * static_cast<float>(i), 1.0F, -0.7F, 0.1F});
  for (const auto& flat : {horizontal, horizontal_line}) {
    const auto d = test::describe(flat, Convention::paper);
    REQUIRE(d.status == otl::Status::ok);
    for (std::size_t i = 0; i < 2 * kSliceCount; ++i) CHECK(d.f[kIndexSlices + i] == 0.0F);
    CHECK(d.f[kIndexCovariance + 5] == 0.0F);  // no spread in z
    // f3 and f4 still describe the flat shape (its moments come from the one "slice").
    for (Convention convention : {Convention::paper, Convention::reference}) {
      const auto got = test::describe(flat, convention);
      const test::Oracle want = test::oracle_features(flat, convention);
      for (std::size_t i = kIndexCovariance; i < kIndexSlices; ++i) {
        INFO(kFeatureNames[i] << " (" << to_string(convention) << ")");
        CHECK(near(got.f[i], want[i], std::fabs(want[kIndexCovariance]) + std::fabs(want[kIndexInertia + 5])));
      }
    }
  }
  // An x-z plane with 11 levels 0.25 m apart: h = 0.25 m, one level per slice, two in slice 9.
  const auto vertical = box_grid(6, 1, 11, 0.25F, Vec3f(8.0F, 1.0F, -1.0F));
  const auto d = test::describe(vertical, Convention::paper);
  REQUIRE(d.status == otl::Status::ok);
  for (std::size_t k = 0; k < kSliceCount; ++k) {
    INFO("slice " << k);
    CHECK(d.f[kIndexSlices + 2 * k] == Approx(1.25).epsilon(1e-5));  // 6 points along x
    CHECK(d.f[kIndexSlices + 2 * k + 1] == Approx(k == 9 ? 0.25 : 0.0).margin(1e-5));
  }
}

TEST_CASE("invariance, both conventions: f1, f5, f6 under translation, f5 and f6 under yaw, f2 under yaw about the sensor") {
  for (Convention convention : {Convention::paper, Convention::reference}) {
    for (const auto& shape : shapes()) {
      const auto base = test::describe(shape, convention);
      const auto shifted = test::describe(test::transformed(shape, kShift), convention);
      const auto yawed = test::describe(test::transformed(shape, kYaw), convention);
      REQUIRE(base.status == otl::Status::ok);
      REQUIRE(shifted.status == otl::Status::ok);
      REQUIRE(yawed.status == otl::Status::ok);
      CHECK(shifted.f[kIndexNumPoints] == base.f[kIndexNumPoints]);
      CHECK(std::fabs(shifted.f[kIndexMinRange] - base.f[kIndexMinRange]) > 1.0F);  // moved away: changes
      CHECK(yawed.f[kIndexMinRange] == Approx(base.f[kIndexMinRange]).epsilon(1e-5));
      check_block_equal(base.f, shifted.f, kIndexSlices, 2 * kSliceCount);
      check_block_equal(base.f, yawed.f, kIndexSlices, 2 * kSliceCount, 2e-3);  // the shell's round slices
      for (std::size_t i = kIndexHistogram; i < kFeatureCount; ++i) {
        CHECK(shifted.f[i] == base.f[i]);  // intensities do not move
        CHECK(yawed.f[i] == base.f[i]);
      }
    }
  }
}

TEST_CASE("invariance, both conventions: a tilt changes the slices") {
  const auto box = box_grid(9, 5, 4, 0.25F, Vec3f(10.0F, 2.0F, -1.5F));
  for (Convention convention : {Convention::paper, Convention::reference}) {
    const auto base = test::describe(box, convention);
    const auto tilted = test::describe(test::transformed(box, kTilt), convention);
    CHECK(block_differs(base.f, tilted.f, kIndexSlices, 2 * kSliceCount, 0.1));
  }
}

TEST_CASE("invariance, paper: f3 and f4 ignore translation and rotate with the cluster (C' = R C Rᵀ)") {
  for (const auto& shape : shapes()) {
    const auto base = test::describe(shape, Convention::paper);
    const auto shifted = test::describe(test::transformed(shape, kShift), Convention::paper);
    check_block_equal(base.f, shifted.f, kIndexCovariance, 12);
    for (const RigidTransform& turn : {kYaw, kTilt}) {
      const auto turned = test::describe(test::transformed(shape, turn), Convention::paper);
      for (std::size_t first : {kIndexCovariance, kIndexInertia}) {
        const otl::Mat3f want = turn.rotation * sym_matrix(base.f, first) * turn.rotation.transpose();
        check_matrix_near(sym_matrix(turned.f, first), want);
      }
    }
  }
  // The box is axis-aligned: its covariance has no off-diagonal term until it is turned.
  const auto box = shapes()[0];
  const auto turned = test::describe(test::transformed(box, kYaw), Convention::paper);
  CHECK(std::fabs(turned.f[kIndexCovariance + 1]) > 0.05F);
}

TEST_CASE("invariance, reference: f4 ignores every rigid motion, f3 - c cᵀ does too, f3 itself moves") {
  for (const auto& shape : shapes()) {
    const auto base = test::describe(shape, Convention::reference);
    for (const RigidTransform& motion : {kShift, kYaw, kTilt}) {
      const auto moved_points = test::transformed(shape, motion);
      const auto moved = test::describe(moved_points, Convention::reference);
      REQUIRE(moved.status == otl::Status::ok);
      check_block_equal(base.f, moved.f, kIndexInertia, kSymmetricValues);
      // Subtract c cᵀ (c from the double oracle's centroid) to recover diag(s)/N.
      const auto centroid = [](const std::vector<PointXYZI>& pts) {
        Eigen::Vector3d c = Eigen::Vector3d::Zero();
        for (const PointXYZI& p : pts) c += test::position_d(p);
        return Eigen::Vector3d(c / static_cast<double>(pts.size()));
      };
      const Eigen::Vector3d c0 = centroid(shape);
      const Eigen::Vector3d c1 = centroid(moved_points);
      const Eigen::Matrix3d s0 = sym_matrix(base.f, kIndexCovariance).cast<double>() - c0 * c0.transpose();
      const Eigen::Matrix3d s1 = sym_matrix(moved.f, kIndexCovariance).cast<double>() - c1 * c1.transpose();
      // f3 holds c² (up to 400 m²) in float: compare the variances at that scale.
      const double scale = std::max(c0.squaredNorm(), c1.squaredNorm());
      CHECK((s1 - s0).cwiseAbs().maxCoeff() <= 2e-6 * scale + 1e-5);
      CHECK(block_differs(base.f, moved.f, kIndexCovariance, kSymmetricValues, 1.0));
    }
  }
}
