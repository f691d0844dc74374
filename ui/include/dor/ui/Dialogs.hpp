#pragma once

#include <QSize>
#include <QString>
#include <QStringList>
#include <optional>
#include <vector>

#include "dor/ui/DatasetInputs.hpp"

class QWidget;

// The window's dialogs, each a function that asks and returns the answer (empty: cancelled).
// Open dialogs start in the last data folder, save and export dialogs in the last output folder.
namespace dor::ui::dialogs {

// Two point clouds, A then B (one dialog for both, or a second one for B).
QStringList askPair(QWidget* parent, const QString& folder);
QString askSequence(QWidget* parent, const QString& folder);
QString askBag(QWidget* parent, const QString& folder);
// The bag's scan and pose topics, starting from `initial`.
std::optional<BagChoice> askBagTopics(QWidget* parent, const QString& file,
                                      const std::vector<BagTopic>& topics, const BagChoice& initial);
QString askOpenJson(QWidget* parent, const QString& title, const QString& folder);
QString askLabels(QWidget* parent, const QString& title, const QString& folder);
// A file to write; `suffix` is added when the name has none.
QString askSaveFile(QWidget* parent, const QString& title, const QString& suggestedPath,
                    const QString& filter, const QString& suffix);
// A folder to export into, which need not exist yet.
QString askExportFolder(QWidget* parent, const QString& suggestedPath);

struct ScreenshotChoice {
  int view = -1;  // ViewKind value, -1 for the grid
  QSize size;
  QString path;
};
std::optional<ScreenshotChoice> askScreenshot(QWidget* parent, const QString& folder);

// Before quitting with hand decisions not saved or exported (the pairs' descriptions).
enum class CloseAnswer { Save, Discard, Cancel };
CloseAnswer askBeforeClose(QWidget* parent, const QStringList& pairs);

}  // namespace dor::ui::dialogs
