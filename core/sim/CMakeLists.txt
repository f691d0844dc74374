# dor_sim: a generated LiDAR street scene with ground truth (demo scene, test fixtures, bench
# inputs). PCL and Eigen only; never Qt or VTK.
add_library(dor_sim STATIC
  src/Geometry.cpp
  src/Scene.cpp
  src/RayCaster.cpp
  src/Lidar.cpp
  src/SensorProfile.cpp
  src/EgoMotion.cpp
  src/StreetBuilder.cpp
  src/StreetScene.cpp
  src/Scenarios.cpp
  src/Matrix.cpp
  src/MatrixReport.cpp
  src/Sequence.cpp
  src/KittiWriter.cpp
)
target_include_directories(dor_sim PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_compile_options(dor_sim PRIVATE ${DOR_WARNINGS})
target_link_libraries(dor_sim PUBLIC dor_core Eigen3::Eigen TBB::tbb
                              PRIVATE nlohmann_json::nlohmann_json)
