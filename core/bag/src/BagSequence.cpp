#include "dor/bag/BagSequence.hpp"

#include <nav_msgs/Odometry.h>
#include <rosbag/bag.h>
#include <rosbag/view.h>
#include <sensor_msgs/PointCloud2.h>
#include <tf2_msgs/TFMessage.h>

#include <boost/make_shared.hpp>

#include <algorithm>
#include <cstdio>
#include <cstring>
#include <map>
#include <mutex>
#include <stdexcept>

#include "BagStructure.hpp"
#include "PointCloud2.hpp"
#include "dor/bag/PoseBuffer.hpp"

namespace dor::bag {
namespace {

constexpr const char* kPointCloud = "sensor_msgs/PointCloud2";
constexpr const char* kOdometry = "nav_msgs/Odometry";
constexpr const char* kTf = "tf2_msgs/TFMessage";
constexpr const char* kTfStatic = "/tf_static";

void openBag(rosbag::Bag& bag, const std::string& file) {
  checkBagStructure(file);
  try {
    bag.open(file, rosbag::bagmode::Read);
  } catch (const rosbag::BagException& e) {
    throw std::runtime_error(file + ": not a readable ROS 1 bag (" + e.what() + ")");
  }
}

std::vector<TopicInfo> topicsOf(const rosbag::Bag& bag) {
  std::map<std::string, TopicInfo> topics;
  rosbag::View view(bag);
  for (const auto* c : view.getConnections()) topics[c->topic] = {c->topic, c->datatype, 0};
  for (const auto& m : view) ++topics[m.getTopic()].messages;
  std::vector<TopicInfo> out;
  for (auto& [name, info] : topics) out.push_back(std::move(info));
  return out;
}

std::string describe(const std::vector<TopicInfo>& topics) {
  std::string out;
  for (const auto& t : topics) out += (out.empty() ? "" : ", ") + t.name + " (" + t.type + ")";
  return out.empty() ? "none" : out;
}

// tf frame ids may carry a leading slash (tf1 style); tf2 drops it.
std::string frameId(std::string id) {
  if (!id.empty() && id.front() == '/') id.erase(0, 1);
  return id;
}

Eigen::Isometry3d isometry(double tx, double ty, double tz, double qw, double qx, double qy, double qz) {
  Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
  t.linear() = Eigen::Quaterniond(qw, qx, qy, qz).normalized().toRotationMatrix();
  t.translation() = Eigen::Vector3d(tx, ty, tz);
  return t;
}

void addTransforms(PoseBuffer& buffer, const tf2_msgs::TFMessage& message, bool fixed) {
  for (const auto& t : message.transforms) {
    const auto& r = t.transform.rotation;
    const auto& p = t.transform.translation;
    const auto childToParent = isometry(p.x, p.y, p.z, r.w, r.x, r.y, r.z);
    if (fixed)
      buffer.addStatic(frameId(t.header.frame_id), frameId(t.child_frame_id), childToParent);
    else
      buffer.addSample(frameId(t.header.frame_id), frameId(t.child_frame_id), t.header.stamp.toSec(),
                       childToParent);
  }
}

class BagScans final : public ScanSequence {
 public:
  BagScans(const std::string& file, const std::string& topic, const std::string& poseTopic)
      : file_(file), topic_(topic) {
    openBag(bag_, file);
    const auto topics = topicsOf(bag_);
    const auto info =
        std::find_if(topics.begin(), topics.end(), [&](const auto& t) { return t.name == topic; });
    if (info == topics.end())
      throw std::runtime_error(file + ": no topic '" + topic + "' (topics: " + describe(topics) + ")");
    if (info->type != kPointCloud)
      throw std::runtime_error(file + ": " + topic + " is " + info->type + ", not " + kPointCloud);
    rosbag::View view(bag_, rosbag::TopicQuery(topic));
    for (const auto& m : view) messages_.push_back(m);
    if (messages_.empty()) throw std::runtime_error(file + ": " + topic + " has no messages");
    headers_.resize(messages_.size());
    if (!poseTopic.empty()) loadPoses(topics, poseTopic);
  }

  std::size_t size() const override { return messages_.size(); }

  std::string scanName(std::size_t i) const override {
    char name[32];
    std::snprintf(name, sizeof(name), "%06zu", i);
    return name;
  }

  Frame read(std::size_t i, std::size_t maxPoints) const override {
    const auto message = instantiate(i);
    const std::uint64_t points = std::uint64_t{message->width} * message->height;
    if (points > maxPoints)
      throw std::runtime_error(where(i) + ": " + std::to_string(points) + " points, more than --max-points " +
                               std::to_string(maxPoints));
    Frame frame = frameFromPointCloud2(*message, where(i));
    frame.timestamp = header(i, message.get()).stamp;
    return frame;
  }

  std::optional<Eigen::Matrix4d> pose(std::size_t i) const override {
    if (!poses_) return std::nullopt;
    const Header h = header(i, nullptr);
    const std::string& frame = poses_->has(h.frame) ? h.frame : odometryChild_;
    const auto pose = poses_->poseOf(frame, h.stamp);
    if (!pose) return std::nullopt;
    return pose->matrix();
  }

  std::optional<double> time(std::size_t i) const override { return header(i, nullptr).stamp; }

  std::string source() const override { return file_; }

 private:
  struct Header {
    double stamp = 0;   // s, the header's stamp, or the bag's record time when it has none
    std::string frame;  // the cloud's frame id
  };

  std::string where(std::size_t i) const { return file_ + " " + topic_ + " #" + std::to_string(i); }

