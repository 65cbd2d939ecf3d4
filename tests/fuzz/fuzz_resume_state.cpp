// libFuzzer target: resume.state decoding (magic, format, parts, CRC) and the progress
// checks of `otl replay --resume`, on arbitrary bytes as given and with the CRC resealed.
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "fuzz_support.hpp"
#include "otl/replay/resume_state.hpp"

namespace {

void decode(const std::vector<std::uint8_t>& bytes) {
  otl::replay::detail::ResumeState state;
  std::string error;
  if (!otl::replay::detail::decode_resume_state(bytes, state, error)) {
    if (error.empty()) __builtin_trap();  // a refusal always says why
    return;
  }
  otl::replay::detail::ResumeIdentity id;
  id.dir = "/data/kitti/tracking/training";
  id.sequence = "0000";
  id.train_frames = 10;
  id.first_frame = 0;
  id.last_frame = 9;
  id.classes = 4;
  if (!otl::replay::detail::check_progress(state.progress, id, error)) {
    if (error.empty()) __builtin_trap();
    return;
  }
  // What the resume then reads: counts accepted by check_progress convert without overflow.
  if (const otl::report::Json* done = state.progress.find("frames_done")) {
    if (otl::replay::detail::count_value(*done) > id.train_frames) __builtin_trap();
  }
  // Re-encoded, the state decodes again.
  otl::replay::detail::ResumeState again;
  if (!otl::replay::detail::decode_resume_state(otl::replay::detail::encode_resume_state(state), again, error)) {
    __builtin_trap();
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  decode(std::vector<std::uint8_t>(data, data + size));
  decode(otl::fuzz::with_crc_resealed(data, size));
  return 0;
}
