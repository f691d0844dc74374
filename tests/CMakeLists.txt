include(GoogleTest)
# Tests that read ../shared/data find it relative to the source tree (or where
# -DDOR_SHARED_DATA=... says) and skip when it is absent.
set(DOR_SHARED_DATA ${CMAKE_SOURCE_DIR}/../shared/data CACHE PATH "Real KITTI scans for the tests")
add_subdirectory(core)
if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/sim/CMakeLists.txt AND TARGET dor_sim)
  add_subdirectory(sim)
endif()
if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/ui/CMakeLists.txt AND TARGET dor_ui)
  add_subdirectory(ui)
endif()
if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/app/CMakeLists.txt)
  add_subdirectory(app)
endif()