  // The message's serialized bytes, once each string and array length in them is checked: ROS's
  // deserializer sizes each by its length field before it reads the bytes, and a length beyond
  // the message would allocate gigabytes.
  static std::vector<std::uint8_t> checkedBytes(const rosbag::MessageInstance& m) {
    std::vector<std::uint8_t> bytes(m.size());
    ros::serialization::OStream out(bytes.data(), static_cast<std::uint32_t>(bytes.size()));
    m.write(out);
    std::size_t at = 0;
    const auto skip = [&](std::size_t n) {
      if (n > bytes.size() - at) throw std::runtime_error("a field runs past the message's end");
      at += n;
    };
    const auto length = [&] {
      skip(4);
      std::uint32_t n;
      std::memcpy(&n, bytes.data() + at - 4, 4);
      return static_cast<std::size_t>(n);
    };
    skip(4 + 8);     // header.seq, header.stamp
    skip(length());  // header.frame_id
    skip(4 + 4);     // height, width
    const std::size_t fields = length();
    for (std::size_t f = 0; f < fields; ++f) {
      skip(length());   // name
      skip(4 + 1 + 4);  // offset, datatype, count
    }
    skip(1 + 4 + 4);  // is_bigendian, point_step, row_step
    skip(length());   // data
    return bytes;
  }

  sensor_msgs::PointCloud2::ConstPtr instantiate(std::size_t i) const {
    if (i >= messages_.size())
      throw std::runtime_error(file_ + ": " + topic_ + " has " + std::to_string(messages_.size()) +
                               " scans, no scan " + std::to_string(i));
    const std::lock_guard lock(mutex_);  // one reader at a time: rosbag::Bag is not thread-safe
    try {
      if (!messages_[i].isType<sensor_msgs::PointCloud2>())
        throw std::runtime_error("not a " + std::string(kPointCloud));
      std::vector<std::uint8_t> bytes = checkedBytes(messages_[i]);
      auto message = boost::make_shared<sensor_msgs::PointCloud2>();
      ros::serialization::IStream in(bytes.data(), static_cast<std::uint32_t>(bytes.size()));
      ros::serialization::deserialize(in, *message);
      return message;
    } catch (const std::exception& e) {
      throw std::runtime_error(where(i) + ": cannot read (" + e.what() + ")");
    }
  }

  // Stamps and frame ids are read with the scan and kept, so that poses cost no second read.
  Header header(std::size_t i, const sensor_msgs::PointCloud2* message) const {
    {
      const std::lock_guard lock(mutex_);
      if (i < headers_.size() && headers_[i]) return *headers_[i];
    }
    sensor_msgs::PointCloud2::ConstPtr read;
    if (!message) message = (read = instantiate(i)).get();
    Header h;
    h.stamp = message->header.stamp.isZero() ? messages_[i].getTime().toSec() : message->header.stamp.toSec();
    h.frame = frameId(message->header.frame_id);
    const std::lock_guard lock(mutex_);
    headers_[i] = h;
    return h;
  }

  void loadPoses(const std::vector<TopicInfo>& topics, const std::string& poseTopic) {
    const auto info =
        std::find_if(topics.begin(), topics.end(), [&](const auto& t) { return t.name == poseTopic; });
    if (info == topics.end())
      throw std::runtime_error(file_ + ": no pose topic '" + poseTopic + "' (topics: " + describe(topics) +
                               ")");
    if (info->type != kOdometry && info->type != kTf)
      throw std::runtime_error(file_ + ": pose topic " + poseTopic + " is " + info->type + ", not " +
                               kOdometry + " or " + kTf);
    poses_.emplace();
    try {
      std::vector<std::string> wanted = {poseTopic};
      if (poseTopic != kTfStatic) wanted.push_back(kTfStatic);
      rosbag::View view(bag_, rosbag::TopicQuery(wanted));
      for (const auto& m : view) {
        if (m.getTopic() == kTfStatic && m.getDataType() == kTf) {
          addTransforms(*poses_, *m.instantiate<tf2_msgs::TFMessage>(), poseTopic != kTfStatic);
        } else if (m.getTopic() != poseTopic) {
          continue;
        } else if (auto odometry = m.instantiate<nav_msgs::Odometry>()) {
          const auto& p = odometry->pose.pose.position;
          const auto& q = odometry->pose.pose.orientation;
          odometryChild_ = frameId(odometry->child_frame_id);
          poses_->addSample(frameId(odometry->header.frame_id), odometryChild_,
                            odometry->header.stamp.toSec(), isometry(p.x, p.y, p.z, q.w, q.x, q.y, q.z));
        } else if (auto tf = m.instantiate<tf2_msgs::TFMessage>()) {
          addTransforms(*poses_, *tf, false);
        }
      }
    } catch (const std::exception& e) {
      throw std::runtime_error(file_ + ": " + poseTopic + ": " + e.what());
    }
  }

  std::string file_, topic_;
  rosbag::Bag bag_;
  std::vector<rosbag::MessageInstance> messages_;  // the scans, in bag order
  mutable std::vector<std::optional<Header>> headers_;
  std::optional<PoseBuffer> poses_;
  std::string
      odometryChild_;  // the odometry's child frame: the sensor when the cloud's frame is not in the tree
  mutable std::mutex mutex_;
};

}  // namespace

std::vector<TopicInfo> listTopics(const std::string& file) {
  rosbag::Bag bag;
  openBag(bag, file);
  return topicsOf(bag);
}

std::shared_ptr<const ScanSequence> openBagSequence(const std::string& file, const std::string& topic,
                                                    const std::string& poseTopic) {
  return std::make_shared<BagScans>(file, topic, poseTopic);
}

}  // namespace dor::bag
