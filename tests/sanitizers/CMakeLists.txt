# ThreadSanitizer (DOR_SANITIZE=thread): the tests of the core's parallel stages and of the GUI's
# background runner, built from their sources here so that a TSan build compiles only what they
# need (no other test, no GUI widgets, no VTK).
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
  ../core/SequenceCleanerTest.cpp
)
target_compile_definitions(dor_tsan_tests PRIVATE DOR_SHARED_DATA="${DOR_SHARED_DATA}")
target_link_libraries(dor_tsan_tests PRIVATE dor_core dor_sim GTest::gtest_main)
add_dependencies(dor_tsan_tests dor_tbb_tsan)
gtest_discover_tests(dor_tsan_tests DISCOVERY_TIMEOUT 120
  PROPERTIES LABELS tsan TIMEOUT 1200)

# The GUI's background runner (ui/src/LiveRunner.cpp) needs only Qt Core and an event loop.
find_package(Qt5 5.12 REQUIRED COMPONENTS Core Test)
add_executable(dor_tsan_gui_tests
  TsanSetup.cpp
  LiveRunnerTsanMain.cpp
  LiveRunnerBurstTest.cpp
  ../ui/LiveRunnerTest.cpp
  ${PROJECT_SOURCE_DIR}/ui/src/LiveRunner.cpp
  ${PROJECT_SOURCE_DIR}/ui/src/QtProgress.cpp
  ${PROJECT_SOURCE_DIR}/ui/include/dor/ui/LiveRunner.hpp
  ${PROJECT_SOURCE_DIR}/ui/include/dor/ui/QtProgress.hpp
)
set_target_properties(dor_tsan_gui_tests PROPERTIES AUTOMOC ON)
target_include_directories(dor_tsan_gui_tests PRIVATE ${PROJECT_SOURCE_DIR}/ui/include)
target_compile_definitions(dor_tsan_gui_tests PRIVATE DOR_HAVE_SIM)
target_link_libraries(dor_tsan_gui_tests PRIVATE dor_core dor_sim Qt5::Core Qt5::Test GTest::gtest)
add_dependencies(dor_tsan_gui_tests dor_tbb_tsan)
gtest_discover_tests(dor_tsan_gui_tests DISCOVERY_TIMEOUT 120
  PROPERTIES LABELS tsan ENVIRONMENT "QT_QPA_PLATFORM=offscreen" TIMEOUT 1200)
