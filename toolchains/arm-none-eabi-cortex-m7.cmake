# Bare-metal Cortex-M7 (hard float, double-precision FPU) with picolibc and semihosting.
# The image runs under qemu-system-arm -M mps2-an500; main()'s exit code reaches ctest
# through semihosting (--crt0=semihost, or qemu never exits).  ctest appends the ELF path,
# so the emulator command ends with -kernel.
set(CMAKE_SYSTEM_NAME Generic)
set(CMAKE_SYSTEM_PROCESSOR arm)
set(CMAKE_C_COMPILER arm-none-eabi-gcc)
set(CMAKE_CXX_COMPILER arm-none-eabi-g++)
set(CMAKE_TRY_COMPILE_TARGET_TYPE STATIC_LIBRARY)
set(_otl_m7 "-mcpu=cortex-m7 -mthumb -mfpu=fpv5-d16 -mfloat-abi=hard")
set(CMAKE_CXX_FLAGS_INIT "${_otl_m7} --specs=picolibcpp.specs -fno-exceptions -fno-rtti -fno-threadsafe-statics")
set(CMAKE_C_FLAGS_INIT "${_otl_m7} --specs=picolibc.specs")
# No --specs here: CMake passes CMAKE_CXX_FLAGS to the link too, and a specs file given
# twice is an error ("attempt to rename spec 'link' to already defined spec").
set(CMAKE_EXE_LINKER_FLAGS_INIT
    "--oslib=semihost --crt0=semihost -Wl,--gc-sections \
-Wl,--defsym=__flash=0x0 -Wl,--defsym=__flash_size=0x400000 \
-Wl,--defsym=__ram=0x20000000 -Wl,--defsym=__ram_size=0x400000 -Wl,--defsym=__stack_size=0x10000")
# Header-only host packages (Eigen) are architecture-independent.
set(CMAKE_FIND_ROOT_PATH /usr)
set(CMAKE_FIND_ROOT_PATH_MODE_PROGRAM NEVER)
set(CMAKE_FIND_ROOT_PATH_MODE_LIBRARY ONLY)
set(CMAKE_FIND_ROOT_PATH_MODE_INCLUDE ONLY)
set(CMAKE_FIND_ROOT_PATH_MODE_PACKAGE ONLY)
find_program(OTL_QEMU_SYSTEM qemu-system-arm REQUIRED NO_CMAKE_FIND_ROOT_PATH)
set(CMAKE_CROSSCOMPILING_EMULATOR ${OTL_QEMU_SYSTEM};-M;mps2-an500;-cpu;cortex-m7;-nographic;-monitor;none;-serial;none;-semihosting-config;enable=on,target=native;-kernel)
