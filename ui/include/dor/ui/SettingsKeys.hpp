#pragma once

// Every persistent QSettings key of dor-gui, in one place (organisation "DOR", application
// "dor-gui").
namespace dor::ui::settings {

constexpr const char* kOrganisation = "DOR";
constexpr const char* kApplication = "dor-gui";

// The window's normal geometry (a QRect) and whether it was maximised; restored only when it
// fits the screen it opens on.
constexpr const char* kWindowRect = "window/rect";
constexpr const char* kWindowMaximised = "window/maximised";
// Docks and toolbars, one layout for compact screens and one for large ones.
constexpr const char* kWindowStateCompact = "window/stateCompact";
constexpr const char* kWindowStateWide = "window/stateWide";
constexpr const char* kRecentFiles = "files/recent";
constexpr const char* kDataFolder = "files/dataFolder";      // where open dialogs start
constexpr const char* kOutputFolder = "files/outputFolder";  // where save and export dialogs start
constexpr const char* kPointSize = "view/pointSize";
constexpr const char* kColourMode = "view/colourMode";
constexpr const char* kLinkCameras = "view/linkCameras";
constexpr const char* kSequenceGap = "sequence/gap";
// The bag opened last and its topics, offered first when that bag is opened again.
constexpr const char* kBagFile = "bag/file";
constexpr const char* kBagTopic = "bag/topic";
constexpr const char* kBagPoseTopic = "bag/poseTopic";
constexpr const char* kScreenshotWidth = "export/screenshotWidth";
constexpr const char* kScreenshotHeight = "export/screenshotHeight";

}  // namespace dor::ui::settings
