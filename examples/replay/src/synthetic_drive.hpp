#pragma once
// The generator behind a synthetic Source (internal to otl::replay).

#include <memory>
#include <string>

#include "otl/kitti/oxts.hpp"
#include "otl/replay/source.hpp"
#include "otl/synth/generator.hpp"

namespace otl::replay {

/// The generator of a synthetic source and what loading a frame needs besides it.  Frames
/// are cheapest in order: a later frame steps the traffic over the ones between (no sweep);
/// an earlier one starts the drive again.
class SyntheticDrive {
 public:
  SyntheticDrive(const synth::SynthConfig& config, std::shared_ptr<const kitti::Calibration> calibration, bool labels)
      : config_(config), calibration_(std::move(calibration)), labels_(labels) {}

  int frames() const noexcept { return config_.frames; }
  /// Frame `position` (frame number = position), as the readers would load it from disk.
  bool load(std::size_t position, SourceFrame& out, std::string& error);

 private:
  void restart();
  /// The oxts record of the frame just stepped to (from the previous frame's speed).
  bool step_oxts(kitti::OxtsRecord& record, std::string& error);
  bool attach_labels(SourceFrame& out, std::string& error) const;
  bool attach_detections(SourceFrame& out, std::string& error) const;

  synth::SynthConfig config_;
  std::shared_ptr<const kitti::Calibration> calibration_;
  bool labels_ = true;
  std::unique_ptr<synth::Generator> generator_;
  synth::FrameOutput scratch_;
  double previous_speed_mps_ = 0.0;
  kitti::OxtsRecord first_;  ///< frame 0's record: the origin and Mercator scale of the poses
};

}  // namespace otl::replay
