# dor_core: the pipeline. PCL, Eigen and small libraries only; never Qt or VTK.
add_library(dor_core STATIC
  src/Params.cpp
  src/PointCloudIO.cpp
  src/Transforms.cpp
  src/Kitti.cpp
  src/Stages.cpp
  src/Pipeline.cpp
  src/ClusterJudging.cpp
  src/Report.cpp
  src/Inputs.cpp
  src/Evaluation.cpp
  src/HandDecisions.cpp
  src/Presets.cpp
  src/FastStages.cpp
  src/EgoMotion.cpp
  src/PointIndex.cpp
  src/RangeImage.cpp
  src/SensorRig.cpp
  src/ScanResolution.cpp
  src/Tracking.cpp
  src/GroundAlignment.cpp
  src/Decision.cpp
  src/Growth.cpp
  src/ScanSequence.cpp
  src/VoxelMap.cpp
  src/MapVisibility.cpp
  src/SequenceCleaner.cpp
  src/MapEvaluation.cpp
)
# Presets are looked up in the installed share/dor/presets and in the source tree's resources/.
include(GNUInstallDirs)
set_property(SOURCE src/Presets.cpp APPEND PROPERTY COMPILE_DEFINITIONS
  DOR_INSTALL_PRESET_DIR="${CMAKE_INSTALL_FULL_DATADIR}/dor/presets"
  DOR_SOURCE_PRESET_DIR="${PROJECT_SOURCE_DIR}/resources/presets")
# The readers and parsers that tests/fuzz drives.
dor_fuzz_coverage(src/Params.cpp src/PointCloudIO.cpp src/Transforms.cpp src/Kitti.cpp src/Inputs.cpp
  src/HandDecisions.cpp src/EgoMotion.cpp src/SensorRig.cpp src/ScanSequence.cpp src/SequenceCleaner.cpp)
target_include_directories(dor_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_compile_options(dor_core PRIVATE ${DOR_WARNINGS})
target_link_libraries(dor_core PUBLIC Eigen3::Eigen dor_pcl nlohmann_json::nlohmann_json nanoflann::nanoflann TBB::tbb Threads::Threads)
