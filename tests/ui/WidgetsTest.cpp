// Widgets that draw no 3D, under Qt's offscreen platform.
#include <gtest/gtest.h>

#include <QAction>
#include <QCheckBox>
#include <QDoubleSpinBox>
#include <QSignalSpy>
#include <QSlider>
#include <QTableView>
#include <QTest>
#include <nlohmann/json.hpp>

#include "dor/ui/ClusterPanel.hpp"
#include "dor/ui/HelpOverlay.hpp"
#include "dor/ui/ParamPanel.hpp"

using namespace dor::ui;

TEST(ParamPanel, HasAControlForEveryParameter) {
  ParamPanel panel;
  for (const auto& info : dor::paramInfos()) {
    const QString key = QString::fromStdString(info.key);
    if (info.type == dor::ParamInfo::Type::Bool) {
      EXPECT_NE(panel.checkBox(key), nullptr) << info.key;
    } else {
      EXPECT_NE(panel.slider(key), nullptr) << info.key;
      EXPECT_NE(panel.spinBox(key), nullptr) << info.key;
    }
  }
}

TEST(ParamPanel, SliderAndSpinBoxStayInStepAndReportChanges) {
  ParamPanel panel;
  QSignalSpy spy(&panel, &ParamPanel::paramChanged);
  QSlider* slider = panel.slider("cluster.tolerance");
  QDoubleSpinBox* spin = panel.spinBox("cluster.tolerance");
  ASSERT_TRUE(slider && spin);
  EXPECT_DOUBLE_EQ(spin->value(), 0.5);

  slider->setValue(slider->maximum());
  ASSERT_EQ(spy.count(), 1);
  EXPECT_EQ(spy[0][0].toString(), "cluster.tolerance");
  EXPECT_DOUBLE_EQ(spin->value(), spy[0][1].toDouble());
  EXPECT_DOUBLE_EQ(panel.params().cluster.tolerance, spin->value());

  spin->setValue(0.8);
  ASSERT_EQ(spy.count(), 2);
  EXPECT_DOUBLE_EQ(panel.params().cluster.tolerance, 0.8);
  EXPECT_NEAR(slider->value(), (0.8 - 0.05) / (2.0 - 0.05) * ParamPanel::kSliderTicks, 1.0);

  // A typed value beyond the slider's range but inside the core's is accepted.
  spin->setValue(5.0);
  EXPECT_DOUBLE_EQ(panel.params().cluster.tolerance, 5.0);
  EXPECT_EQ(slider->value(), slider->maximum());

  // Integer parameters stay integers.
  panel.setValue("outliers.k", 20.4);
  EXPECT_EQ(panel.params().outliers.k, 20);
}

TEST(ParamPanel, SetParamsShowsValuesWithoutEmitting) {
  ParamPanel panel;
  QSignalSpy spy(&panel, &ParamPanel::paramChanged);
  dor::PipelineParams p;
  p.change.octree.resolution = 0.7;
  p.outliers.enabled = false;
  panel.setParams(p);
  EXPECT_EQ(spy.count(), 0);
  EXPECT_DOUBLE_EQ(panel.spinBox("change.octree.resolution")->value(), 0.7);
  EXPECT_FALSE(panel.checkBox("outliers.enabled")->isChecked());
  panel.checkBox("outliers.enabled")->setChecked(true);
  EXPECT_EQ(spy.count(), 1);
  EXPECT_TRUE(panel.params().outliers.enabled);
}

TEST(ParamPanel, GreysOutWhatCannotChangeTheResult) {
  ParamPanel panel;
  // Visibility evidence on (the default): the octree is not used.
  EXPECT_FALSE(panel.spinBox("change.octree.resolution")->isEnabled());
  EXPECT_FALSE(panel.slider("change.octree.resolution")->isEnabled());
  EXPECT_FALSE(panel.checkBox("change.octree.neighbour_voxels")->isEnabled());
  EXPECT_TRUE(panel.spinBox("change.visibility.match_tolerance")->isEnabled());
  panel.setValue("change.visibility.enabled", 0);
  EXPECT_TRUE(panel.spinBox("change.octree.resolution")->isEnabled());
  EXPECT_TRUE(panel.checkBox("change.octree.neighbour_voxels")->isEnabled());
}

