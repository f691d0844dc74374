#include "dor/ui/HelpOverlay.hpp"

#include <QAction>
#include <QEvent>
#include <QKeyEvent>
#include <QLabel>
#include <QPainter>
#include <QVBoxLayout>

namespace dor::ui {

HelpOverlay::HelpOverlay(QWidget* parent) : QWidget(parent), label_(new QLabel(this)) {
  setAttribute(Qt::WA_StyledBackground, false);
  setFocusPolicy(Qt::StrongFocus);
  label_->setTextFormat(Qt::RichText);
  label_->setStyleSheet("color: white;");
  auto* layout = new QVBoxLayout(this);
  layout->addWidget(label_, 0, Qt::AlignCenter);
  parent->installEventFilter(this);
  hide();
}

void HelpOverlay::setActions(const QList<QAction*>& actions) {
  QString html = "<h2>Keyboard shortcuts</h2><table cellspacing='0' cellpadding='3'>";
  for (const QAction* a : actions) {
    if (a->shortcuts().isEmpty()) continue;
    QStringList keys;
    for (const auto& k : a->shortcuts()) keys << k.toString(QKeySequence::NativeText).toHtmlEscaped();
    QString name = a->text();
    name.remove('&');
    html += QString("<tr><td align='right'><b>%1</b></td><td>&nbsp;&nbsp;%2</td></tr>")
                .arg(keys.join(" / "), name.toHtmlEscaped());
  }
  html +=
      "</table><p>Mouse: left drag rotates, middle drag (or Shift+left) pans, wheel or right drag zooms;<br>"
      "a click on a point shows its index, coordinates, intensity, label and cluster.</p>"
      "<p>Drop two point clouds, a sequence folder or a parameter file on the window to open them.</p>"
      "<p><i>Click or press Esc to close.</i></p>";
  label_->setText(html);
}

QString HelpOverlay::text() const {
  return label_->text();
}

void HelpOverlay::toggle() {
  if (isVisible()) {
    hide();
    return;
  }
  setGeometry(parentWidget()->rect());
  raise();
  show();
  setFocus();
}

bool HelpOverlay::event(QEvent* event) {
  // Esc closes the overlay before the window's own Esc shortcut sees it.
  if (event->type() == QEvent::ShortcutOverride && static_cast<QKeyEvent*>(event)->key() == Qt::Key_Escape) {
    event->accept();
    return true;
  }
  return QWidget::event(event);
}

void HelpOverlay::paintEvent(QPaintEvent*) {
  QPainter p(this);
  p.fillRect(rect(), QColor(10, 10, 14, 215));
}

void HelpOverlay::mousePressEvent(QMouseEvent*) {
  hide();
}

void HelpOverlay::keyPressEvent(QKeyEvent* event) {
  if (event->key() == Qt::Key_Escape)
    hide();
  else
    QWidget::keyPressEvent(event);
}

bool HelpOverlay::eventFilter(QObject* watched, QEvent* event) {
  if (watched == parentWidget() && event->type() == QEvent::Resize) setGeometry(parentWidget()->rect());
  return QWidget::eventFilter(watched, event);
}

}  // namespace dor::ui
