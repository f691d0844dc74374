#include "dor/bag/BagSequence.hpp"

#include <gtest/gtest.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <map>
#include <string_view>

#include "../sim/SimTestUtil.hpp"
#include "BagWriter.hpp"

namespace dor::bag {
namespace {

using sim::test::TempDir;

const sim::GeneratedSequence& sequence() {
  static const sim::GeneratedSequence s = [] {
    sim::SceneConfig config;
    config.frames = 4;
    config.lidar.points_scale = 0.1;
    return sim::generateSequence(config);
  }();
  return s;
}

using rosbag::compression::CompressionType;

const std::string& bagFile(CompressionType compression = rosbag::compression::Uncompressed) {
  static TempDir dir("bag");
  static std::map<CompressionType, std::string> files;
  auto& file = files[compression];
  if (file.empty()) {
    file = (dir.path() / ("drive" + std::to_string(int(compression)) + ".bag")).string();
    test::writeBag(sequence(), file, compression);
  }
  return file;
}

std::string errorOf(const std::function<void()>& f) {
  try {
    f();
  } catch (const std::runtime_error& e) {
    return e.what();
  }
  return "(no error)";
}

// A bag holding one cloud on /points, with the layout that `edit` gives it.
std::string bagWithCloud(const TempDir& dir, const std::function<void(sensor_msgs::PointCloud2&)>& edit) {
  auto cloud = test::pointCloud(sequence().frames[0].frame, test::kStartTime, 0);
  edit(cloud);
  const std::string path = (dir.path() / "layout.bag").string();
  rosbag::Bag bag(path, rosbag::bagmode::Write);
  bag.write("/points", ros::Time(test::kStartTime), cloud);
  bag.close();
  return path;
}

TEST(BagSequence, ListsTopics) {
  const auto topics = listTopics(bagFile());
  ASSERT_EQ(topics.size(), 4u);
  EXPECT_EQ(topics[0].name, "/odom");
  EXPECT_EQ(topics[0].type, "nav_msgs/Odometry");
  EXPECT_EQ(topics[1].name, "/points");
  EXPECT_EQ(topics[1].type, "sensor_msgs/PointCloud2");
  EXPECT_EQ(topics[1].messages, 4u);
  EXPECT_EQ(topics[3].name, "/tf_static");
}

TEST(BagSequence, ReadsTheScansAsWritten) {
  for (const auto compression :
       {rosbag::compression::Uncompressed, rosbag::compression::BZ2, rosbag::compression::LZ4}) {
    SCOPED_TRACE(int(compression));
    const auto scans = openBagSequence(bagFile(compression), "/points");
    ASSERT_EQ(scans->size(), 4u);
    EXPECT_EQ(scans->scanName(2), "000002");
    EXPECT_EQ(scans->source(), bagFile(compression));
    for (std::size_t i = 0; i < 4; ++i) {
      const Frame scan = scans->readScan(i);
      const Cloud& expected = *sequence().frames[i].frame.cloud;
      ASSERT_EQ(scan.size(), expected.size());
      EXPECT_TRUE(scan.has_intensity);
      for (std::size_t p = 0; p < scan.size(); p += 97) {
        EXPECT_EQ((*scan.cloud)[p].x, expected[p].x);
        EXPECT_EQ((*scan.cloud)[p].z, expected[p].z);
        EXPECT_EQ((*scan.cloud)[p].intensity, expected[p].intensity);
      }
      // The header stamp, not the record time 20 ms later.
      EXPECT_NEAR(*scan.timestamp, test::kStartTime + sequence().frames[i].time, 1e-6);
      EXPECT_NEAR(*scans->time(i), *scan.timestamp, 1e-9);
      EXPECT_FALSE(scans->pose(i));  // no pose topic
    }
    EXPECT_NE(errorOf([&] { scans->readScan(4); }).find("no scan 4"), std::string::npos);
  }
}

TEST(BagSequence, PosesFromOdometryOrTfGiveTheLidarsMotion) {
  for (const char* topic : {"/odom", "/tf"}) {
    const auto scans = openBagSequence(bagFile(), "/points", topic);
    for (int i = 1; i < 4; ++i) {
      const Eigen::Matrix4d bToA = scans->pose(0)->inverse() * *scans->pose(static_cast<std::size_t>(i));
      EXPECT_TRUE(bToA.isApprox(sequence().transformBToA(0, i), 1e-9)) << topic << " scan " << i << "\n"
                                                                       << bToA;
    }
  }
}

TEST(BagSequence, ReadsFromSeveralThreads) {
  const auto scans = openBagSequence(bagFile(), "/points", "/odom");
  std::vector<std::size_t> sizes(16);
  tbb::parallel_for(std::size_t{0}, sizes.size(), [&](std::size_t k) {
    const Frame scan = scans->readScan(k % 4);
    sizes[k] = scan.size() + (scans->pose(k % 4) ? 0 : 1);
  });
  for (std::size_t k = 0; k < sizes.size(); ++k) EXPECT_EQ(sizes[k], sequence().frames[k % 4].frame.size());
}

TEST(BagSequence, ScansOutsideThePosesHaveNone) {
  TempDir dir("bag_late");
  const std::string path = (dir.path() / "late.bag").string();
  {
    rosbag::Bag bag(path, rosbag::bagmode::Write);
    for (int i = 0; i < 3; ++i) {
      const double stamp = test::kStartTime + 0.1 * i;
      bag.write("/points", ros::Time(stamp), test::pointCloud(sequence().frames[0].frame, stamp, 0));
      if (i == 0) continue;  // the odometry starts late
      nav_msgs::Odometry odometry;
      odometry.header.stamp = ros::Time(stamp);
      odometry.header.frame_id = "odom";
      odometry.child_frame_id = "velodyne";
      odometry.pose.pose.orientation.w = 1;
      bag.write("/odom", ros::Time(stamp), odometry);
    }
  }
  const auto scans = openBagSequence(path, "/points", "/odom");
  EXPECT_FALSE(scans->pose(0));
  EXPECT_TRUE(scans->pose(1));
  EXPECT_TRUE(scans->pose(2));
}

TEST(BagSequence, NamesTheProblem) {
  TempDir dir("bag_errors");
  const auto missing = errorOf([] { openBagSequence(bagFile(), "/velodyne_points"); });
  EXPECT_NE(missing.find("no topic '/velodyne_points'"), std::string::npos) << missing;
  EXPECT_NE(missing.find("/points (sensor_msgs/PointCloud2)"), std::string::npos) << missing;
  const auto wrongType = errorOf([] { openBagSequence(bagFile(), "/odom"); });
  EXPECT_NE(wrongType.find("/odom is nav_msgs/Odometry, not sensor_msgs/PointCloud2"), std::string::npos)
      << wrongType;
  const auto wrongPose = errorOf([] { openBagSequence(bagFile(), "/points", "/points"); });
  EXPECT_NE(wrongPose.find("pose topic /points is sensor_msgs/PointCloud2"), std::string::npos) << wrongPose;
  const std::string notABag = (dir.path() / "scan.bag").string();
  std::ofstream(notABag) << "not a bag";
  const auto unreadable = errorOf([&] { openBagSequence(notABag, "/points"); });
  EXPECT_EQ(unreadable.rfind(notABag + ": not a readable ROS 1 bag", 0), 0u) << unreadable;
}

// A record length that claims more than the file holds (found by fuzzing: rosbag allocated the
// 2.3 GB a connection record claimed) and a bag cut short are refused before rosbag reads them.
TEST(BagSequence, ARecordLongerThanTheFileIsRefusedBeforeItIsRead) {
  TempDir dir("bag_lengths");
  const std::string bytes = sim::test::readBytes(bagFile());
  const std::string lying = (dir.path() / "lying.bag").string();
  std::string corrupt = bytes;
  const std::size_t firstRecord = std::string_view("#ROSBAG V2.0\n").size();
  corrupt.replace(firstRecord, 4, "\xff\xff\xff\x7f");
  std::ofstream(lying, std::ios::binary) << corrupt;
  const auto claimed = errorOf([&] { listTopics(lying); });
  EXPECT_EQ(
      claimed.rfind(
          lying + ": not a readable ROS 1 bag (a record's header at byte 13 claims 2147483647 bytes", 0),
      0u)
      << claimed;
  const std::string cut = (dir.path() / "cut.bag").string();
  std::ofstream(cut, std::ios::binary) << bytes.substr(0, bytes.size() - 3);
  const auto truncated = errorOf([&] { openBagSequence(cut, "/points"); });
  EXPECT_EQ(truncated.rfind(cut + ": not a readable ROS 1 bag (", 0), 0u) << truncated;
}

// The top-level records of a bag: where each starts, its op, where its data is.
struct BagRecord {
  std::size_t at, dataAt, dataSize;
  int op;
};

std::vector<BagRecord> recordsOf(const std::string& bytes) {
  const auto u32 = [&](std::size_t at) {
    std::uint32_t v;
    std::memcpy(&v, bytes.data() + at, 4);
    return std::size_t{v};
  };
  std::vector<BagRecord> records;
  for (std::size_t at = std::string_view("#ROSBAG V2.0\n").size(); at < bytes.size();) {
    const std::size_t headerSize = u32(at);
    const std::string header = bytes.substr(at + 4, headerSize);
    const auto op = header.find("op=");
    const std::size_t dataAt = at + 8 + headerSize;
    records.push_back({at, dataAt, u32(dataAt - 4), op == std::string::npos ? -1 : header[op + 3]});
    at = dataAt + records.back().dataSize;
  }
  return records;
}

std::string refusal(const TempDir& dir, const std::string& bytes) {
  const std::string path = (dir.path() / "corrupt.bag").string();
  std::ofstream(path, std::ios::binary | std::ios::trunc) << bytes;
  return errorOf([&] { listTopics(path); });
}

// rosbag parses record headers without bounds and reads a message wherever an index points
// (fuzzing found a field whose length ran past its record header): the structure is checked first.
TEST(BagSequence, ABrokenStructureIsRefusedBeforeRosbagReadsIt) {
  TempDir dir("bag_structure");
  const std::string bytes = sim::test::readBytes(bagFile());
  const auto records = recordsOf(bytes);
  const auto find = [&](int op) {
    return *std::find_if(records.begin(), records.end(), [&](const BagRecord& r) { return r.op == op; });
  };
  const std::string prefix = (dir.path() / "corrupt.bag").string() + ": not a readable ROS 1 bag (";

  std::string fieldPastHeader = bytes;
  fieldPastHeader[records[0].at + 4] = '\x7f';  // the first field's length
  EXPECT_EQ(refusal(dir, fieldPastHeader)
                .rfind(prefix + "the header of the record at byte 13: a field claims 127 bytes"),
            0u)
      << refusal(dir, fieldPastHeader);

  std::string oldFormat = bytes;
  oldFormat.replace(0, 13, "#ROSRECORD V1.2\n");
  EXPECT_EQ(refusal(dir, oldFormat),
            prefix + "its first line is '#ROSRECORD V1.2', not '#ROSBAG V2.0', the only format DOR reads)");

  // The first index entry's offset (after the time) pointing inside the first message.
  const BagRecord index = find(4);
  std::string indexMidMessage = bytes;
  indexMidMessage[index.dataAt + 8] += 1;
  EXPECT_NE(refusal(dir, indexMidMessage)
                .find("the index at byte " + std::to_string(index.at) + " points at byte "),
            std::string::npos)
      << refusal(dir, indexMidMessage);

  const BagRecord info = find(6);
  std::string infoElsewhere = bytes;
  const auto chunkPos = infoElsewhere.find("chunk_pos=", info.at) + 10;
  infoElsewhere[chunkPos] += 1;
  EXPECT_NE(refusal(dir, infoElsewhere)
                .find("the chunk info at byte " + std::to_string(info.at) + " points at byte "),
            std::string::npos)
      << refusal(dir, infoElsewhere);

  std::string compressed = sim::test::readBytes(bagFile(rosbag::compression::BZ2));
  const BagRecord chunk = recordsOf(compressed)[1];
  ASSERT_EQ(chunk.op, 5);
  compressed[chunk.dataAt + 10] ^= 0x55;
  EXPECT_EQ(refusal(dir, compressed),
            prefix + "the chunk at byte " + std::to_string(chunk.at) + " does not decompress as bz2)");
}

// A pose message whose type's checksum is not its type's (fuzzing found rosbag then handing back
// no message, read as one) or whose transform count runs past it (ROS would allocate the
// transforms it claims before reading them) is refused, naming the message.
TEST(BagSequence, APoseMessageThatIsNotWhatItsTypeSaysIsRefusedNamingIt) {
  TempDir dir("bag_pose_messages");
  const std::string bytes = sim::test::readBytes(bagFile());
  const auto write = [&](const std::string& corrupt) {
    const std::string path = (dir.path() / "poses.bag").string();
    std::ofstream(path, std::ios::binary | std::ios::trunc) << corrupt;
    return path;
  };

  std::string otherChecksum = bytes;
  const std::string tfChecksum = ros::message_traits::md5sum<tf2_msgs::TFMessage>();
  int connections = 0;
  for (auto at = otherChecksum.find("topic=/tf_static"); at != std::string::npos;
       at = otherChecksum.find("topic=/tf_static", at + 1)) {
    const auto md5 = otherChecksum.find("md5sum=" + tfChecksum, at);
    ASSERT_NE(md5, std::string::npos);
    otherChecksum[md5 + 7] = tfChecksum[0] == '0' ? '1' : '0';
    ++connections;
  }
  ASSERT_GT(connections, 0);
  const auto checksum = errorOf([&] { openBagSequence(write(otherChecksum), "/points", "/odom"); });
  EXPECT_NE(checksum.find("/tf_static #0: cannot read (not a tf2_msgs/TFMessage (its md5sum is "),
            std::string::npos)
      << checksum;

  // The mounting's message on /tf_static is written first: its transform count comes before the
  // first transform's seq, stamp and frame id "base_link".
  std::string countPastTheEnd = bytes;
  const auto frame = countPastTheEnd.find(std::string("\x09\0\0\0base_link", 13));
  ASSERT_NE(frame, std::string::npos);
  countPastTheEnd.replace(frame - 16, 4, "\xff\xff\xff\x7f");
  const auto count = errorOf([&] { openBagSequence(write(countPastTheEnd), "/points", "/tf"); });
  EXPECT_NE(count.find("/tf_static #0: cannot read (a field runs past the message's end)"), std::string::npos)
      << count;
}

// Found by fuzzing: a NaN in a pose message reached the scans' poses. Such transforms are refused
// as tf2 refuses them, naming the message; a chain of finite ones that overflows is refused too.
TEST(BagSequence, APoseThatIsNotARigidMotionIsRefusedNamingIt) {
  TempDir dir("bag_pose_values");
  const auto bagWithOdometry = [&](const geometry_msgs::Pose& second, const geometry_msgs::Transform& mount) {
    const std::string path = (dir.path() / "poses.bag").string();
    rosbag::Bag bag(path, rosbag::bagmode::Write);
    tf2_msgs::TFMessage fixed;
    fixed.transforms.resize(1);
    fixed.transforms[0].header.frame_id = "base_link";
    fixed.transforms[0].child_frame_id = "velodyne";
    fixed.transforms[0].transform = mount;
    bag.write("/tf_static", ros::Time(test::kStartTime), fixed);
    for (int i = 0; i < 2; ++i) {
      const double stamp = test::kStartTime + 0.1 * i;
      bag.write("/points", ros::Time(stamp), test::pointCloud(sequence().frames[0].frame, stamp, 0));
      nav_msgs::Odometry odometry;
      odometry.header.stamp = ros::Time(stamp);
      odometry.header.frame_id = "odom";
      odometry.child_frame_id = "base_link";
      odometry.pose.pose.orientation.w = 1;
      if (i == 1) odometry.pose.pose = second;
      bag.write("/odom", ros::Time(stamp), odometry);
    }
    bag.close();
    return path;
  };
  geometry_msgs::Transform mount;
  mount.rotation.w = 1;
  geometry_msgs::Pose pose;
  pose.orientation.w = 1;

  geometry_msgs::Pose nan = pose;
  nan.position.y = std::numeric_limits<double>::quiet_NaN();
  const auto notFinite = errorOf([&] { openBagSequence(bagWithOdometry(nan, mount), "/points", "/odom"); });
  EXPECT_NE(notFinite.find(": /odom: /odom #1: a transform that is not finite"), std::string::npos)
      << notFinite;

  geometry_msgs::Pose zero = pose;
  zero.orientation.w = 0;
  const auto noRotation = errorOf([&] { openBagSequence(bagWithOdometry(zero, mount), "/points", "/odom"); });
  EXPECT_NE(noRotation.find("/odom #1: a rotation quaternion of norm 0, not 1"), std::string::npos)
      << noRotation;

  geometry_msgs::Transform infiniteMount = mount;
  infiniteMount.rotation.x = std::numeric_limits<double>::infinity();
  const auto mountError =
      errorOf([&] { openBagSequence(bagWithOdometry(pose, infiniteMount), "/points", "/odom"); });
  EXPECT_NE(mountError.find("/tf_static #0: a transform that is not finite"), std::string::npos)
      << mountError;

  geometry_msgs::Pose far = pose;
  far.position.x = 1e308;
  geometry_msgs::Transform farMount = mount;
  farMount.translation.x = 1e308;
  const auto path = bagWithOdometry(far, farMount);
  const auto scans = openBagSequence(path, "/points", "/odom");
  const auto overflow = errorOf([&] { scans->pose(1); });
  EXPECT_EQ(overflow, path + " /points #1: its pose from /odom is not finite");
  // Nearly a unit quaternion, as a float-rounded driver writes it, is a rotation.
  geometry_msgs::Pose rounded = pose;
  rounded.orientation.w = 1.004;
  EXPECT_TRUE(openBagSequence(bagWithOdometry(rounded, mount), "/points", "/odom")->pose(1));
}

TEST(BagSequence, RejectsLayoutsItCannotReadNamingTheFields) {
  TempDir dir("bag_layouts");
  const auto readError = [&](const std::function<void(sensor_msgs::PointCloud2&)>& edit) {
    const auto path = bagWithCloud(dir, edit);
    return errorOf([&] { openBagSequence(path, "/points")->readScan(0); });
  };
  using F = sensor_msgs::PointField;
  const auto integerX = readError([](auto& c) { c.fields[0].datatype = F::INT16; });
  EXPECT_NE(integerX.find("'x' is int16, not float32 or float64"), std::string::npos) << integerX;
  EXPECT_NE(integerX.find("fields x:int16@0 y:float32@4 z:float32@8 intensity:float32@12 ring:uint16@16"),
            std::string::npos)
      << integerX;
  EXPECT_NE(integerX.find(" #0: "), std::string::npos) << integerX;
  const auto noZ = readError([](auto& c) { c.fields.erase(c.fields.begin() + 2); });
  EXPECT_NE(noZ.find("no 'z' field"), std::string::npos) << noZ;
  const auto bigEndian = readError([](auto& c) { c.is_bigendian = true; });
  EXPECT_NE(bigEndian.find("big-endian"), std::string::npos) << bigEndian;
  const auto short_ = readError([](auto& c) { c.data.resize(c.data.size() / 2); });
  EXPECT_NE(short_.find("data bytes"), std::string::npos) << short_;
  const auto past = readError([](auto& c) { c.fields[3].offset = 20; });
  EXPECT_NE(past.find("'intensity' reaches past the point step"), std::string::npos) << past;
}

TEST(BagSequence, ReadsDoublePrecisionAndOrganisedClouds) {
  TempDir dir("bag_organised");
  const Cloud& expected = *sequence().frames[0].frame.cloud;
  // float64 x y z, uint8 intensity, 2 rows with padding at the end of each.
  const auto path = bagWithCloud(dir, [&](sensor_msgs::PointCloud2& c) {
    using F = sensor_msgs::PointField;
    const std::uint32_t half = static_cast<std::uint32_t>(expected.size() / 2);
    c.fields.clear();
    for (std::uint32_t a = 0; a < 3; ++a) {
      F f;
      f.name = std::string(1, static_cast<char>('x' + a));
      f.offset = 8 * a;
      f.datatype = F::FLOAT64;
      f.count = 1;
      c.fields.push_back(f);
    }
    F intensity;
    intensity.name = "intensity";
    intensity.offset = 24;
    intensity.datatype = F::UINT8;
    intensity.count = 1;
    c.fields.push_back(intensity);
    c.point_step = 25;
    c.width = half;
    c.height = 2;
    c.row_step = half * c.point_step + 7;
    c.data.assign(static_cast<std::size_t>(c.row_step) * 2, 0);
    for (std::uint32_t i = 0; i < 2 * half; ++i) {
      std::uint8_t* out = c.data.data() + (i / half) * c.row_step + (i % half) * c.point_step;
      const double xyz[3] = {expected[i].x, expected[i].y, expected[i].z};
      std::memcpy(out, xyz, 24);
      out[24] = static_cast<std::uint8_t>(i % 200);
    }
  });
  const Frame scan = openBagSequence(path, "/points")->readScan(0);
  ASSERT_EQ(scan.size(), expected.size() / 2 * 2);
  for (std::size_t i = 0; i < scan.size(); i += 101) {
    EXPECT_EQ((*scan.cloud)[i].x, expected[i].x);
    EXPECT_EQ((*scan.cloud)[i].y, expected[i].y);
    EXPECT_EQ((*scan.cloud)[i].intensity, static_cast<float>(i % 200));
  }
}

}  // namespace
}  // namespace dor::bag
