# dor-gui: the inspection window, and --headless for images without a window.
find_package(Qt5 REQUIRED COMPONENTS Widgets)
find_package(VTK REQUIRED COMPONENTS ${DOR_UI_VTK_COMPONENTS})
add_executable(dor-gui
  main.cpp
  Headless.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/../dor/InputOptions.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/../dor/ParamOptions.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/../dor/SequenceOptions.cpp
)
target_include_directories(dor-gui PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/../dor)
target_compile_options(dor-gui PRIVATE ${DOR_WARNINGS})
target_link_libraries(dor-gui PRIVATE dor_ui dor_core CLI11::CLI11)
if(TARGET dor_bag)
  target_link_libraries(dor-gui PRIVATE dor_bag)
  target_compile_definitions(dor-gui PRIVATE DOR_HAVE_BAG)
endif()
vtk_module_autoinit(TARGETS dor-gui MODULES ${VTK_LIBRARIES})
include(GNUInstallDirs)
install(TARGETS dor-gui RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
