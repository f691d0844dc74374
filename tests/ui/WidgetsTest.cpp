// Widgets that draw no 3D, under Qt's offscreen platform.
#include <gtest/gtest.h>

#include <QAction>
#include <QCheckBox>
#include <QComboBox>
#include <QDoubleSpinBox>
#include <QLabel>
#include <QLineEdit>
#include <QSignalSpy>
#include <QSlider>
#include <QTableView>
#include <QTableWidget>
#include <QTest>
#include <nlohmann/json.hpp>

#include "dor/core/Pipeline.hpp"
#include "dor/ui/ClusterDetails.hpp"
#include "dor/ui/ClusterPanel.hpp"
#include "dor/ui/ColourMaps.hpp"
#include "dor/ui/HelpOverlay.hpp"
#include "dor/ui/InputPanel.hpp"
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

TEST(ParamPanel, AGreyedParameterSaysWhichSwitchBringsItBack) {
  ParamPanel panel;
  const QString tip = panel.spinBox("change.octree.resolution")->toolTip();
  EXPECT_TRUE(tip.contains("No effect with the current settings")) << tip.toStdString();
  EXPECT_TRUE(tip.contains("change.visibility.enabled")) << tip.toStdString();
  EXPECT_TRUE(tip.contains("is off")) << tip.toStdString();
  EXPECT_FALSE(panel.spinBox("cluster.tolerance")->toolTip().contains("No effect"));
}

TEST(ParamPanel, MarksValuesThatDifferFromTheDefaults) {
  ParamPanel panel;
  EXPECT_FALSE(panel.differsFromDefault("cluster.tolerance"));
  EXPECT_FALSE(panel.label("cluster.tolerance")->font().bold());
  panel.setValue("cluster.tolerance", 0.8);
  EXPECT_TRUE(panel.differsFromDefault("cluster.tolerance"));
  EXPECT_TRUE(panel.label("cluster.tolerance")->font().bold());
  EXPECT_TRUE(panel.spinBox("cluster.tolerance")->toolTip().contains("Default: 0.50"))
      << panel.spinBox("cluster.tolerance")->toolTip().toStdString();
  panel.setParams({});
  EXPECT_FALSE(panel.label("cluster.tolerance")->font().bold());
}

TEST(ParamPanel, TheFilterBoxNarrowsTheList) {
  ParamPanel panel;
  panel.show();
  panel.filterBox()->setText("tolerance");
  EXPECT_TRUE(panel.isShown("cluster.tolerance"));
  EXPECT_TRUE(panel.isShown("change.visibility.match_tolerance"));
  EXPECT_FALSE(panel.isShown("outliers.k"));
  // A group title matches all of its parameters.
  panel.setFilter("ground");
  EXPECT_TRUE(panel.isShown("ground.max_planes"));
  EXPECT_FALSE(panel.isShown("cluster.tolerance"));
  panel.setFilter({});
  for (const auto& info : dor::paramInfos())
    EXPECT_TRUE(panel.isShown(QString::fromStdString(info.key))) << info.key;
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
    {"id": 0, "frame": "A", "size": 120, "range": 12.5, "vacated_share": 0.9, "decision": "dynamic",
     "reason": "moved", "future_evidence": 0.25},
    {"id": 1, "frame": "A", "size": 30, "range": 40.0, "vacated_share": 0.1, "decision": "static",
     "reason": "stayed", "future_evidence": 0.5},
    {"id": 2, "frame": "B", "size": 80, "range": 8.0, "vacated_share": 0.0, "decision": "static",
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
       {"id", "frame", "points", "range (m)", "vacated", "decision", "reason", "future evidence"})
    EXPECT_TRUE(headers.contains(h)) << h << " not in " << headers.join(",").toStdString();
}

TEST(ClusterPanel, TheReasonComesRightAfterTheId) {
  ClusterPanel panel;
  panel.setClusters(clusters(), {}, -1);
  EXPECT_EQ(panel.columnOf("id"), 0);
  EXPECT_EQ(panel.columnOf("reason"), 1);
  EXPECT_EQ(panel.columnOf("decision"), 2);
}

