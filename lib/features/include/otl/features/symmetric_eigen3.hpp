#pragma once
// Eigen-decomposition of a symmetric 3x3 float matrix: fixed size, no heap, deterministic.
// Cyclic Jacobi, kJacobiSweeps sweeps (it stops earlier only once the matrix is exactly
// diagonal, when the remaining sweeps would change nothing), using only + - * / and sqrt
// (IEEE exact), so with -ffp-contract=off every platform computes the same bits.
//   - eigenvalues sorted decreasing (ties keep the solver's order, itself deterministic);
//   - each eigenvector has unit length and its largest-magnitude component positive (the
//     first such component on a tie), so the sign is fixed.
// Exposed (in detail) because the tests check it against a double-precision oracle.

#include <cstddef>

#include "otl/core/geometry.hpp"

namespace otl::features::detail {

/// A symmetric 3x3 matrix as its upper triangle, in the f3/f4 order.
struct Sym3 {
  float xx = 0.0F;
  float xy = 0.0F;
  float xz = 0.0F;
  float yy = 0.0F;
  float yz = 0.0F;
  float zz = 0.0F;

  float trace() const noexcept { return xx + yy + zz; }
};

struct SymmetricEigen3 {
  Vec3f values = Vec3f::Zero();      ///< decreasing
  Mat3f vectors = Mat3f::Identity(); ///< column k is the unit eigenvector of values(k)
  /// vectorsᵀ A vectors as the solver left it: its diagonal is `values`, its off-diagonal
  /// the residual of the last sweep (0 or round-off).
  Sym3 rotated;
};

/// Number of cyclic Jacobi sweeps (3 rotations each); float converges in 3 to 5.
constexpr int kJacobiSweeps = 8;

SymmetricEigen3 symmetric_eigen3(const Sym3& a) noexcept;

/// Matrices solved together by symmetric_eigen3_batch (longer batches run in chunks).
constexpr std::size_t kEigenBatch = 10;

/// out[i] = symmetric_eigen3(matrices[i]) bit for bit, for i < count; the solves run
/// interleaved, which hides most of each rotation's sqrt and division latency.
void symmetric_eigen3_batch(const Sym3* matrices, std::size_t count, SymmetricEigen3* out) noexcept;

}  // namespace otl::features::detail
