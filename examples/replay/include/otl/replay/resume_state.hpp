#pragma once
// resume.state: the one atomic file `otl replay --resume` continues from (docs/replay.md).
//
//   "OTLRESUME\n"  u32 format  u32 parts  { u64 size, bytes } x parts  u32 CRC-32
//
// little-endian through core byte_io; the CRC covers every byte before it.  The parts, in
// order: the progress JSON, the pipeline's checkpoint, the gt_balanced_teacher's
// checkpoint, samples.libsvm and tracks.txt as they were at the checkpoint.  Decoding checks
// the magic, the format, the CRC and the part count before anything is used; the progress
// fields are checked by check_progress() against the run being resumed.

#include <cstdint>
#include <string>
#include <vector>

#include "otl/report/json.hpp"

namespace otl::replay::detail {

constexpr std::uint32_t kResumeFormat = 2;

struct ResumeState {
  report::Json progress;
  std::vector<std::uint8_t> checkpoint;
  std::vector<std::uint8_t> teacher;
  std::string samples;
  std::string tracks;
};

std::vector<std::uint8_t> encode_resume_state(const ResumeState& state);

/// False with what is wrong ("not an otl replay resume file", "damaged: CRC ...", "format 1
/// was written by an older otl; this one reads format 2" ...).
bool decode_resume_state(const std::vector<std::uint8_t>& bytes, ResumeState& out, std::string& error);

/// What a resume state must agree with: the dataset and split of the run being resumed.
struct ResumeIdentity {
  std::string dir;
  std::string sequence;
  std::uint64_t train_frames = 0;
  std::int64_t first_frame = 0;  ///< frame number of the first training frame
  std::int64_t last_frame = 0;
  std::uint64_t classes = 0;
};
report::Json identity_json(const ResumeIdentity& id);

/// A count check_progress() accepted (an integer <= 2^53 in any JSON number type) as uint64.
std::uint64_t count_value(const report::Json& v);

/// Checks every progress field before use: version, the identity, frames_done an integer
/// in [0, train_frames], finished a boolean, prequential a classes x classes matrix of
/// integers <= 2^53, curve points with finite non-negative numbers (counts integral and
/// <= 2^53).  False with what is wrong.
bool check_progress(const report::Json& progress, const ResumeIdentity& expected, std::string& error);

}  // namespace otl::replay::detail
