# Cross build for 64-bit ARM Linux ECUs (Cortex-A53 class).  Tests run under qemu-user:
# there is no binfmt registration on the build machines, so ARM binaries never run
# directly; CMAKE_CROSSCOMPILING_EMULATOR makes ctest (and Catch2 test discovery) use qemu.
set(CMAKE_SYSTEM_NAME Linux)
set(CMAKE_SYSTEM_PROCESSOR aarch64)
set(CMAKE_C_COMPILER aarch64-linux-gnu-gcc)
set(CMAKE_CXX_COMPILER aarch64-linux-gnu-g++)
set(CMAKE_CXX_FLAGS_INIT "-mcpu=cortex-a53")
set(CMAKE_C_FLAGS_INIT "-mcpu=cortex-a53")
# Target sysroot first, then /usr so the architecture-independent header-only packages
# (Eigen, nanoflann, Catch2) are found; OTL_EXTRA_FIND_ROOTS adds staged install prefixes.
set(CMAKE_FIND_ROOT_PATH /usr/aarch64-linux-gnu /usr ${OTL_EXTRA_FIND_ROOTS})
set(CMAKE_FIND_ROOT_PATH_MODE_PROGRAM NEVER)
set(CMAKE_FIND_ROOT_PATH_MODE_LIBRARY ONLY)
set(CMAKE_FIND_ROOT_PATH_MODE_INCLUDE ONLY)
set(CMAKE_FIND_ROOT_PATH_MODE_PACKAGE ONLY)
find_program(OTL_QEMU qemu-aarch64 REQUIRED NO_CMAKE_FIND_ROOT_PATH)
set(CMAKE_CROSSCOMPILING_EMULATOR ${OTL_QEMU};-L;/usr/aarch64-linux-gnu)
