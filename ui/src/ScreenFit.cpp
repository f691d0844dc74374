#include "dor/ui/ScreenFit.hpp"

#include <algorithm>

namespace dor::ui {

QRect initialGeometry(const std::optional<QRect>& saved, const QRect& available, QSize preferred,
                      QSize frame) {
  if (saved && saved->isValid() && available.contains(*saved)) return *saved;
  const QSize room = available.size() - frame;
  const QSize size(std::min(preferred.width(), room.width()), std::min(preferred.height(), room.height()));
  // The frame (client area and decorations) centred; the borders are alike on three sides and
  // the title bar takes the rest of the frame's height, on top.
  QRect outer(QPoint(0, 0), size + frame);
  outer.moveCenter(available.center());
  const int border = frame.width() / 2;
  return {outer.left() + border, outer.top() + frame.height() - border, size.width(), size.height()};
}

bool isCompactScreen(const QRect& available) {
  return available.width() < 1600 || available.height() < 900;
}

}  // namespace dor::ui
