# Host-only code: KITTI formats, files, the otl command-line tool.
