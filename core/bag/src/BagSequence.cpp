#include "dor/bag/BagSequence.hpp"

#include <nav_msgs/Odometry.h>
#include <rosbag/bag.h>
#include <rosbag/view.h>
#include <sensor_msgs/PointCloud2.h>
#include <tf2_msgs/TFMessage.h>

#include <boost/make_shared.hpp>

#include <algorithm>
#include <cmath>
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

// tf2's tolerance for a rotation quaternion's squared norm (TF_DENORMALIZED_QUATERNION).
constexpr double kQuaternionSquaredNormTolerance = 0.01;

// A transform refused as tf2 refuses it (TF_NAN_INPUT, TF_DENORMALIZED_QUATERNION): a NaN would
// reach every point the pose moves, and a quaternion far from unit length is no rotation. `where`
// names the message.
template <class Translation>
Eigen::Isometry3d isometry(const Translation& p, const geometry_msgs::Quaternion& r,
                           const std::string& where) {
  const Eigen::Vector3d translation(p.x, p.y, p.z);
  const Eigen::Quaterniond rotation(r.w, r.x, r.y, r.z);
  if (!translation.allFinite() || !rotation.coeffs().allFinite())
    throw std::runtime_error(where + ": a transform that is not finite");
  if (std::abs(rotation.squaredNorm() - 1) > kQuaternionSquaredNormTolerance) {
    char norm[32];
    std::snprintf(norm, sizeof(norm), "%.3g", rotation.norm());
    throw std::runtime_error(where + ": a rotation quaternion of norm " + norm + ", not 1");
  }
  Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
  t.linear() = rotation.normalized().toRotationMatrix();
  t.translation() = translation;
  return t;
}

void addTransforms(PoseBuffer& buffer, const tf2_msgs::TFMessage& message, bool fixed,
                   const std::string& where) {
  for (const auto& t : message.transforms) {
    const auto childToParent = isometry(t.transform.translation, t.transform.rotation, where);
    if (fixed)
      buffer.addStatic(frameId(t.header.frame_id), frameId(t.child_frame_id), childToParent);
    else
      buffer.addSample(frameId(t.header.frame_id), frameId(t.child_frame_id), t.header.stamp.toSec(),
                       childToParent);
  }
}

// A message's serialized bytes, walked field by field before ROS deserializes them: ROS's
// deserializer sizes each array by its length field before it reads the elements, so a length
// beyond the message would allocate gigabytes.
class SerializedMessage {
 public:
  explicit SerializedMessage(const rosbag::MessageInstance& m) : bytes_(m.size()) {
    ros::serialization::OStream out(bytes_.data(), static_cast<std::uint32_t>(bytes_.size()));
    m.write(out);
  }

  void skip(std::size_t n) {
    if (n > bytes_.size() - at_) throw std::runtime_error("a field runs past the message's end");
    at_ += n;
  }

  std::size_t length() {
    skip(4);
    std::uint32_t n;
    std::memcpy(&n, bytes_.data() + at_ - 4, 4);
    return n;
  }

  void header() {
    skip(4 + 8);     // seq, stamp
    skip(length());  // frame_id
  }

  template <class Message>
  boost::shared_ptr<Message> deserialize() {
    auto message = boost::make_shared<Message>();
    ros::serialization::IStream in(bytes_.data(), static_cast<std::uint32_t>(bytes_.size()));
    ros::serialization::deserialize(in, *message);
    return message;
  }

 private:
  std::vector<std::uint8_t> bytes_;
  std::size_t at_ = 0;
};

void walkPointCloud2(SerializedMessage& m) {
  m.header();
  m.skip(4 + 4);  // height, width
  const std::size_t fields = m.length();
  for (std::size_t f = 0; f < fields; ++f) {
    m.skip(m.length());  // name
    m.skip(4 + 1 + 4);   // offset, datatype, count
  }
  m.skip(1 + 4 + 4);   // is_bigendian, point_step, row_step
  m.skip(m.length());  // data
}

void walkOdometry(SerializedMessage& m) {
  m.header();
  m.skip(m.length());             // child_frame_id
  m.skip(8 * (7 + 36 + 6 + 36));  // pose, its covariance, twist, its covariance
}

void walkTfMessage(SerializedMessage& m) {
  const std::size_t transforms = m.length();
  for (std::size_t t = 0; t < transforms; ++t) {
    m.header();
    m.skip(m.length());   // child_frame_id
    m.skip(8 * (3 + 4));  // translation, rotation
  }
}

// The message as `Message`, once its type's checksum and its layout are checked; `where` names it.
template <class Message>
boost::shared_ptr<Message> readChecked(const rosbag::MessageInstance& m, void (*walk)(SerializedMessage&),
                                       const std::string& where) {
  const std::string type = ros::message_traits::datatype<Message>();
  try {
    if (!m.isType<Message>())
      throw std::runtime_error("not a " + type + " (its md5sum is " + m.getMD5Sum() + ", " + type + "'s is " +
                               ros::message_traits::md5sum<Message>() + ")");
    SerializedMessage bytes(m);
    walk(bytes);
    return bytes.deserialize<Message>();
  } catch (const std::exception& e) {
    throw std::runtime_error(where + ": cannot read (" + e.what() + ")");
  }
}

class BagScans final : public ScanSequence {
 public:
  BagScans(const std::string& file, const std::string& topic, const std::string& poseTopic)
      : file_(file), topic_(topic), poseTopic_(poseTopic) {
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
    // Each transform is finite, but a chain of them can still overflow.
    if (!pose->matrix().allFinite())
      throw std::runtime_error(where(i) + ": its pose from " + poseTopic_ + " is not finite");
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

  sensor_msgs::PointCloud2::ConstPtr instantiate(std::size_t i) const {
    if (i >= messages_.size())
      throw std::runtime_error(file_ + ": " + topic_ + " has " + std::to_string(messages_.size()) +
                               " scans, no scan " + std::to_string(i));
    const std::lock_guard lock(mutex_);  // one reader at a time: rosbag::Bag is not thread-safe
    return readChecked<sensor_msgs::PointCloud2>(messages_[i], walkPointCloud2, where(i));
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
      std::map<std::string, std::size_t> read;  // messages per topic, to name the one that fails
      for (const auto& m : view) {
        const std::string where = m.getTopic() + " #" + std::to_string(read[m.getTopic()]++);
        if (m.getTopic() == kTfStatic && m.getDataType() == kTf) {
          addTransforms(*poses_, *readChecked<tf2_msgs::TFMessage>(m, walkTfMessage, where),
                        poseTopic != kTfStatic, where);
        } else if (m.getTopic() != poseTopic) {
          continue;
        } else if (m.getDataType() == kOdometry) {
          const auto odometry = readChecked<nav_msgs::Odometry>(m, walkOdometry, where);
          const auto& pose = odometry->pose.pose;
          odometryChild_ = frameId(odometry->child_frame_id);
          poses_->addSample(frameId(odometry->header.frame_id), odometryChild_,
                            odometry->header.stamp.toSec(), isometry(pose.position, pose.orientation, where));
        } else if (m.getDataType() == kTf) {
          addTransforms(*poses_, *readChecked<tf2_msgs::TFMessage>(m, walkTfMessage, where), false, where);
        }
      }
    } catch (const std::exception& e) {
      throw std::runtime_error(file_ + ": " + poseTopic + ": " + e.what());
    }
  }

  std::string file_, topic_, poseTopic_;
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
