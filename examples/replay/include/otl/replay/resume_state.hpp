#pragma once
// resume.state: the one atomic file `otl replay --resume` continues from (docs/replay.md).
//
//   "OTLRESUME\n"  u32 format  u32 parts  { u64 size, bytes } x parts  u32 CRC-32
//
// little-endian through core byte_io; the CRC covers every byte before it.  The parts, in
// order: the progress JSON, the pipeline's checkpoint, the gt_balanced_teacher's
// checkpoint.  samples.libsvm and tracks.txt are not copied in (format 2 held them, so the
// state and the process grew with the drive): they are streamed to disk as the frames run,
// and the progress holds each one's length and CRC-32 at the checkpoint ("streams"); a
// resume checks the file's first bytes against them and cuts the rest.  Decoding checks
// the magic, the format, the CRC and the part count before anything is used; the progress
// fields are checked by check_progress() against the run being resumed.

#include <cstdint>
#include <string>
#include <vector>

#include "otl/report/json.hpp"

namespace otl::replay::detail {

constexpr std::uint32_t kResumeFormat = 3;

/// The outputs a run streams to disk frame by frame (their marks are in the progress).
constexpr const char* kStreamedOutputs[] = {"samples.libsvm", "tracks.txt"};

/// Where a streamed output stood at a checkpoint: its length and the CRC-32 of those bytes.
struct StreamMark {
  std::uint64_t bytes = 0;
  std::uint32_t crc32 = 0;
};

struct ResumeState {
  report::Json progress;
  std::vector<std::uint8_t> checkpoint;
  std::vector<std::uint8_t> teacher;
};

std::vector<std::uint8_t> encode_resume_state(const ResumeState& state);

/// False with what is wrong ("not an otl replay resume file", "damaged: CRC ...", "format 1
/// was written by an older otl; this one reads format 3" ...).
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

/// progress "streams" entry of a mark, and back (after check_progress() accepted it).
report::Json stream_mark_json(const StreamMark& mark);
StreamMark stream_mark_of(const report::Json& progress, const std::string& output);

/// Checks every progress field before use: version, the identity, frames_done an integer
/// in [0, train_frames], finished a boolean, a stream mark (bytes <= 2^53, crc32 < 2^32) for
/// each of kStreamedOutputs, prequential a classes x classes matrix of
/// integers <= 2^53, curve points with finite non-negative numbers (counts integral and
/// <= 2^53).  False with what is wrong.
bool check_progress(const report::Json& progress, const ResumeIdentity& expected, std::string& error);

}  // namespace otl::replay::detail
