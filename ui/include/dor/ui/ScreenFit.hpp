#pragma once

#include <QRect>
#include <QSize>
#include <optional>

// Where the window opens: never larger than the screen it opens on.
namespace dor::ui {

constexpr QSize kPreferredWindowSize{1840, 1000};
// Each of the four views stays at least this large down to a 1280x720 screen.
constexpr QSize kMinimumViewSize{320, 240};

// A saved geometry is used only when it lies inside `available`; otherwise the window gets the
// preferred size, at most `available` less the window frame (`frame`: the decorations' width
// and height, as far as they are known), centred in it.
QRect initialGeometry(const std::optional<QRect>& saved, const QRect& available,
                      QSize preferred = kPreferredWindowSize, QSize frame = {0, 0});
// Screens smaller than 1600x900 get the compact layout: narrower panels, tabbed.
bool isCompactScreen(const QRect& available);

}  // namespace dor::ui
