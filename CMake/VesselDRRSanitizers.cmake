# Sanitizer and fuzzing builds. Both options change the flags of every target in the tree, so this
# file is included before the modules are added.
#
# VesselDRR_ENABLE_SANITIZERS: AddressSanitizer + UndefinedBehaviorSanitizer (GCC or clang). Any
#   undefined behaviour aborts (-fno-sanitize-recover=all) so that it fails the test that hit it
#   instead of scrolling past in a log. ITK, Eigen's compiled parts and the standard library are not
#   instrumented; the tests run with the options and suppressions below (Testing/Sanitizers/).
# VesselDRR_BUILD_FUZZERS: libFuzzer targets in Testing/Fuzz (clang only). Libraries are compiled
#   with -fsanitize=fuzzer-no-link (coverage instrumentation without libFuzzer's main) and the fuzz
#   executables link -fsanitize=fuzzer. Fuzzing without ASan/UBSan finds only crashes, so this option
#   turns the sanitizers on too.
option(VesselDRR_ENABLE_SANITIZERS "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(VesselDRR_BUILD_FUZZERS "Build the libFuzzer targets in Testing/Fuzz (clang; implies the sanitizers)" OFF)

set(VDRR_SANITIZER_ENV "")
if(VesselDRR_BUILD_FUZZERS)
  if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
    message(FATAL_ERROR "VesselDRR_BUILD_FUZZERS needs clang (libFuzzer), not ${CMAKE_CXX_COMPILER_ID}: "
      "configure a separate build directory with CC=clang CXX=clang++ (Tools/run fuzz does)")
  endif()
  set(VesselDRR_ENABLE_SANITIZERS ON CACHE BOOL "Build with AddressSanitizer and UndefinedBehaviorSanitizer" FORCE)
  add_compile_options(-fsanitize=fuzzer-no-link)
  # Debian's ITK headers refuse clang; see the header for the work-around.
  add_compile_options(-include ${PROJECT_SOURCE_DIR}/Testing/Fuzz/vdrrItkClangCompat.h)
endif()

if(VesselDRR_ENABLE_SANITIZERS)
  # Meant for an optimised build with assertions on (Tools/run sanitize: RelWithDebInfo as -O2 -g):
  # -g and the frame pointers keep the reports' stacks readable.
  set(VDRR_SANITIZE_FLAGS -fsanitize=address,undefined -fno-sanitize-recover=all -fno-omit-frame-pointer)
  add_compile_options(${VDRR_SANITIZE_FLAGS} -g)
  add_link_options(-fsanitize=address,undefined)
  # Run-time options for every test, set in ctest's environment by a script ctest includes (so
  # that a plain `ctest` in this build directory gets them; a variable already set wins): leaks fail
  # the test; a UBSan report prints its stack. The suppression files name code VesselDRR does not
  # build (ITK, system libraries) and say why.
  set(VDRR_SANITIZER_DIR ${PROJECT_SOURCE_DIR}/Testing/Sanitizers)
  set(VDRR_SANITIZER_ENV
    "ASAN_OPTIONS=detect_leaks=1:check_initialization_order=1:strict_init_order=1"
    "LSAN_OPTIONS=suppressions=${VDRR_SANITIZER_DIR}/lsan.supp:print_suppressions=0"
    "UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1:suppressions=${VDRR_SANITIZER_DIR}/ubsan.supp")
  set(script "")
  foreach(assignment IN LISTS VDRR_SANITIZER_ENV)
    string(FIND "${assignment}" "=" equals)
    string(SUBSTRING "${assignment}" 0 ${equals} variable)
    math(EXPR equals "${equals} + 1")
    string(SUBSTRING "${assignment}" ${equals} -1 value)
    string(APPEND script "if(NOT DEFINED ENV{${variable}})\n  set(ENV{${variable}} \"${value}\")\nendif()\n")
  endforeach()
  file(WRITE ${PROJECT_BINARY_DIR}/vdrrSanitizerEnvironment.cmake "${script}")
  set_property(DIRECTORY ${PROJECT_SOURCE_DIR} APPEND PROPERTY TEST_INCLUDE_FILES
    ${PROJECT_BINARY_DIR}/vdrrSanitizerEnvironment.cmake)
endif()
