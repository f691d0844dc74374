#include "SequenceOptions.hpp"

#include <filesystem>
#include <stdexcept>

#ifdef DOR_HAVE_BAG
#include "dor/bag/BagSequence.hpp"
#endif

void SequenceOptions::addKittiOption(CLI::App& app) {
  app.add_option("--kitti", kitti, "KITTI-style sequence folder (velodyne/, poses.txt, calib.txt)");
}

void SequenceOptions::addBagOptions(CLI::App& app) {
  app.add_option("--bag", bag, "ROS 1 bag; scans are the messages of --topic, by index");
  app.add_option("--topic", topic, "sensor_msgs/PointCloud2 topic of the bag (e.g. /points)");
  app.add_option("--pose-topic", poseTopic,
                 "nav_msgs/Odometry or tf2_msgs/TFMessage (/tf) topic for the poses");
}

std::shared_ptr<const dor::ScanSequence> SequenceOptions::open() const {
  if (!kitti.empty() && !bag.empty()) throw std::runtime_error("give either --kitti or --bag, not both");
  if (!kitti.empty()) return dor::openKittiScans(kitti);
  if (bag.empty()) throw std::runtime_error("give --kitti DIR or --bag FILE --topic T");
  if (topic.empty()) throw std::runtime_error(bag + ": --topic is needed with --bag");
#ifdef DOR_HAVE_BAG
  return dor::bag::openBagSequence(bag, topic, poseTopic);
#else
  throw std::runtime_error(bag +
                           ": this dor was built without ROS bag support (install librosbag-storage-dev, "
                           "libsensor-msgs-dev, libnav-msgs-dev and libtf2-msgs-dev, then rebuild)");
#endif
}

nlohmann::json SequenceOptions::toJson() const {
  const auto absolute = [](const std::string& path) { return std::filesystem::absolute(path).string(); };
  if (!kitti.empty()) return {{"kitti", absolute(kitti)}};
  return {{"bag", absolute(bag)}, {"topic", topic}, {"pose_topic", poseTopic}};
}

SequenceOptions SequenceOptions::fromJson(const nlohmann::json& json) {
  SequenceOptions options;
  options.kitti = json.value("kitti", "");
  options.bag = json.value("bag", "");
  options.topic = json.value("topic", "");
  options.poseTopic = json.value("pose_topic", "");
  return options;
}
