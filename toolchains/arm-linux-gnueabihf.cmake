# Cross build for 32-bit ARM Linux ECUs (ARMv7-A, NEON, hard float).  -mfpu=neon lets GCC
# use NEON for integer loops; Eigen runs its scalar (IEEE) code on 32-bit ARM, because its
# NEON float division is a reciprocal estimate (top-level CMakeLists.txt, OTL_EIGEN_SCALAR).
# Tests run under qemu-arm through CMAKE_CROSSCOMPILING_EMULATOR (no binfmt here).
set(CMAKE_SYSTEM_NAME Linux)
set(CMAKE_SYSTEM_PROCESSOR arm)
set(CMAKE_C_COMPILER arm-linux-gnueabihf-gcc)
set(CMAKE_CXX_COMPILER arm-linux-gnueabihf-g++)
# -Wno-psabi: GCC notes that std::pair passing changed in GCC 7.1 (irrelevant: one compiler builds all).
set(CMAKE_CXX_FLAGS_INIT "-mcpu=cortex-a9 -mfpu=neon -mfloat-abi=hard -Wno-psabi")
set(CMAKE_C_FLAGS_INIT "-mcpu=cortex-a9 -mfpu=neon -mfloat-abi=hard")
set(CMAKE_FIND_ROOT_PATH /usr/arm-linux-gnueabihf /usr ${OTL_EXTRA_FIND_ROOTS})
set(CMAKE_FIND_ROOT_PATH_MODE_PROGRAM NEVER)
set(CMAKE_FIND_ROOT_PATH_MODE_LIBRARY ONLY)
set(CMAKE_FIND_ROOT_PATH_MODE_INCLUDE ONLY)
set(CMAKE_FIND_ROOT_PATH_MODE_PACKAGE ONLY)
find_program(OTL_QEMU qemu-arm REQUIRED NO_CMAKE_FIND_ROOT_PATH)
set(CMAKE_CROSSCOMPILING_EMULATOR ${OTL_QEMU};-L;/usr/arm-linux-gnueabihf)
