#include "dor/ui/Dialogs.hpp"

#include <QComboBox>
#include <QDialog>
#include <QDialogButtonBox>
#include <QFileDialog>
#include <QFileInfo>
#include <QFormLayout>
#include <QLabel>
#include <QMessageBox>
#include <QPushButton>
#include <QSettings>
#include <QSpinBox>
#include <algorithm>

#include "dor/ui/OffscreenRenderer.hpp"
#include "dor/ui/SettingsKeys.hpp"

namespace dor::ui::dialogs {
namespace {

const QString kCloudFilter = "Point clouds (*.bin *.pcd *.ply);;All files (*)";

}  // namespace

QStringList askPair(QWidget* parent, const QString& folder) {
  QStringList files = QFileDialog::getOpenFileNames(parent, "Open frames A and B", folder, kCloudFilter);
  if (files.size() == 1) {
    const QString b = QFileDialog::getOpenFileName(parent, "Open frame B", QFileInfo(files[0]).absolutePath(),
                                                   kCloudFilter);
    if (b.isEmpty()) return {};
    files << b;
  }
  return files;
}

QString askSequence(QWidget* parent, const QString& folder) {
  return QFileDialog::getExistingDirectory(parent, "Open a KITTI-style sequence folder", folder);
}

QString askOpenJson(QWidget* parent, const QString& title, const QString& folder) {
  return QFileDialog::getOpenFileName(parent, title, folder, "JSON (*.json);;All files (*)");
}

QString askLabels(QWidget* parent, const QString& title, const QString& folder) {
  return QFileDialog::getOpenFileName(parent, title, folder, "SemanticKITTI labels (*.label);;All files (*)");
}

QString askSaveFile(QWidget* parent, const QString& title, const QString& suggestedPath,
                    const QString& filter, const QString& suffix) {
  QString path = QFileDialog::getSaveFileName(parent, title, suggestedPath, filter);
  if (!path.isEmpty() && QFileInfo(path).suffix().isEmpty()) path += "." + suffix;
  return path;
}

QString askExportFolder(QWidget* parent, const QString& suggestedPath) {
  // A save dialog, so that a new folder can be named; it is created on export.
  QFileDialog dialog(parent, "Export results to a folder (created when missing)", suggestedPath);
  dialog.setAcceptMode(QFileDialog::AcceptSave);
  dialog.setFileMode(QFileDialog::AnyFile);
  dialog.setOption(QFileDialog::ShowDirsOnly, true);
  dialog.setOption(QFileDialog::DontConfirmOverwrite, true);
  dialog.setLabelText(QFileDialog::Accept, "Export");
  dialog.setLabelText(QFileDialog::FileName, "Folder");
  dialog.selectFile(QFileInfo(suggestedPath).fileName());
  if (dialog.exec() != QDialog::Accepted || dialog.selectedFiles().isEmpty()) return {};
  return dialog.selectedFiles().front();
}

std::optional<ScreenshotChoice> askScreenshot(QWidget* parent, const QString& folder) {
  QDialog dialog(parent);
  dialog.setWindowTitle("Save screenshot");
  auto* form = new QFormLayout(&dialog);
  auto* which = new QComboBox(&dialog);
  which->addItem("The whole grid", -1);
  for (auto kind : kGridOrder) which->addItem(viewTitle(kind), static_cast<int>(kind));
  auto* width = new QSpinBox(&dialog);
  auto* height = new QSpinBox(&dialog);
  QSettings settings(settings::kOrganisation, settings::kApplication);
  for (auto* s : {width, height}) s->setRange(64, 8192);
  width->setValue(settings.value(settings::kScreenshotWidth, 1920).toInt());
  height->setValue(settings.value(settings::kScreenshotHeight, 1080).toInt());
  form->addRow("View", which);
  form->addRow("Width (px)", width);
  form->addRow("Height (px)", height);
  auto* buttons = new QDialogButtonBox(QDialogButtonBox::Ok | QDialogButtonBox::Cancel, &dialog);
  form->addRow(buttons);
  QObject::connect(buttons, &QDialogButtonBox::accepted, &dialog, &QDialog::accept);
  QObject::connect(buttons, &QDialogButtonBox::rejected, &dialog, &QDialog::reject);
  if (dialog.exec() != QDialog::Accepted) return std::nullopt;
  settings.setValue(settings::kScreenshotWidth, width->value());
  settings.setValue(settings::kScreenshotHeight, height->value());
  ScreenshotChoice choice;
  choice.view = which->currentData().toInt();
  choice.size = {width->value(), height->value()};
  const QString name = choice.view < 0 ? "grid" : viewFileName(static_cast<ViewKind>(choice.view));
  choice.path =
      askSaveFile(parent, "Save screenshot", folder + "/" + name + ".png", "PNG images (*.png)", "png");
  if (choice.path.isEmpty()) return std::nullopt;
  return choice;
}

QString askBag(QWidget* parent, const QString& folder) {
  return QFileDialog::getOpenFileName(parent, "Open a ROS bag", folder, "ROS 1 bags (*.bag);;All files (*)");
}

std::optional<BagChoice> askBagTopics(QWidget* parent, const QString& file,
                                      const std::vector<BagTopic>& topics, const BagChoice& initial) {
  QDialog dialog(parent);
  dialog.setObjectName("bagTopics");
  dialog.setWindowTitle("Open " + QFileInfo(file).fileName());
  auto* form = new QFormLayout(&dialog);
  auto* scans = new QComboBox(&dialog);
  scans->setObjectName("scanTopic");
  auto* poses = new QComboBox(&dialog);
  poses->setObjectName("poseTopic");
  poses->addItem("none: register each pair", QString());
  for (const auto& t : topics) {
    const QString text = QString("%1 (%2, %3 messages)").arg(t.name, t.type).arg(t.messages);
    if (isCloudTopic(t)) scans->addItem(text, t.name);
    if (isPoseTopic(t)) poses->addItem(text, t.name);
  }
  scans->setCurrentIndex(std::max(0, scans->findData(initial.topic)));
  poses->setCurrentIndex(std::max(0, poses->findData(initial.poseTopic)));
  form->addRow("Scans", scans);
  form->addRow("Poses", poses);
  auto* buttons = new QDialogButtonBox(QDialogButtonBox::Ok | QDialogButtonBox::Cancel, &dialog);
  buttons->button(QDialogButtonBox::Ok)->setEnabled(scans->count() > 0);
  if (scans->count() == 0)
    form->addRow(new QLabel("This bag has no sensor_msgs/PointCloud2 topic.", &dialog));
  form->addRow(buttons);
  QObject::connect(buttons, &QDialogButtonBox::accepted, &dialog, &QDialog::accept);
  QObject::connect(buttons, &QDialogButtonBox::rejected, &dialog, &QDialog::reject);
  if (dialog.exec() != QDialog::Accepted) return std::nullopt;
  return BagChoice{file, scans->currentData().toString(), poses->currentData().toString()};
}

CloseAnswer askBeforeClose(QWidget* parent, const QStringList& pairs) {
  QMessageBox box(QMessageBox::Question, "dor-gui",
                  QString("Hand decisions on %1 are neither saved nor exported.")
                      .arg(pairs.size() == 1 ? "one pair" : QString("%1 pairs").arg(pairs.size())),
                  QMessageBox::NoButton, parent);
  box.setObjectName("closePrompt");
  box.setInformativeText(
      "Save them (one JSON file a pair, which dor run --overrides reads) before quitting?");
  box.setDetailedText(pairs.join("\n"));
  auto* save = box.addButton("Save...", QMessageBox::AcceptRole);
  auto* discard = box.addButton("Quit without saving", QMessageBox::DestructiveRole);
  auto* cancel = box.addButton(QMessageBox::Cancel);
  box.setDefaultButton(cancel);
  box.setEscapeButton(cancel);
  box.exec();
  if (box.clickedButton() == save) return CloseAnswer::Save;
  if (box.clickedButton() == discard) return CloseAnswer::Discard;
  return CloseAnswer::Cancel;
}

}  // namespace dor::ui::dialogs
