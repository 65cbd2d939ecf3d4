# KITTI reader tests: filled in by the KITTI I/O work.
