add_executable(dor
  dor/main.cpp
  dor/RunCommand.cpp
  dor/EvalCommand.cpp
  dor/ParamsCommand.cpp
  dor/InputOptions.cpp
  dor/ParamOptions.cpp
  dor/SequenceOptions.cpp
  dor/CleanCommand.cpp
  dor/Interrupt.cpp
)
target_include_directories(dor PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_compile_options(dor PRIVATE ${DOR_WARNINGS})
target_link_libraries(dor PRIVATE dor_core CLI11::CLI11)
if(TARGET dor_bag)
  target_link_libraries(dor PRIVATE dor_bag)
  target_compile_definitions(dor PRIVATE DOR_HAVE_BAG)
endif()
if(TARGET dor_sim AND EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/dor/DemoCommand.cpp)
  target_sources(dor PRIVATE dor/DemoCommand.cpp dor/MatrixCommand.cpp)
  target_link_libraries(dor PRIVATE dor_sim)
  target_compile_definitions(dor PRIVATE DOR_HAVE_DEMO)
endif()

include(GNUInstallDirs)
install(TARGETS dor RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})

if(DOR_BUILD_GUI AND EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/gui/CMakeLists.txt)
  add_subdirectory(gui)
endif()
