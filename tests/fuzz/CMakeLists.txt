# libFuzzer targets: filled in by the KITTI I/O work.
