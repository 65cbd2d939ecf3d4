#pragma once
// A text output of a replay run (samples.libsvm, tracks.txt) grown frame by frame on disk,
// never held in memory (issue 15: the host replay's memory must not grow with the drive).
//
// While the run goes on the text is in DIR/NAME.stream (appended through a fixed buffer);
// publish() renames it to DIR/NAME when the run stops (finished or interrupted).  At every
// checkpoint sync() makes it durable and mark() is what resume.state records: its length
// and the CRC-32 of those bytes.  resume() takes the file back (NAME.stream, or NAME after
// an interrupted run), checks that its first mark.bytes bytes still have the recorded CRC
// and cuts what a killed run wrote after the checkpoint.

#include <string>

#include "otl/core/crc32.hpp"
#include "otl/posix/file.hpp"
#include "otl/replay/resume_state.hpp"

namespace otl::replay::detail {

class TextStream {
 public:
  /// A new empty output in dir (an old NAME.stream is cut to 0 bytes).
  bool start(const std::string& dir, const std::string& name, std::string& error);
  /// The output as it was at mark (see above); false with what is wrong, naming the file.
  bool resume(const std::string& dir, const std::string& name, const StreamMark& mark, std::string& error);
  bool append(const std::string& text, std::string& error);
  /// Everything appended so far is on disk.
  bool sync(std::string& error) { return file_.sync(error); }
  StreamMark mark() const noexcept { return StreamMark{bytes_, crc_.value()}; }
  /// sync(), close and rename NAME.stream to NAME (replacing an older NAME).
  bool publish(std::string& error);
  /// DIR/NAME: where the output is once published.
  const std::string& final_path() const noexcept { return final_; }

 private:
  void name_files(const std::string& dir, const std::string& name);
  posix::AppendFile file_;
  std::string final_;
  std::string stream_;
  std::uint64_t bytes_ = 0;
  Crc32 crc_;
};

}  // namespace otl::replay::detail
