# The instruction set of the numeric kernels (sgcore, sgrender). SPARSEGRID_ARCH picks it and
# SPARSEGRID_ARCH_FLAGS receives the compiler flags:
#   auto       x86-64-v3 where the configuring machine runs it, else the compiler's baseline, so a
#              build never holds instructions the machine it was made on lacks
#   x86-64-v3  AVX2, FMA, BMI2 (Haswell, Zen and later)
#   native     this machine's CPU exactly; not always faster (on an AVX-512 Xeon it evaluated
#              level-12 grids 1.4x slower than x86-64-v3)
#   none       the compiler's baseline
# SPARSEGRID_HAS_X86_64_V3 says whether the compiler and this machine both take x86-64-v3;
# SPARSEGRID_NATIVE_MARCH names the CPU that -march=native means here (GCC only, else empty).
include(CheckCXXCompilerFlag)

set(SPARSEGRID_ARCH auto CACHE STRING "Instruction set of the numeric kernels: auto, x86-64-v3, native or none")
set_property(CACHE SPARSEGRID_ARCH PROPERTY STRINGS auto x86-64-v3 native none)

check_cxx_compiler_flag(-march=x86-64-v3 SPARSEGRID_COMPILER_HAS_X86_64_V3)
check_cxx_compiler_flag(-march=native SPARSEGRID_COMPILER_HAS_NATIVE)
set(SPARSEGRID_HAS_X86_64_V3 OFF)
if(SPARSEGRID_COMPILER_HAS_X86_64_V3 AND NOT CMAKE_CROSSCOMPILING)
  # Compiled for the baseline, so it runs on any x86-64 and only asks the CPU.
  try_run(sparsegrid_cpu_v3_exit sparsegrid_cpu_v3_compiled
    "${CMAKE_BINARY_DIR}/CMakeFiles/sgCpuHasX86_64_v3" "${CMAKE_CURRENT_LIST_DIR}/sgCpuHasX86_64_v3.cxx")
  if(sparsegrid_cpu_v3_compiled AND sparsegrid_cpu_v3_exit EQUAL 0)
    set(SPARSEGRID_HAS_X86_64_V3 ON)
  endif()
endif()

set(SPARSEGRID_NATIVE_MARCH)
if(SPARSEGRID_COMPILER_HAS_NATIVE AND CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
  execute_process(COMMAND "${CMAKE_CXX_COMPILER}" -march=native -Q --help=target
    OUTPUT_VARIABLE target_help ERROR_QUIET)
  if(target_help MATCHES "-march=[ \t]+([^ \t\n]+)")
    set(SPARSEGRID_NATIVE_MARCH "${CMAKE_MATCH_1}")
  endif()
  unset(target_help)
endif()

set(SPARSEGRID_ARCH_FLAGS)
if(SPARSEGRID_ARCH STREQUAL "auto")
  if(SPARSEGRID_HAS_X86_64_V3)
    set(SPARSEGRID_ARCH_FLAGS -march=x86-64-v3)
    set(why "this CPU has AVX2, FMA and BMI2")
  else()
    set(why "the compiler or this CPU lacks x86-64-v3 (AVX2, FMA, BMI2)")
  endif()
elseif(SPARSEGRID_ARCH STREQUAL "x86-64-v3")
  if(NOT SPARSEGRID_COMPILER_HAS_X86_64_V3)
    message(FATAL_ERROR "SPARSEGRID_ARCH=x86-64-v3: ${CMAKE_CXX_COMPILER} does not take -march=x86-64-v3")
  endif()
  set(SPARSEGRID_ARCH_FLAGS -march=x86-64-v3)
  set(why "as asked")
  if(NOT SPARSEGRID_HAS_X86_64_V3)
    set(why "as asked; this machine cannot run it")
  endif()
elseif(SPARSEGRID_ARCH STREQUAL "native")
  if(NOT SPARSEGRID_COMPILER_HAS_NATIVE)
    message(FATAL_ERROR "SPARSEGRID_ARCH=native: ${CMAKE_CXX_COMPILER} does not take -march=native")
  endif()
  set(SPARSEGRID_ARCH_FLAGS -march=native)
  set(why "as asked")
  if(SPARSEGRID_NATIVE_MARCH)
    string(APPEND why "; native is ${SPARSEGRID_NATIVE_MARCH}")
  endif()
elseif(SPARSEGRID_ARCH STREQUAL "none")
  set(why "as asked")
else()
  message(FATAL_ERROR "SPARSEGRID_ARCH is '${SPARSEGRID_ARCH}'; use auto, x86-64-v3, native or none")
endif()
if(SPARSEGRID_ARCH_FLAGS)
  message(STATUS "Numeric kernels: ${SPARSEGRID_ARCH_FLAGS} (SPARSEGRID_ARCH=${SPARSEGRID_ARCH}: ${why})")
else()
  message(STATUS "Numeric kernels: the compiler's baseline, no -march (SPARSEGRID_ARCH=${SPARSEGRID_ARCH}: ${why})")
endif()
unset(why)
