#pragma once
// IMM mixing / merging and the PDA update of one mode (private to otl::track).
// docs/design/track.md (IMM, Gating and PDA).

#include <cstddef>

#include "otl/track/tracker.hpp"

namespace otl::track::detail {

/// Difference a - b with the heading component wrapped.
StateVec state_difference(const StateVec& a, const StateVec& b) noexcept;

/// IMM interaction: the mixed initial condition of every mode.  The heading of mode j is
/// kept from mode j (the reference does not average angles); heading differences in the
/// spread terms are wrapped.
/// predicted[j] receives c_j = sum_i mu_i Pi_ij (the predicted mode probability).
void imm_mix(const float transition[kModelCount][kModelCount], const float mu[kModelCount],
             const ModelState in[kModelCount], ModelState out[kModelCount], float predicted[kModelCount]) noexcept;

/// Index of the largest mode probability (first on ties).
int most_probable(const float mu[kModelCount]) noexcept;

/// IMM combination: x = sum mu_j x_j / sum mu (heading then taken from the most probable
/// mode), P = sum mu_j (P_j + d_j d_j^T) / sum mu with wrapped heading differences.
void imm_merge(const ModelState models[kModelCount], const float mu[kModelCount], StateVec& x, StateCov& p) noexcept;

/// mu_j <- Lambda_j prior_j / sum_k Lambda_k prior_k, then each floored at floor (no
/// renormalisation after the floor).  prior is the previous posterior mu (reference) or the
/// predicted c_j (textbook).  Unchanged when the sum is not positive and finite.
void update_mode_probabilities(float mu[kModelCount], const float prior[kModelCount],
                               const float likelihood[kModelCount], float floor) noexcept;

struct PdaParams {
  float gate_threshold = 9.22F;
  float gate_probability = 0.99F;
  float detection_probability = 0.9F;
  bool reference_missed_covariance = true;
  bool reference_likelihood = true;
};

/// Gate volume from the gating innovation's det S: pi sqrt(gamma det S) (reference) or
/// pi gamma sqrt(det S) (the area of the 2-D gate ellipse).
float gate_volume(float det_s, const PdaParams& params) noexcept;

/// PDA update of one mode with the gated measurements z[0..count) (tracking frame) and
/// that mode's innovation; returns the mode likelihood Lambda_j.
float pda_update(ModelState& mode, const PositionInnovation& inn, const MeasVec* z, std::size_t count,
                 float gate_volume_m2, const PdaParams& params) noexcept;

}  // namespace otl::track::detail
