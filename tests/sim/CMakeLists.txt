add_executable(dor_sim_tests
  GeometryTest.cpp
  RayCasterTest.cpp
  LidarTest.cpp
  SequenceTest.cpp
  KittiWriterTest.cpp
  SensorProfileTest.cpp
  ScenariosTest.cpp
  MatrixTest.cpp
)
if(NOT DEFINED DOR_SHARED_DATA)
  set(DOR_SHARED_DATA ${CMAKE_CURRENT_SOURCE_DIR}/../../../shared/data)
endif()
target_compile_options(dor_sim_tests PRIVATE ${DOR_WARNINGS})
target_compile_definitions(dor_sim_tests PRIVATE DOR_SHARED_DATA="${DOR_SHARED_DATA}")
target_link_libraries(dor_sim_tests PRIVATE dor_sim GTest::gtest_main)
include(GoogleTest)
gtest_discover_tests(dor_sim_tests DISCOVERY_TIMEOUT 60)
