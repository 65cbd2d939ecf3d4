#include "imm_pda.hpp"

#include <cmath>

namespace otl::track::detail {

StateVec state_difference(const StateVec& a, const StateVec& b) noexcept {
  StateVec d = a - b;
  d(kYaw) = wrap_angle(d(kYaw));
  return d;
}

void imm_mix(const float transition[kModelCount][kModelCount], const float mu[kModelCount],
             const ModelState in[kModelCount], ModelState out[kModelCount], float predicted[kModelCount]) noexcept {
  for (int j = 0; j < kModelCount; ++j) {
    float c = 0.0F;
    for (int i = 0; i < kModelCount; ++i) c += mu[i] * transition[i][j];
    predicted[j] = c;
    if (!(c > 0.0F)) {
      out[j] = in[j];
      continue;
    }
    float weight[kModelCount];
    StateVec x = StateVec::Zero();
    for (int i = 0; i < kModelCount; ++i) {
      weight[i] = mu[i] * transition[i][j] / c;
      x += weight[i] * in[i].x;
    }
    x(kYaw) = in[j].x(kYaw);
    StateCov p = StateCov::Zero();
    for (int i = 0; i < kModelCount; ++i) {
      const StateVec d = state_difference(in[i].x, x);
      p += weight[i] * (in[i].p + d * d.transpose());
    }
    out[j].x = x;
    out[j].p = symmetrized<float, kStateDim>(p);
  }
}

int most_probable(const float mu[kModelCount]) noexcept {
  int best = 0;
  for (int j = 1; j < kModelCount; ++j) {
    if (mu[j] > mu[best]) best = j;
  }
  return best;
}

void imm_merge(const ModelState models[kModelCount], const float mu[kModelCount], StateVec& x, StateCov& p) noexcept {
  float total = 0.0F;
  for (int j = 0; j < kModelCount; ++j) total += mu[j];
  if (!(total > 0.0F)) total = 1.0F;
  StateVec mean = StateVec::Zero();
  for (int j = 0; j < kModelCount; ++j) mean += (mu[j] / total) * models[j].x;
  mean(kYaw) = models[most_probable(mu)].x(kYaw);
  StateCov cov = StateCov::Zero();
  for (int j = 0; j < kModelCount; ++j) {
    const StateVec d = state_difference(models[j].x, mean);
    cov += (mu[j] / total) * (models[j].p + d * d.transpose());
  }
  x = mean;
  p = symmetrized<float, kStateDim>(cov);
}

void update_mode_probabilities(float mu[kModelCount], const float prior[kModelCount],
                               const float likelihood[kModelCount], float floor) noexcept {
  float total = 0.0F;
  for (int j = 0; j < kModelCount; ++j) total += likelihood[j] * prior[j];
  if (!(total > 0.0F) || !std::isfinite(total)) return;
  float updated[kModelCount];
  for (int j = 0; j < kModelCount; ++j) updated[j] = likelihood[j] * prior[j] / total;
  for (int j = 0; j < kModelCount; ++j) {
    mu[j] = updated[j] < floor ? floor : updated[j];
  }
}
bool gate_half_width_x(const PositionInnovation& inn, float gate_threshold, double& half_width) noexcept {
  // NIS = nu^T A nu with A = S^-1 = (a, b; b, c) is at least nu_x^2 (ac - b^2) / c whatever
  // nu_y, so z gates only where nu_x^2 < gamma c / (ac - b^2).  The float NIS differs from
  // that exact form by at most 4 ulp times (1 + |rho|) / (1 - |rho|) of it (rho = b / sqrt(ac)):
  // with rho^2 <= 0.998 below 0.05 %, so a bound 1 % wider in NIS (and 0.1 % in x, for the
  // rounding of nu_x) holds every z the NIS test can pass (tests/test_track_filter.cpp).
  const double a = static_cast<double>(inn.inverse(0, 0));
  const double c = static_cast<double>(inn.inverse(1, 1));
  const double b = 0.5 * (static_cast<double>(inn.inverse(0, 1)) + static_cast<double>(inn.inverse(1, 0)));
  const double det = a * c - b * b;
  if (!(a > 0.0) || !(c > 0.0) || !std::isfinite(det) || !(det > 0.002 * a * c)) return false;
  half_width = std::sqrt(1.01 * static_cast<double>(gate_threshold) * c / det) * 1.001;
  return std::isfinite(half_width);
}

float gate_volume(float det_s, const PdaParams& params) noexcept {
  const float pi = static_cast<float>(kPi);
  if (params.reference_likelihood) return pi * std::sqrt(params.gate_threshold * det_s);
  return pi * params.gate_threshold * std::sqrt(det_s);
}

float pda_update(ModelState& mode, const PositionInnovation& inn, const MeasVec* z, std::size_t count,
                 float gate_volume_m2, const PdaParams& params) noexcept {
  const float pd_pg = params.detection_probability * params.gate_probability;
  const KalmanGain& k = inn.gain;
  const StateCov shrunk = mode.p - k * inn.covariance * k.transpose();
  if (count == 0) {
    if (params.reference_missed_covariance) mode.p = symmetrized<float, kStateDim>(shrunk);
    return 1.0F - pd_pg;
  }
  if (count > kMaxGated) count = kMaxGated;  // callers pass at most max_gated_per_track <= kMaxGated
  const float m = static_cast<float>(count);
  const float clutter = 2.0F * m * (1.0F - pd_pg) / (params.gate_threshold * params.detection_probability);
  float evidence[kMaxGated];
  float evidence_sum = 0.0F;
  for (std::size_t i = 0; i < count; ++i) {
    evidence[i] = std::exp(-0.5F * inn.nis(z[i]));
    evidence_sum += evidence[i];
  }
  const float denominator = clutter + evidence_sum;
  const float beta_none = clutter / denominator;
  MeasVec combined = MeasVec::Zero();
  MeasCov spread = MeasCov::Zero();
  for (std::size_t i = 0; i < count; ++i) {
    const MeasVec nu = z[i] - inn.predicted;
    const float beta = evidence[i] / denominator;
    combined += beta * nu;
    spread += beta * (nu * nu.transpose());
  }
  spread -= combined * combined.transpose();
  mode.x += k * combined;
  mode.x(kYaw) = wrap_angle(mode.x(kYaw));
  mode.p = symmetrized<float, kStateDim>(beta_none * mode.p + (1.0F - beta_none) * shrunk +
                                         k * spread * k.transpose());
  // Per-mode likelihood; the common factor V^(m-1) of the textbook m-measurement form
  // cancels in the mode-probability update, leaving the m = 1 expression.
  const float two_pi = static_cast<float>(2.0 * kPi);
  const float normaliser = params.reference_likelihood ? std::sqrt(two_pi * inn.determinant)
                                                       : two_pi * std::sqrt(inn.determinant);
  return (1.0F - pd_pg) / gate_volume_m2 + params.detection_probability * (evidence_sum / m) / normaliser;
}

}  // namespace otl::track::detail
