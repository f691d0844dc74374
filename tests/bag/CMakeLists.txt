add_executable(dor_bag_tests
  BagSequenceTest.cpp
  PoseBufferTest.cpp
)
target_compile_options(dor_bag_tests PRIVATE ${DOR_WARNINGS})
target_link_libraries(dor_bag_tests PRIVATE dor_bag dor_ros dor_sim GTest::gtest_main)
gtest_discover_tests(dor_bag_tests DISCOVERY_TIMEOUT 60)
