#include "command.hpp"

#include <cstdio>

#include "otl/synth/options.hpp"

namespace otl::cli {

const std::vector<Command>& commands() {
  // Later commands (cluster, features, orf-curve, track, synth, replay, model) add a row here.
  static const std::vector<Command> table = {
      {"info", "summarise a KITTI tracking, object or raw directory",
       "usage: otl info PATH\n"
       "\n"
       "PATH is a KITTI tracking training dir (.../tracking/training), an object training dir\n"
       "(.../object/training), a raw date or drive dir (.../raw/2011_09_26[/<drive>]), or a dataset\n"
       "root holding tracking/, object/, raw/ and detections/tracking/training/.  Prints, per group:\n"
       "frames, points per frame (min/median/max), non-finite points, labels per class, LiDAR\n"
       "points inside the labelled boxes, detections per class per detector file, and a\n"
       "calibration summary.  A malformed file is reported as file:line: what, exit code 1.\n",
       run_info, false},
      {"write-sample", "write a tiny synthetic KITTI tracking directory (demo fallback)",
       "usage: otl write-sample DIR\n"
       "\n"
       "Writes a synthetic tracking-format directory to DIR: velodyne/0000/000000..000002.bin\n"
       "(a ground plane and one box-shaped car, fixed seed), calib/0000.txt, label_02/0000.txt\n"
       "and oxts/0000.txt, so `otl info DIR` has something to read without the KITTI data.\n",
       run_write_sample, true},
      {"synth", "write a synthetic KITTI-format drive with ground truth and simulated detections",
       otl::synth::usage(), run_synth, false},
  };
  return table;
}

static const Command* find_command(const char* name) {
  for (const Command& command : commands()) {
    if (std::string(command.name) == name) return &command;
  }
  return nullptr;
}

int usage_error(const char* command_name, const std::string& message) {
  std::fprintf(stderr, "otl %s: %s\n", command_name, message.c_str());
  const Command* command = find_command(command_name);
  if (command != nullptr) std::fputs(command->usage, stderr);
  return kExitUsage;
}

bool positional_only(const char* command_name, const Args& args, Args& positional, int& exit_code) {
  for (const std::string& arg : args) {
    if (arg.size() > 1 && arg[0] == '-') {
      exit_code = usage_error(command_name, "unknown option " + arg);
      return false;
    }
    positional.push_back(arg);
  }
  return true;
}

}  // namespace otl::cli
