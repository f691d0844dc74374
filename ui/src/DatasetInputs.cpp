#include "dor/ui/DatasetInputs.hpp"

#include <QDir>
#include <QFileInfo>
#include <algorithm>
#include <fstream>
#include <nlohmann/json.hpp>
#include <stdexcept>

#include "dor/core/JsonInteger.hpp"

#ifdef DOR_HAVE_BAG
#include "dor/bag/BagSequence.hpp"
#endif

namespace dor::ui {
#ifndef DOR_HAVE_BAG
namespace {

[[noreturn]] void unsupported(const QString& file) {
  throw std::runtime_error(file.toStdString() +
                           ": this dor-gui was built without ROS bag support (install librosbag-storage-dev, "
                           "libsensor-msgs-dev, libnav-msgs-dev and libtf2-msgs-dev, then rebuild)");
}

}  // namespace
#endif

bool bagsSupported() {
#ifdef DOR_HAVE_BAG
  return true;
#else
  return false;
#endif
}

std::vector<BagTopic> bagTopics(const QString& file) {
#ifdef DOR_HAVE_BAG
  std::vector<BagTopic> topics;
  for (const auto& t : dor::bag::listTopics(file.toStdString()))
    topics.push_back({QString::fromStdString(t.name), QString::fromStdString(t.type), t.messages});
  return topics;
#else
  unsupported(file);
#endif
}

std::shared_ptr<const dor::ScanSequence> openBag(const BagChoice& choice) {
#ifdef DOR_HAVE_BAG
  if (choice.topic.isEmpty()) throw std::runtime_error(choice.file.toStdString() + ": no scan topic chosen");
  return dor::bag::openBagSequence(choice.file.toStdString(), choice.topic.toStdString(),
                                   choice.poseTopic.toStdString());
#else
  unsupported(choice.file);
#endif
}

bool isCloudTopic(const BagTopic& topic) {
  return topic.type == "sensor_msgs/PointCloud2";
}

bool isPoseTopic(const BagTopic& topic) {
  return topic.type == "nav_msgs/Odometry" || topic.type == "tf2_msgs/TFMessage";
}

BagChoice defaultBagChoice(const QString& file, const std::vector<BagTopic>& topics,
                           const BagChoice& previous) {
  BagChoice choice{file, {}, {}};
  const auto has = [&](const QString& name, bool (*kind)(const BagTopic&)) {
    return std::any_of(topics.begin(), topics.end(),
                       [&](const BagTopic& t) { return t.name == name && kind(t); });
  };
  if (has(previous.topic, isCloudTopic)) {
    choice.topic = previous.topic;
  } else {
    std::size_t most = 0;
    for (const auto& t : topics)
      if (isCloudTopic(t) && (choice.topic.isEmpty() || t.messages > most)) {
        choice.topic = t.name;
        most = t.messages;
      }
  }
  if (!previous.topic.isEmpty() && previous.topic == choice.topic &&
      (previous.poseTopic.isEmpty() || has(previous.poseTopic, isPoseTopic))) {
    choice.poseTopic = previous.poseTopic;
  } else if (has("/tf", isPoseTopic)) {
    choice.poseTopic = "/tf";
  } else {
    const auto odometry = std::find_if(topics.begin(), topics.end(),
                                       [](const BagTopic& t) { return t.type == "nav_msgs/Odometry"; });
    if (odometry != topics.end()) choice.poseTopic = odometry->name;
  }
  return choice;
}

bool isCleanedRun(const QString& dir) {
  return QFileInfo(QDir(dir).filePath("clean.json")).isFile();
}

CleanedRun readCleanedRun(const QString& dir) {
  const std::string path = QDir(dir).filePath("clean.json").toStdString();
  std::ifstream in(path);
  if (!in) throw std::runtime_error(path + ": cannot open");
  CleanedRun run;
  try {
    const auto json = nlohmann::json::parse(in);
    const auto& input = json.at("input");
    run.params = dor::paramsFromJson(json.at("parameters"));
    run.first = dor::integerFrom<int>(json.at("first"), "\"first\"");
    run.gap = dor::integerFrom<int>(json.at("gap"), "\"gap\"");
    if (input.contains("kitti")) {
      run.kitti = QString::fromStdString(input.at("kitti").get<std::string>());
    } else if (input.contains("bag")) {
      run.bag = {QString::fromStdString(input.at("bag").get<std::string>()),
                 QString::fromStdString(input.value("topic", "")),
                 QString::fromStdString(input.value("pose_topic", ""))};
    } else {
      throw std::runtime_error("names no input (kitti or bag)");
    }
  } catch (const nlohmann::json::parse_error& e) {
    throw std::runtime_error(path + ": not valid JSON (" + e.what() + ")");
  } catch (const std::exception& e) {
    throw std::runtime_error(path + ": " + e.what());
  }
  return run;
}

}  // namespace dor::ui
