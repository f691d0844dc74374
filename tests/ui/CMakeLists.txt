# dor_ui tests. Everything here carries the label "gui" (ctest -L gui / -LE gui).
#   dor_ui_tests     widgets and logic without OpenGL (Qt offscreen platform), CLI error paths
#   dor_ui_gl_tests  rendering: the window and --headless; skipped without a DISPLAY, so run
#                    them under xvfb-run -a -s "-screen 0 1920x1080x24" ctest
include(GoogleTest)
find_package(Qt5 REQUIRED COMPONENTS Widgets Test)
find_package(VTK REQUIRED COMPONENTS ${DOR_UI_VTK_COMPONENTS})
if(NOT DEFINED DOR_SHARED_DATA)
  set(DOR_SHARED_DATA ${CMAKE_CURRENT_SOURCE_DIR}/../../../shared/data)
endif()

add_executable(dor_ui_tests
  TestMain.cpp
  ParamTableTest.cpp
  RecentFilesTest.cpp
  ColourMapsTest.cpp
  WidgetsTest.cpp
  ViewSceneTest.cpp
  LiveRunnerTest.cpp
  CommandLineTest.cpp
  HandDecisionModelTest.cpp
  ScreenFitTest.cpp
)
add_executable(dor_ui_gl_tests
  TestMain.cpp
  HeadlessTest.cpp
  MainWindowTest.cpp
  DailyUseTest.cpp
  DatasetTest.cpp
  StormTest.cpp
)
# The window on screens of several sizes; each run starts its own Xvfb of that size.
add_executable(dor_ui_layout_tests TestMain.cpp LayoutTest.cpp)
foreach(t dor_ui_tests dor_ui_gl_tests dor_ui_layout_tests)
  target_compile_options(${t} PRIVATE ${DOR_WARNINGS})
  target_compile_definitions(${t} PRIVATE
    DOR_SHARED_DATA="${DOR_SHARED_DATA}"
    DOR_GUI_EXE="$<TARGET_FILE:dor-gui>"
    DOR_BIN="$<TARGET_FILE:dor>")
  target_link_libraries(${t} PRIVATE dor_ui dor_core Qt5::Test GTest::gtest nlohmann_json::nlohmann_json)
  if(TARGET dor_sim)
    target_link_libraries(${t} PRIVATE dor_sim)
    target_compile_definitions(${t} PRIVATE DOR_HAVE_SIM)
  endif()
  if(TARGET dor_bag)
    target_link_libraries(${t} PRIVATE dor_ros)
    target_compile_definitions(${t} PRIVATE DOR_HAVE_BAG)
  endif()
  vtk_module_autoinit(TARGETS ${t} MODULES ${VTK_LIBRARIES})
  add_dependencies(${t} dor-gui dor)
endforeach()
target_compile_definitions(dor_ui_tests PRIVATE DOR_TEST_PLATFORM="offscreen")

# Listing the tests starts no QApplication (see TestMain.cpp), so discovery needs no display.
gtest_discover_tests(dor_ui_tests DISCOVERY_TIMEOUT 60
  PROPERTIES LABELS gui ENVIRONMENT "QT_QPA_PLATFORM=offscreen" TIMEOUT 300)
gtest_discover_tests(dor_ui_gl_tests DISCOVERY_TIMEOUT 60
  PROPERTIES LABELS gui TIMEOUT 600 RUN_SERIAL TRUE)
foreach(screen 1280x720 1366x768 1920x1080)
  add_test(NAME gui_layout_${screen} COMMAND dor_ui_layout_tests)
  set_tests_properties(gui_layout_${screen} PROPERTIES LABELS gui TIMEOUT 600 RUN_SERIAL TRUE
    ENVIRONMENT "DOR_TEST_SCREEN=${screen}")
endforeach()

# What cmake --install lays out (no display needed).
add_test(NAME install_layout COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/install_test.sh ${CMAKE_BINARY_DIR})
set_tests_properties(install_layout PROPERTIES LABELS gui)
