add_executable(dor_core_tests
  ParamsTest.cpp
  PointCloudIOTest.cpp
  InputsTest.cpp
  KittiTest.cpp
  EvaluationTest.cpp
  StagesTest.cpp
  PipelineTest.cpp
  KittiEndToEndTest.cpp
  SceneAccuracyTest.cpp
  FastStagesTest.cpp
  DecisionTest.cpp
  GrowthTest.cpp
  GroundAlignmentTest.cpp
  ScanResolutionTest.cpp
  SequenceCleanerTest.cpp
  VoxelMapTest.cpp
  DegenerateCloudTest.cpp
  SensorRigTest.cpp
  TrackingTest.cpp
)
if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/EgoMotionTest.cpp)
  target_sources(dor_core_tests PRIVATE EgoMotionTest.cpp)
endif()
target_compile_options(dor_core_tests PRIVATE ${DOR_WARNINGS})
target_compile_definitions(dor_core_tests PRIVATE DOR_SHARED_DATA="${DOR_SHARED_DATA}")
target_link_libraries(dor_core_tests PRIVATE dor_core dor_sim GTest::gtest_main)
gtest_discover_tests(dor_core_tests DISCOVERY_TIMEOUT 60)
