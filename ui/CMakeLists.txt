# dor_ui: Qt widgets and VTK scene building for dor-gui. No algorithm code: everything it shows
# comes from dor_core.
find_package(Qt5 5.12 REQUIRED COMPONENTS Widgets Concurrent Test)
# The VTK modules dor_ui uses; app/gui, tests/ui and bench/gui find the same list.
set(DOR_UI_VTK_COMPONENTS
  CommonCore CommonDataModel
  GUISupportQt
  RenderingCore RenderingOpenGL2 RenderingAnnotation RenderingContextOpenGL2 RenderingFreeType
  InteractionStyle
  IOImage
  CACHE INTERNAL "VTK modules of dor_ui")
find_package(VTK REQUIRED COMPONENTS ${DOR_UI_VTK_COMPONENTS})
find_package(X11 REQUIRED)

add_library(dor_ui STATIC
  src/ColourMaps.cpp
  src/ParamTable.cpp
  src/RecentFiles.cpp
  src/QtProgress.cpp
  src/LiveRunner.cpp
  src/ViewScene.cpp
  src/Camera.cpp
  src/OffscreenRenderer.cpp
  src/ImageStats.cpp
  src/PrivateDisplay.cpp
  src/Viewport.cpp
  src/ParamPanel.cpp
  src/ClusterPanel.cpp
  src/ClusterDetails.cpp
  src/InputPanel.cpp
  src/HelpOverlay.cpp
  src/GroundTruth.cpp
  src/PairLoader.cpp
  src/DatasetInputs.cpp
  src/HandDecisionModel.cpp
  src/ParamsCommand.cpp
  src/ViewController.cpp
  src/ScreenFit.cpp
  src/Dialogs.cpp
  src/WindowActions.cpp
  src/WindowActions.hpp
  src/MainWindow.cpp
  src/DemoScene.cpp
  ${PROJECT_SOURCE_DIR}/resources/dor.qrc
  include/dor/ui/QtProgress.hpp
  include/dor/ui/LiveRunner.hpp
  include/dor/ui/Viewport.hpp
  include/dor/ui/ParamPanel.hpp
  include/dor/ui/ClusterPanel.hpp
  include/dor/ui/ClusterDetails.hpp
  include/dor/ui/InputPanel.hpp
  include/dor/ui/HelpOverlay.hpp
  include/dor/ui/PairLoader.hpp
  include/dor/ui/HandDecisionModel.hpp
  include/dor/ui/ViewController.hpp
  include/dor/ui/MainWindow.hpp
)
# AUTORCC compiles the icons of resources/dor.qrc in; MainWindow registers them.
set_target_properties(dor_ui PROPERTIES AUTOMOC ON AUTORCC ON)
target_include_directories(dor_ui PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_compile_options(dor_ui PRIVATE ${DOR_WARNINGS})
target_link_libraries(dor_ui
  PUBLIC dor_core Qt5::Widgets Qt5::Concurrent ${VTK_LIBRARIES}
  PRIVATE nlohmann_json::nlohmann_json X11::X11)
if(TARGET dor_bag)
  target_link_libraries(dor_ui PRIVATE dor_bag)
  target_compile_definitions(dor_ui PRIVATE DOR_HAVE_BAG)
endif()
if(TARGET dor_sim)
  target_link_libraries(dor_ui PRIVATE dor_sim)
  target_compile_definitions(dor_ui PRIVATE DOR_HAVE_SIM)
endif()
# VTK's factory overrides (OpenGL2 render windows, FreeType text, interactor styles) must be
# registered in every target that creates VTK objects.
vtk_module_autoinit(TARGETS dor_ui MODULES ${VTK_LIBRARIES})
