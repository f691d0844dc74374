#pragma once

// Every persistent QSettings key of dor-gui, in one place (organisation "DOR", application
// "dor-gui").
namespace dor::ui::settings {

constexpr const char* kOrganisation = "DOR";
constexpr const char* kApplication = "dor-gui";

constexpr const char* kWindowGeometry = "window/geometry";
constexpr const char* kWindowState = "window/state";  // docks and toolbars
constexpr const char* kRecentFiles = "files/recent";
constexpr const char* kLastFolder = "files/lastFolder";
constexpr const char* kPointSize = "view/pointSize";
constexpr const char* kColourMode = "view/colourMode";
constexpr const char* kLinkCameras = "view/linkCameras";
constexpr const char* kSequenceGap = "sequence/gap";
constexpr const char* kScreenshotWidth = "export/screenshotWidth";
constexpr const char* kScreenshotHeight = "export/screenshotHeight";

}  // namespace dor::ui::settings
