# Sanitizer and fuzzing builds (docs/hardening.md). Included before the
# libraries so that every edgetrack target is instrumented.
#
# EDGETRACK_SANITIZE=ON: AddressSanitizer + UndefinedBehaviorSanitizer with
#   every UB report fatal (-fno-sanitize-recover=all), so a finding fails the
#   test and CI. GCC or clang. scripts/test_sanitize.sh builds it in build-asan/.
# EDGETRACK_FUZZ=ON (clang only, implies EDGETRACK_SANITIZE): also adds
#   coverage instrumentation (-fsanitize=fuzzer-no-link) to the libraries and
#   builds the libFuzzer executables of fuzz/ (fuzz_<target>).
option(EDGETRACK_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(EDGETRACK_FUZZ "Build the libFuzzer targets of fuzz/ (clang; implies EDGETRACK_SANITIZE)" OFF)

if(EDGETRACK_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
    message(FATAL_ERROR "EDGETRACK_FUZZ=ON needs clang (libFuzzer): -DCMAKE_CXX_COMPILER=clang++-14")
  endif()
  set(EDGETRACK_SANITIZE ON CACHE BOOL "" FORCE)
endif()

if(EDGETRACK_SANITIZE)
  # -O1: ASan's reports stay readable and the tests fast enough for CI.
  set(_san -fsanitize=address,undefined -fno-sanitize-recover=all -fno-omit-frame-pointer)
  add_compile_options(${_san} -O1 -g)
  add_link_options(${_san})
  if(EDGETRACK_FUZZ)
    add_compile_options(-fsanitize=fuzzer-no-link)
  endif()
endif()
