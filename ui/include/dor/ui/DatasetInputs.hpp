#pragma once

#include <QString>
#include <memory>
#include <vector>

#include "dor/core/Params.hpp"
#include "dor/core/ScanSequence.hpp"

// Whole datasets as the window opens them: ROS 1 bags (dor_bag, when dor was built with it)
// and the output folders of `dor clean`.
namespace dor::ui {

// The scans of `topic` (sensor_msgs/PointCloud2), posed by `poseTopic` (nav_msgs/Odometry or
// tf2_msgs/TFMessage; empty: each pair registered), as `--bag --topic --pose-topic` take them.
struct BagChoice {
  QString file, topic, poseTopic;
};

struct BagTopic {
  QString name, type;
  std::size_t messages = 0;
};

// Whether this build reads bags.
bool bagsSupported();
// The bag's topics. Throws std::runtime_error "<file>: <problem>" (also without bag support).
std::vector<BagTopic> bagTopics(const QString& file);
// Throws std::runtime_error naming the bag and the problem.
std::shared_ptr<const dor::ScanSequence> openBag(const BagChoice& choice);
// What a dialog offers first: the topics of `previous` where the bag has them, else the cloud
// topic with the most messages and /tf (else the first odometry topic, else none).
BagChoice defaultBagChoice(const QString& file, const std::vector<BagTopic>& topics,
                           const BagChoice& previous = {});
bool isCloudTopic(const BagTopic& topic);
bool isPoseTopic(const BagTopic& topic);

// What a `dor clean` output folder's clean.json says of its run: the input (a KITTI folder, or
// a bag and its topics), the parameters, the first scan and the gap.
struct CleanedRun {
  QString kitti;
  BagChoice bag;  // when kitti is empty
  dor::PipelineParams params;
  int first = 0, gap = 1;
};
// Throws std::runtime_error "<dir>/clean.json: <problem>".
CleanedRun readCleanedRun(const QString& dir);
bool isCleanedRun(const QString& dir);

}  // namespace dor::ui
