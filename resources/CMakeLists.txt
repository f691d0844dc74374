# Files installed beside the executables: the desktop entry and its icon, and the parameter
# presets (dor run --preset NAME, the GUI's Presets menu). The icons are also compiled into
# dor_ui through dor.qrc (see ui/CMakeLists.txt).
include(GNUInstallDirs)
install(DIRECTORY presets/ DESTINATION ${CMAKE_INSTALL_DATADIR}/dor/presets FILES_MATCHING PATTERN "*.json")
if(DOR_BUILD_GUI)
  install(FILES dor-gui.desktop DESTINATION ${CMAKE_INSTALL_DATADIR}/applications)
  install(FILES icons/dor-gui.svg DESTINATION ${CMAKE_INSTALL_DATADIR}/icons/hicolor/scalable/apps)
endif()
