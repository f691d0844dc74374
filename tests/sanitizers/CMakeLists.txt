# ThreadSanitizer (DOR_SANITIZE=thread): the tests of the core's parallel stages, built from their
# sources here so that a TSan build compiles only what they need (no other test, no GUI, no VTK).
# Left out, as TSan cannot see the order that Debian's uninstrumented libraries give: the cleaner's
# tbb::parallel_pipeline (a serial stage run on one thread after another) and the GUI's runner
# (work queued to its thread through Qt's event queue); both are reported as races.
# TsanSetup.cpp holds TSan's options and suppressions and loads the collector that shows TSan what
# libtbb orders (TbbTsanAnnotations.c). scripts/dor.sh checks runs them: ctest -L tsan.
include(GoogleTest)
add_library(dor_tbb_tsan MODULE TbbTsanAnnotations.c)
set_property(SOURCE TsanSetup.cpp APPEND PROPERTY COMPILE_DEFINITIONS
  DOR_TBB_TSAN_COLLECTOR="$<TARGET_FILE:dor_tbb_tsan>")

add_executable(dor_tsan_tests
  TsanSetup.cpp
  ../core/FastStagesTest.cpp
  ../core/DegenerateCloudTest.cpp
  ../core/PipelineTest.cpp
  ../core/EgoMotionTest.cpp
)
target_compile_definitions(dor_tsan_tests PRIVATE DOR_SHARED_DATA="${DOR_SHARED_DATA}")
target_link_libraries(dor_tsan_tests PRIVATE dor_core dor_sim GTest::gtest_main)
add_dependencies(dor_tsan_tests dor_tbb_tsan)
gtest_discover_tests(dor_tsan_tests DISCOVERY_TIMEOUT 120
  PROPERTIES LABELS tsan TIMEOUT 1200)