TEST(ParamPanel, MarksTheParametersAProblemNames) {
  ParamPanel panel;
  panel.showProblems({"cluster.max_size (5) is smaller than cluster.min_size (10)"});
  EXPECT_FALSE(panel.spinBox("cluster.max_size")->styleSheet().isEmpty());
  EXPECT_TRUE(panel.spinBox("cluster.tolerance")->styleSheet().isEmpty());
  panel.showProblems({});
  EXPECT_TRUE(panel.spinBox("cluster.max_size")->styleSheet().isEmpty());
}

namespace {
nlohmann::json clusters() {
  return nlohmann::json::parse(R"([
    {"id": 0, "frame": "A", "size": 120, "range": 12.5, "displaced_share": 0.9, "decision": "dynamic",
     "reason": "moved", "future_evidence": 0.25},
    {"id": 1, "frame": "A", "size": 30, "range": 40.0, "displaced_share": 0.1, "decision": "static",
     "reason": "stayed", "future_evidence": 0.5},
    {"id": 2, "frame": "B", "size": 80, "range": 8.0, "displaced_share": 0.0, "decision": "static",
     "reason": "stayed", "future_evidence": 0.75}
  ])");
}
}  // namespace

TEST(ClusterPanel, ShowsEveryFieldIncludingNewOnes) {
  ClusterPanel panel;
  panel.setClusters(clusters(), {}, -1);
  EXPECT_EQ(panel.rowCount(), 3);
  auto* model = panel.table()->model();
  QStringList headers;
  for (int c = 0; c < model->columnCount(); ++c) headers << model->headerData(c, Qt::Horizontal).toString();
  for (const char* h :
       {"id", "frame", "points", "range (m)", "displaced", "decision", "reason", "future evidence"})
    EXPECT_TRUE(headers.contains(h)) << h << " not in " << headers.join(",").toStdString();
}

TEST(ClusterPanel, SelectionAndFlipRequests) {
  ClusterPanel panel;
  QSignalSpy selected(&panel, &ClusterPanel::clusterSelected);
  QSignalSpy flip(&panel, &ClusterPanel::flipRequested);
  panel.setClusters(clusters(), {}, -1);
  EXPECT_EQ(selected.count(), 0);
  panel.selectCluster(2);
  ASSERT_EQ(selected.count(), 1);
  EXPECT_EQ(selected[0][0].toInt(), 2);
  EXPECT_EQ(panel.selectedCluster(), 2);
  // A new list keeps the given selection and emits nothing.
  panel.setClusters(clusters(), {1}, 2);
  EXPECT_EQ(selected.count(), 1);
  EXPECT_EQ(panel.selectedCluster(), 2);
  QTest::keyClick(panel.table(), Qt::Key_Space);
  ASSERT_EQ(flip.count(), 1);
  EXPECT_EQ(flip[0][0].toInt(), 2);
  panel.selectCluster(-1);
  EXPECT_EQ(panel.selectedCluster(), -1);
}

TEST(HelpOverlay, ListsEveryShortcut) {
  QWidget parent;
  parent.resize(400, 300);
  auto* undo = new QAction("Undo", &parent);
  undo->setShortcut(QKeySequence("Ctrl+Z"));
  auto* none = new QAction("No key", &parent);
  HelpOverlay overlay(&parent);
  overlay.setActions({undo, none});
  EXPECT_TRUE(overlay.text().contains("Ctrl+Z"));
  EXPECT_TRUE(overlay.text().contains("Undo"));
  EXPECT_FALSE(overlay.text().contains("No key"));
  parent.show();
  overlay.toggle();
  EXPECT_TRUE(overlay.isVisible());
  EXPECT_EQ(overlay.geometry(), parent.rect());
  QTest::keyClick(&overlay, Qt::Key_Escape);
  EXPECT_FALSE(overlay.isVisible());
}
