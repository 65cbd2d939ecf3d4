#include "otl/features/symmetric_eigen3.hpp"

#include <cmath>
#include <cstddef>

namespace otl::features::detail {
namespace {

constexpr float kNegligible = 1e-7F;  // about float epsilon

struct Work {
  float a[3][3];  // the matrix being diagonalised (kept symmetric)
  float v[3][3];  // accumulated rotations; column k converges to eigenvector k
};

Work start(const Sym3& m) noexcept {
  Work w{{{m.xx, m.xy, m.xz}, {m.xy, m.yy, m.yz}, {m.xz, m.yz, m.zz}},
         {{1.0F, 0.0F, 0.0F}, {0.0F, 1.0F, 0.0F}, {0.0F, 0.0F, 1.0F}}};
  return w;
}

/// tan of the Jacobi angle that zeroes a[p][q], the root of magnitude <= 1 (Numerical
/// Recipes §11.1): t = sgn(θ) / (|θ| + sqrt(θ² + 1)) with θ = d / a_pq, d = (a_qq − a_pp) / 2,
/// multiplied through by |a_pq| to save the division for θ.  Needs |d|, |a_pq| < 1e19
/// (squares stay finite); the extractor's coordinate bound keeps scatters far below.
float jacobi_tangent(float app, float aqq, float apq) noexcept {
  const float d = 0.5F * (aqq - app);
  const float t = apq / (std::fabs(d) + std::sqrt(d * d + apq * apq));
  return d < 0.0F ? -t : t;
}

/// One Jacobi rotation in the (p, q) plane; a no-op when a[p][q] is already 0.
void rotate(Work& w, int p, int q) noexcept {
  const float apq = w.a[p][q];
  const float app = w.a[p][p];
  const float aqq = w.a[q][q];
  // Clear (without rotating) an element at float round-off level of its diagonal pair:
  // dropping it moves the eigenvalues by at most |apq|, no more than float rounding
  // already does, and saves the sweeps that would only polish noise.
  if (std::fabs(apq) <= kNegligible * (std::fabs(app) + std::fabs(aqq))) {
    w.a[p][q] = 0.0F;
    w.a[q][p] = 0.0F;
    return;
  }
  const float t = jacobi_tangent(app, aqq, apq);
  const float c = 1.0F / std::sqrt(t * t + 1.0F);
  const float s = t * c;
  w.a[p][p] -= t * apq;
  w.a[q][q] += t * apq;
  w.a[p][q] = 0.0F;
  w.a[q][p] = 0.0F;
  const int r = 3 - p - q;  // the third index
  const float arp = w.a[r][p];
  const float arq = w.a[r][q];
  w.a[r][p] = w.a[p][r] = c * arp - s * arq;
  w.a[r][q] = w.a[q][r] = s * arp + c * arq;
  for (int row = 0; row < 3; ++row) {
    const float g = w.v[row][p];
    const float h = w.v[row][q];
    w.v[row][p] = c * g - s * h;
    w.v[row][q] = s * g + c * h;
  }
}

bool diagonal(const Work& w) noexcept {
  return w.a[0][1] == 0.0F && w.a[0][2] == 0.0F && w.a[1][2] == 0.0F;
}

/// Order of the diagonal entries by decreasing value; ties keep index order.
void decreasing_order(const Work& w, int order[3]) noexcept {
  order[0] = 0;
  order[1] = 1;
  order[2] = 2;
  for (int i = 1; i < 3; ++i) {
    for (int j = i; j > 0 && w.a[order[j]][order[j]] > w.a[order[j - 1]][order[j - 1]]; --j) {
      const int swap = order[j];
      order[j] = order[j - 1];
      order[j - 1] = swap;
    }
  }
}

/// +1 or -1 so that column `column` of v, times it, has its largest-magnitude entry positive.
float sign_fix(const Work& w, int column) noexcept {
  int largest = 0;
  for (int row = 1; row < 3; ++row) {
    if (std::fabs(w.v[row][column]) > std::fabs(w.v[largest][column])) largest = row;
  }
  return w.v[largest][column] < 0.0F ? -1.0F : 1.0F;
}

/// Sorted, sign-fixed result of a finished Work.
SymmetricEigen3 result_of(const Work& w) noexcept {
  int order[3];
  decreasing_order(w, order);
  float sign[3];
  for (int k = 0; k < 3; ++k) sign[k] = sign_fix(w, order[k]);

  SymmetricEigen3 out;
  for (int k = 0; k < 3; ++k) {
    out.values(k) = w.a[order[k]][order[k]];
    for (int row = 0; row < 3; ++row) out.vectors(row, k) = sign[k] * w.v[row][order[k]];
  }
  // The residual in the sorted, sign-fixed basis: entry (i, j) picks up both signs.
  const auto residual = [&](int i, int j) { return sign[i] * sign[j] * w.a[order[i]][order[j]]; };
  out.rotated = Sym3{out.values(0), residual(0, 1), residual(0, 2), out.values(1), residual(1, 2), out.values(2)};
  return out;
}

}  // namespace

SymmetricEigen3 symmetric_eigen3(const Sym3& m) noexcept {
  SymmetricEigen3 out;
  symmetric_eigen3_batch(&m, 1, &out);
  return out;
}

void symmetric_eigen3_batch(const Sym3* matrices, std::size_t count, SymmetricEigen3* out) noexcept {
  for (std::size_t begin = 0; begin < count; begin += kEigenBatch) {
    const std::size_t n = count - begin < kEigenBatch ? count - begin : kEigenBatch;
    Work w[kEigenBatch];
    for (std::size_t i = 0; i < n; ++i) w[i] = start(matrices[begin + i]);
    // Every matrix gets the same sweeps until all are diagonal: a sweep of a matrix that
    // is already exactly diagonal changes nothing (every rotation is the no-op clear), so
    // each result has the bits of its own early-stopping solve, while the independent
    // solves of the batch overlap in the pipeline instead of waiting on one sqrt chain.
    for (int sweep = 0; sweep < kJacobiSweeps; ++sweep) {
      bool all_diagonal = true;
      for (std::size_t i = 0; i < n; ++i) all_diagonal = all_diagonal && diagonal(w[i]);
      if (all_diagonal) break;
      for (std::size_t i = 0; i < n; ++i) rotate(w[i], 0, 1);
      for (std::size_t i = 0; i < n; ++i) rotate(w[i], 0, 2);
      for (std::size_t i = 0; i < n; ++i) rotate(w[i], 1, 2);
    }
    for (std::size_t i = 0; i < n; ++i) out[begin + i] = result_of(w[i]);
  }
}

}  // namespace otl::features::detail