TEST(ClusterPanel, AnAmbiguousClusterShowsItsSideAndCanBeListedAlone) {
  auto list = clusters();
  list[1]["ambiguous"] = true;  // kept, a close call
  ClusterPanel panel;
  panel.setClusters(list, {}, -1);
  const auto* model = panel.table()->model();
  const int decision = panel.columnOf("decision");
  auto cell = [&](int row, int role = Qt::DisplayRole) { return model->index(row, decision).data(role); };
  EXPECT_EQ(cell(0).toString(), "removed");
  EXPECT_EQ(cell(1).toString(), "kept, ambiguous");
  const auto violet = colours::kAmbiguous;
  EXPECT_EQ(cell(1, Qt::ForegroundRole).value<QColor>(), QColor(violet[0], violet[1], violet[2]));
  EXPECT_NE(cell(0, Qt::ForegroundRole).value<QColor>(), QColor(violet[0], violet[1], violet[2]));
  EXPECT_TRUE(cell(1, Qt::ToolTipRole).toString().contains("kept side"));
  EXPECT_TRUE(panel.findChild<QLabel*>("clusterSummary")->text().contains("1 ambiguous"));

  panel.showOnly(ClusterPanel::Shown::Ambiguous);
  ASSERT_EQ(model->rowCount(), 1);
  EXPECT_EQ(model->index(0, 0).data().toString(), "1");
  EXPECT_EQ(panel.findChild<QComboBox*>("clusterFilter")->currentText(), "ambiguous");
  panel.showOnly(ClusterPanel::Shown::Removed);
  ASSERT_EQ(model->rowCount(), 1);
  EXPECT_EQ(model->index(0, 0).data().toString(), "0");
  panel.showOnly(ClusterPanel::Shown::Kept);
  EXPECT_EQ(model->rowCount(), 2);
  panel.showOnly(ClusterPanel::Shown::All);
  EXPECT_EQ(model->rowCount(), 3);
}

TEST(InputPanel, ShowsEachFramesSamplingAsTheRunUsedIt) {
  InputPanel panel;
  EXPECT_EQ(panel.samplingText(), "");
  dor::PipelineResult result;
  result.resolution[0].azimuth_rad = 0.1728 * M_PI / 180;
  result.resolution[0].beams.assign(64, 0.0);
  result.resolution[0].source = "estimated from the data";
  result.resolution[1].azimuth_rad = 0.2 * M_PI / 180;
  result.resolution[1].elevation_rad = 0.4 * M_PI / 180;
  result.resolution[1].source = "parameters";
  panel.showResult(&result);
  EXPECT_EQ(panel.samplingText(),
            "A: azimuth 0.173°, 64 beams (estimated from the data)\n"
            "B: azimuth 0.200°, rows 0.40° apart (parameters)");
  EXPECT_TRUE(panel.findChild<QLabel*>("samplingInfo")->toolTip().contains("image_azimuth_deg"));
}

TEST(ClusterDetails, ShowTheEvidenceAndTheRuleOfEachCue) {
  dor::Cluster c;
  c.id = 7;
  c.frame = 0;
  c.indices.assign(120, 0);
  c.observed = 100;
  c.vacated = 80;
  c.vacated_share = 0.8;
  c.score = 0.9;
  c.rule = "weighed evidence";
  c.cues = {{"vacated", 1.0, 0.9, "vacated 80 % of the observed points"}};
  c.observed_share = 100.0 / 120;
  c.match = 12;
  c.speed = 9.5;
  c.dynamic = true;
  c.reason = "vacated 80% of observed points >= 50%";
  dor::PipelineParams params;
  params.decision.evidence.vacated_share = 0.6;
  const auto rows = evidenceRows(c, params);
  auto row = [&](const QString& cue) {
    for (const auto& r : rows)
      if (r.cue == cue) return r;
    return EvidenceRow{};
  };
  EXPECT_EQ(row("vacated").value, "80 %");
  EXPECT_TRUE(row("vacated").note.contains("60 %")) << row("vacated").note.toStdString();
  EXPECT_TRUE(row("observed").value.contains("20 matched + 80 vacated"))
      << row("observed").value.toStdString();
  EXPECT_EQ(row("tracked to").value, "cluster 12");
  EXPECT_TRUE(row("score").value.startsWith("0.90")) << row("score").value.toStdString();
  EXPECT_TRUE(row("score").note.contains("weighed evidence"));
  EXPECT_EQ(row("vacated cue").value, "0.90 (vote 1.00 x weight 0.90)");
  EXPECT_EQ(row("vacated cue").note, "vacated 80 % of the observed points");
  EXPECT_TRUE(row("speed").value.startsWith("9.50"));
  ClusterDetails pane;
  pane.showCluster(&c, params, true);
  EXPECT_TRUE(pane.heading().contains("removed")) << pane.heading().toStdString();
  EXPECT_TRUE(pane.heading().contains("by hand"));
  EXPECT_TRUE(pane.heading().contains("vacated 80% of observed points &gt;= 50%"))
      << pane.heading().toStdString();
  EXPECT_EQ(pane.table()->rowCount(), static_cast<int>(rows.size()));
  pane.showCluster(nullptr, params, false);
  EXPECT_EQ(pane.table()->rowCount(), 0);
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
