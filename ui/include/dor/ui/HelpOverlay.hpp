#pragma once

#include <QList>
#include <QWidget>

class QAction;
class QLabel;

namespace dor::ui {

// The keyboard shortcuts over the views: a translucent panel listing every action that has
// one. Click or Esc hides it.
class HelpOverlay : public QWidget {
  Q_OBJECT
 public:
  explicit HelpOverlay(QWidget* parent);
  void setActions(const QList<QAction*>& actions);
  void toggle();
  QString text() const;

 protected:
  bool event(QEvent* event) override;
  void paintEvent(QPaintEvent* event) override;
  void mousePressEvent(QMouseEvent* event) override;
  void keyPressEvent(QKeyEvent* event) override;
  bool eventFilter(QObject* watched, QEvent* event) override;

 private:
  QLabel* label_;
};

}  // namespace dor::ui
