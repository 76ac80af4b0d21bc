#include "datasets/ros_bag_reader.h"

#include <gtest/gtest.h>

#include <boost/iostreams/copy.hpp>
#include <boost/iostreams/device/array.hpp>
#include <boost/iostreams/device/back_inserter.hpp>
#include <boost/iostreams/filter/bzip2.hpp>
#include <boost/iostreams/filtering_stream.hpp>
#include <lz4frame.h>

#include <cmath>
#include <cstring>
#include <fstream>
#include <limits>

#include "tests/test_support.h"

namespace lookout::datasets {
namespace {

constexpr float kInf = std::numeric_limits<float>::infinity();
constexpr float kNaN = std::numeric_limits<float>::quiet_NaN();

// Little-endian bytes of the bag format, written by hand so that the reader is tested
// against the format's description (wiki.ros.org/Bags/Format/2.0), not against itself.
void Put32(std::string* s, uint32_t v) { s->append(reinterpret_cast<const char*>(&v), 4); }
void PutF(std::string* s, float v) { s->append(reinterpret_cast<const char*>(&v), 4); }
std::string U32(uint32_t v) { return std::string(reinterpret_cast<const char*>(&v), 4); }
std::string Time(uint32_t sec, uint32_t nsec) { return U32(sec) + U32(nsec); }

std::string Fields(const std::vector<std::pair<std::string, std::string>>& f) {
  std::string s;
  for (const auto& [k, v] : f) {
    Put32(&s, static_cast<uint32_t>(k.size() + 1 + v.size()));
    s += k + "=" + v;
  }
  return s;
}

std::string Record(const std::vector<std::pair<std::string, std::string>>& header, const std::string& data) {
  std::string s, h = Fields(header);
  Put32(&s, static_cast<uint32_t>(h.size()));
  s += h;
  Put32(&s, static_cast<uint32_t>(data.size()));
  return s + data;
}

std::string Op(uint8_t op) { return std::string(1, static_cast<char>(op)); }

std::string Connection(uint32_t conn, const std::string& topic, const std::string& type) {
  return Record({{"op", Op(0x07)}, {"conn", U32(conn)}, {"topic", topic}},
                Fields({{"topic", topic}, {"type", type}, {"md5sum", "0"}, {"message_definition", "x"}}));
}

struct Scan {
  uint32_t sec = 0, nsec = 0;
  float angle_min = -1.5f, increment = 0.5f, range_min = 0.1f, range_max = 10.0f;
  std::vector<float> ranges;
};

std::string LaserScanBytes(const Scan& s) {
  std::string d;
  Put32(&d, 7);  // seq
  Put32(&d, s.sec);
  Put32(&d, s.nsec);
  Put32(&d, 5);
  d += "laser";
  PutF(&d, s.angle_min);
  PutF(&d, s.angle_min + s.increment * (s.ranges.size() - 1));
  PutF(&d, s.increment);
  PutF(&d, 0.0f);   // time_increment
  PutF(&d, 0.1f);   // scan_time
  PutF(&d, s.range_min);
  PutF(&d, s.range_max);
  Put32(&d, static_cast<uint32_t>(s.ranges.size()));
  for (float r : s.ranges) PutF(&d, r);
  Put32(&d, 1);  // one intensity
  PutF(&d, 100.0f);
  return d;
}

std::string Message(uint32_t conn, uint32_t sec, const std::string& data) {
  return Record({{"op", Op(0x02)}, {"conn", U32(conn)}, {"time", Time(sec, 500000000)}}, data);
}

std::string Compress(const std::string& plain, const std::string& how) {
  if (how == "none") return plain;
  if (how == "bz2") {
    std::string out;
    boost::iostreams::filtering_istream in;
    in.push(boost::iostreams::bzip2_compressor());
    in.push(boost::iostreams::array_source(plain.data(), plain.size()));
    boost::iostreams::copy(in, boost::iostreams::back_inserter(out));
    return out;
  }
  // The frame rosbag's roslz4 writes: independent blocks of at most 1 MiB (block size id
  // 6), a content checksum, no content size.
  LZ4F_preferences_t prefs{};
  prefs.frameInfo.blockSizeID = LZ4F_max1MB;
  prefs.frameInfo.blockMode = LZ4F_blockIndependent;
  prefs.frameInfo.contentChecksumFlag = LZ4F_contentChecksumEnabled;
  std::string out(LZ4F_compressFrameBound(plain.size(), &prefs), '\0');
  const size_t n = LZ4F_compressFrame(out.data(), out.size(), plain.data(), plain.size(), &prefs);
  EXPECT_FALSE(LZ4F_isError(n));
  out.resize(n);
  return out;
}

std::string Chunk(const std::string& records, const std::string& compression) {
  return Record({{"op", Op(0x05)}, {"compression", compression}, {"size", U32(static_cast<uint32_t>(records.size()))}},
                Compress(records, compression));
}

// magic + bag header (index_pos 0: an unindexed bag, read to its end) + chunks.
std::string Bag(const std::vector<std::string>& chunks, uint64_t index_pos = 0) {
  std::string s = "#ROSBAG V2.0\n";
  std::string pos(8, '\0');
  std::memcpy(pos.data(), &index_pos, 8);
  s += Record({{"op", Op(0x03)}, {"index_pos", pos}, {"conn_count", U32(2)}, {"chunk_count", U32(chunks.size())}},
              std::string(64, ' '));
  for (const auto& c : chunks) s += c;
  return s;
}

std::filesystem::path Write(const std::string& bytes, const std::string& name) {
  const auto p = testing::ScratchDir("bag") / name;
  std::ofstream(p, std::ios::binary) << bytes;
  return p;
}

// /scan: 4 LaserScans (the third with a zero stamp), /imu: 3 messages of another type.
std::string TwoTopicRecords() {
  std::string r = Connection(0, "/scan", "sensor_msgs/LaserScan") + Connection(1, "/imu", "sensor_msgs/Imu");
  for (uint32_t k = 0; k < 4; ++k) {
    Scan s;
    s.sec = k == 2 ? 0 : 100 + k;
    s.nsec = k == 2 ? 0 : 250000000;
    s.ranges = {1.0f + k, kInf, kNaN, 12.0f, 0.05f, -kInf, 2.5f};
    r += Message(0, 200 + k, LaserScanBytes(s));
    if (k < 3) r += Message(1, 200 + k, std::string(40, 'o'));
  }
  return r;
}

void PutD(std::string* s, double v) { s->append(reinterpret_cast<const char*>(&v), 8); }
void PutString(std::string* s, const std::string& v) {
  Put32(s, static_cast<uint32_t>(v.size()));
  *s += v;
}
// std_msgs/Header, then a planar pose as geometry_msgs Point/Vector3 + Quaternion (yaw).
void PutHeader(std::string* d, uint32_t sec, uint32_t nsec, const std::string& frame) {
  Put32(d, 1);
  Put32(d, sec);
  Put32(d, nsec);
  PutString(d, frame);
}
void PutPose(std::string* d, double x, double y, double yaw) {
  PutD(d, x);
  PutD(d, y);
  PutD(d, 0.3);  // z: not planar, ignored
  PutD(d, 0);
  PutD(d, 0);
  PutD(d, std::sin(yaw / 2));
  PutD(d, std::cos(yaw / 2));
}
std::string OdometryBytes(uint32_t sec, double x, double y, double yaw) {
  std::string d;
  PutHeader(&d, sec, 0, "odom");
  PutString(&d, "base_link");
  PutPose(&d, x, y, yaw);
  for (int i = 0; i < 36 + 6 + 36; ++i) PutD(&d, 0);  // covariance, twist, its covariance
  return d;
}
struct Transform {
  std::string parent, child;
  double x, y, yaw;
};
std::string TfBytes(uint32_t sec, const std::vector<Transform>& ts) {
  std::string d;
  Put32(&d, static_cast<uint32_t>(ts.size()));
  for (const auto& t : ts) {
    PutHeader(&d, sec, 0, t.parent);
    PutString(&d, t.child);
    PutPose(&d, t.x, t.y, t.yaw);
  }
  return d;
}

}  // namespace

// Odometry and the mount from tf, written by hand after the message definitions: the robot
// pose is interpolated at each scan's stamp, the laser pose is robot ∘ mount (the chain
// base_link -> plate -> laser), and a scan outside the poses' time span is dropped.
TEST(RosBagReaderTest, PosesFromOdometryOrTfAndTheMountFromTf) {
  const double kPi = std::acos(-1.0);
  for (const std::string source : {"odom", "tf"}) {
    SCOPED_TRACE(source);
    std::string r = TwoTopicRecords() + Connection(2, "/tf_static", "tf2_msgs/TFMessage") +
                    Connection(3, "/tf", "tf2_msgs/TFMessage");
    r += Message(2, 99, TfBytes(99, {{"/base_link", "plate", 0.2, 0.0, 0.0}}));
    r += Message(3, 99, TfBytes(99, {{"plate", "laser", 0.0, 0.1, kPi / 2}}));
    const double poses[3][4] = {{100, 0, 0, 0}, {102, 2, 1, kPi / 2}, {104, 2, 3, kPi}};
    if (source == "odom") {
      r += Connection(4, "/odom", "nav_msgs/Odometry");
      for (const auto& p : poses) r += Message(4, 1, OdometryBytes(uint32_t(p[0]), p[1], p[2], p[3]));
    } else {
      for (const auto& p : poses) r += Message(3, 1, TfBytes(uint32_t(p[0]), {{"odom", "base_link", p[1], p[2], p[3]}}));
    }
    const auto path = Write(Bag({Chunk(r, "lz4")}), source + ".bag");
    const LaserLog log = ReadLaserLog(path);
    EXPECT_EQ(log.report.poses, source == "odom" ? "/odom (nav_msgs/Odometry)" : "/tf odom -> base_link");
    EXPECT_EQ(log.report.mount_from, "tf base_link -> laser");
    EXPECT_EQ(log.report.skipped, 0);
    // Scans at 100.25, 101.25, 202.5 (its record time: outside, dropped) and 103.25.
    EXPECT_EQ(log.report.outside_poses, 1);
    ASSERT_EQ(log.scans.size(), 3u);
    const LaserScan& s = log.scans[1];
    EXPECT_DOUBLE_EQ(s.timestamp, 101.25);
    EXPECT_NEAR(s.robot_pose.x, 1.25, 1e-12);
    EXPECT_NEAR(s.robot_pose.y, 0.625, 1e-12);
    EXPECT_NEAR(s.robot_pose.theta, 0.625 * kPi / 2, 1e-12);
    // mount: (0.2, 0.1, pi/2) in the base frame.
    const Pose2D expect = s.robot_pose.Compose({0.2, 0.1, kPi / 2});
    EXPECT_NEAR(s.laser_pose.x, expect.x, 1e-12);
    EXPECT_NEAR(s.laser_pose.y, expect.y, 1e-12);
    EXPECT_NEAR(s.laser_pose.theta, expect.theta, 1e-12);
    // 103.25: theta from pi/2 towards pi (not wrapped the long way round).
    EXPECT_NEAR(log.scans[2].robot_pose.theta, kPi / 2 + 0.625 * kPi / 2, 1e-12);
    EXPECT_NE(log.report.Summary().find("poses from "), std::string::npos) << log.report.Summary();

    // An explicit mount wins over the bag's; pose source none puts the robot at the origin.
    LaserLogReadOptions o;
    o.mount = {0.5, 0, 0};
    o.ros_pose = "none";
    const LaserLog fixed = ReadLaserLog(path, o);
    ASSERT_EQ(fixed.scans.size(), 4u);
    EXPECT_EQ(fixed.report.poses, "");
    EXPECT_EQ(fixed.report.mount_from, "");
    EXPECT_DOUBLE_EQ(fixed.scans[1].laser_pose.x, 0.5);
    EXPECT_DOUBLE_EQ(fixed.scans[1].robot_pose.x, 0.0);
  }
  // Asking for odometry that the bag does not carry is an error naming the file.
  LaserLogReadOptions o;
  o.ros_pose = "odom";
  const auto plain = Write(Bag({Chunk(TwoTopicRecords(), "none")}), "plain.bag");
  try {
    ReadLaserLog(plain, o);
    FAIL() << "no error";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("plain.bag: no nav_msgs/Odometry"), std::string::npos) << e.what();
  }
}

TEST(RosBagReaderTest, ReadsTheOnlyLaserScanTopicWithRep117Ranges) {
  LaserLogReadOptions o;
  o.mount = {0.2, -0.1, 0.05};
  const auto path = Write(Bag({Chunk(TwoTopicRecords(), "none")}), "two.bag");
  ASSERT_TRUE(IsRosBag(path));
  const RosBagLaserLog bag = ReadRosBagLaserScans(path, o);
  EXPECT_EQ(bag.topic, "/scan");
  ASSERT_EQ(bag.topics.size(), 2u);
  EXPECT_EQ(bag.topics[1].name, "/imu");
  EXPECT_EQ(bag.topics[1].type, "sensor_msgs/Imu");
  EXPECT_EQ(bag.topics[0].messages, 4);
  EXPECT_EQ(bag.topics[1].messages, 3);
  const LaserLog& log = bag.log;
  EXPECT_EQ(log.report.format, LaserLogFormat::kRosBag);
  EXPECT_EQ(log.report.scans, 4);
  EXPECT_EQ(log.report.ignored, 3);  // the other topic's messages
  EXPECT_EQ(log.report.skipped, 0);
  EXPECT_FALSE(log.report.truncated);
  ASSERT_EQ(log.scans.size(), 4u);
  const LaserScan& s = log.scans[1];
  EXPECT_DOUBLE_EQ(s.timestamp, 101.25);
  EXPECT_DOUBLE_EQ(log.scans[2].timestamp, 202.5);  // stamp 0: the record's time
  EXPECT_FLOAT_EQ(s.start_angle, -1.5f);
  EXPECT_FLOAT_EQ(s.angle_increment, 0.5f);
  EXPECT_NEAR(s.Angle(6), 1.5, 1e-6);
  EXPECT_FLOAT_EQ(s.min_range, 0.1f);
  EXPECT_FLOAT_EQ(s.max_range, 10.0f);
  ASSERT_EQ(s.ranges.size(), 7u);
  EXPECT_FLOAT_EQ(s.ranges[0], 2.0f);
  // REP 117: +inf no return, NaN and -inf invalid; beyond range_max no return, below
  // range_min invalid.
  const BeamKind expect[] = {BeamKind::kHit,      BeamKind::kNoReturn, BeamKind::kInvalid,
                                   BeamKind::kNoReturn, BeamKind::kInvalid,  BeamKind::kInvalid,
                                   BeamKind::kHit};
  for (size_t i = 0; i < 7; ++i) EXPECT_EQ(s.Kind(i), expect[i]) << "beam " << i;
  EXPECT_EQ(log.report.invalid_ranges, 4 * 3);  // inf, NaN, -inf per scan
  // No odometry in the bag: the robot stays at the origin, the laser at its mount.
  EXPECT_DOUBLE_EQ(s.laser_pose.x, 0.2);
  EXPECT_DOUBLE_EQ(s.laser_pose.theta, 0.05);
  EXPECT_DOUBLE_EQ(s.robot_pose.x, 0.0);
  // ReadLaserLog knows a bag from its first line.
  const LaserLog again = ReadLaserLog(path, o);
  EXPECT_EQ(again.report.format, LaserLogFormat::kRosBag);
  ASSERT_EQ(again.scans.size(), 4u);
  EXPECT_NE(again.report.Summary().find("4 scans (ROS bag"), std::string::npos) << again.report.Summary();
}

TEST(RosBagReaderTest, Bz2AndLz4ChunksGiveTheSameScans) {
  const std::string records = TwoTopicRecords();
  const LaserLog plain = ReadLaserLog(Write(Bag({Chunk(records, "none")}), "none.bag"));
  for (const std::string how : {"bz2", "lz4"}) {
    const std::string chunk = Chunk(records, how);
    ASSERT_LT(chunk.size(), records.size()) << how << " compresses";
    const LaserLog log = ReadLaserLog(Write(Bag({chunk}), how + ".bag"));
    EXPECT_EQ(log.report.skipped, 0) << how;
    ASSERT_EQ(log.scans.size(), plain.scans.size()) << how;
    for (size_t k = 0; k < log.scans.size(); ++k) {
      EXPECT_EQ(log.scans[k].timestamp, plain.scans[k].timestamp) << how;
      ASSERT_EQ(log.scans[k].ranges.size(), plain.scans[k].ranges.size()) << how;
      EXPECT_EQ(std::memcmp(log.scans[k].ranges.data(), plain.scans[k].ranges.data(), 7 * sizeof(float)), 0) << how;
    }
  }
}

TEST(RosBagReaderTest, SeveralLaserTopicsNeedAChoiceAndTheErrorListsThem) {
  std::string r = Connection(0, "/front_scan", "sensor_msgs/LaserScan") + Connection(1, "/rear_scan", "sensor_msgs/LaserScan");
  Scan s;
  s.ranges = {1, 2, 3};
  for (uint32_t k = 0; k < 3; ++k) {
    s.sec = k + 1;
    r += Message(0, k, LaserScanBytes(s));
    s.ranges[0] = 9;
    r += Message(1, k, LaserScanBytes(s));
    r += Message(1, k, LaserScanBytes(s));
    s.ranges[0] = 1;
  }
  const auto path = Write(Bag({Chunk(r, "none")}), "two_lasers.bag");
  try {
    ReadLaserLog(path);
    FAIL() << "two LaserScan topics and none chosen";
  } catch (const std::runtime_error& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("two_lasers.bag"), std::string::npos) << what;
    EXPECT_NE(what.find("/front_scan (3), /rear_scan (6)"), std::string::npos) << what;
    EXPECT_NE(what.find("--topic"), std::string::npos) << what;
  }
  LaserLogReadOptions o;
  o.ros_topic = "/rear_scan";
  const LaserLog rear = ReadLaserLog(path, o);
  ASSERT_EQ(rear.scans.size(), 6u);
  EXPECT_FLOAT_EQ(rear.scans[0].ranges[0], 9.0f);
  EXPECT_EQ(rear.report.ignored, 3);
  o.ros_topic = "/scan";
  try {
    ReadLaserLog(path, o);
    FAIL() << "no such topic";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("no LaserScan messages on topic '/scan'"), std::string::npos) << e.what();
  }
  // And through the tool.
  const auto run = testing::RunLookout("track --log '" + path.string() + "'");
  EXPECT_NE(run.exit_code, 0);
  EXPECT_NE(run.output.find("choose one (--topic)"), std::string::npos) << run.output;
  const auto chosen = testing::RunLookout("track --log '" + path.string() + "' --topic /front_scan");
  EXPECT_EQ(chosen.exit_code, 0) << chosen.output;
  EXPECT_NE(chosen.output.find("3 scans (ROS bag"), std::string::npos) << chosen.output;
}

TEST(RosBagReaderTest, DamageIsSkippedAndReportedAndACutOffFileKeepsWhatItHas) {
  Scan s;
  s.ranges = {1, 2, 3, 4};
  const std::string conn = Connection(0, "/scan", "sensor_msgs/LaserScan");
  std::string first = conn, second, third;
  for (uint32_t k = 0; k < 3; ++k) first += Message(0, k, LaserScanBytes(s));
  for (uint32_t k = 3; k < 5; ++k) second += Message(0, k, LaserScanBytes(s));
  second += Message(0, 5, std::string(10, 'x'));  // too short for a LaserScan
  for (uint32_t k = 6; k < 8; ++k) third += Message(0, k, LaserScanBytes(s));
  const std::string c1 = Chunk(first, "none"), c2 = Chunk(second, "zstd"), c3 = Chunk(third, "none");

  // An unknown compression skips its chunk; a damaged stretch (here the bytes of the
  // third chunk's header) is stepped over to the next record that parses.
  std::string bag = Bag({c1, Chunk(second, "none"), c2, c3});
  const size_t c3_at = bag.size() - c3.size();
  for (size_t i = 0; i < 20; ++i) bag[c3_at + i] = '\xff';
  const LaserLog log = ReadLaserLog(Write(bag, "damaged.bag"));
  // 3 (first) + 2 (second; its short message skipped) + the third chunk's 2 messages,
  // found again as records after the damage.
  EXPECT_EQ(log.scans.size(), 7u);
  EXPECT_EQ(log.report.skipped, 3);  // the short message, the zstd chunk, the damage
  EXPECT_FALSE(log.report.truncated);
  std::string problems;
  for (const auto& p : log.report.problems) problems += p + "\n";
  EXPECT_NE(problems.find("damaged.bag: byte "), std::string::npos) << problems;
  EXPECT_NE(problems.find("does not parse as a sensor_msgs/LaserScan (10 bytes)"), std::string::npos) << problems;
  EXPECT_NE(problems.find("compression 'zstd' is not supported"), std::string::npos) << problems;
  EXPECT_NE(problems.find("bytes skipped to the next record"), std::string::npos) << problems;

  // Cut off inside the second chunk (a recording that was killed): the first chunk's
  // scans, the whole messages of the cut chunk (found again as records), and `truncated`.
  const std::string whole = Bag({c1, Chunk(second, "none")});
  const LaserLog cut = ReadLaserLog(Write(whole.substr(0, whole.size() - 30), "cut.bag"));
  EXPECT_EQ(cut.scans.size(), 5u);
  EXPECT_TRUE(cut.report.truncated);
  ASSERT_FALSE(cut.report.problems.empty());
  EXPECT_NE(cut.report.problems.back().find("ends inside a record"), std::string::npos) << cut.report.problems.back();
  EXPECT_NE(cut.report.Summary().find("TRUNCATED"), std::string::npos);

  // Reading stops at the index (index_pos): records past it are not scans again.
  const std::string head = Bag({c1}, 0);
  std::string indexed = Bag({c1}, head.size());
  indexed += Chunk(third, "none");  // stands for the index section: past index_pos
  EXPECT_EQ(ReadLaserLog(Write(indexed, "indexed.bag")).scans.size(), 3u);
}

// A LaserScan with no ranges is skipped and counted like any message that does not parse
// (the ros_bag fuzzer's first finding: the reader copied its zero floats to a null
// pointer, undefined behaviour that UBSan reports).
TEST(RosBagReaderTest, AScanWithoutRangesIsSkippedAndCounted) {
  Scan good, empty;
  good.ranges = {1, 2, 3};
  std::string records = Connection(0, "/scan", "sensor_msgs/LaserScan");
  records += Message(0, 1, LaserScanBytes(good));
  records += Message(0, 2, LaserScanBytes(empty));
  records += Message(0, 3, LaserScanBytes(good));
  const LaserLog log = ReadLaserLog(Write(Bag({Chunk(records, "none")}), "no_ranges.bag"));
  ASSERT_EQ(log.scans.size(), 2u);
  EXPECT_EQ(log.scans[1].ranges.size(), 3u);
  EXPECT_EQ(log.report.skipped, 1);
}

// Every input the fuzzer found (fuzz/regressions/ros_bag/) is read or rejected cleanly
// (under the sanitizers, a report fails the test).
TEST(RosBagReaderTest, ReplaysTheFuzzersFindings) {
  EXPECT_GE(testing::ReplayFuzzFindings("ros_bag", [](const auto& p) { ReadRosBagLaserScans(p); }), 1);
}

TEST(RosBagReaderTest, OtherVersionsAndOtherFilesAreClearErrors) {
  const auto old = Write("#ROSBAG V1.2\nsomething", "old.bag");
  try {
    ReadLaserLog(old);
    FAIL();
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("old.bag: ROS bag version 1.2 is not supported"), std::string::npos) << e.what();
  }
  EXPECT_THROW(ReadRosBagLaserScans(Write("", "empty.bag")), std::runtime_error);
  EXPECT_THROW(ReadRosBagLaserScans(Write("FLASER 3 1 2 3\n", "text.bag")), std::runtime_error);
  EXPECT_FALSE(IsRosBag(Write("FLASER 3 1 2 3\n", "text.log")));
  // No LaserScan at all.
  const auto none = Write(Bag({Chunk(Connection(0, "/odom", "nav_msgs/Odometry") + Message(0, 1, "x"), "none")}), "odom.bag");
  try {
    ReadLaserLog(none);
    FAIL();
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("odom.bag: no sensor_msgs/LaserScan topic"), std::string::npos) << e.what();
  }
}

// The shared leg_tracker recordings: the bag and its CARMEN export hold the same scans.
TEST(RosBagReaderTest, SharedBagMatchesItsCarmenExport) {
  LOOKOUT_REQUIRE_DATA("laser/leg_tracker_bags/training/positive_not_extracted__positive_1.bag");
  const auto root = testing::DataRoot() / "laser" / "leg_tracker_bags";
  const LaserLog bag = ReadLaserLog(root / "training" / "positive_not_extracted__positive_1.bag");
  const LaserLog carmen = ReadLaserLog(root / "carmen_export" / "positive_1.robotlaser1.log.gz");
  ASSERT_EQ(bag.scans.size(), carmen.scans.size());
  ASSERT_EQ(bag.scans.size(), 400u);
  int64_t hits = 0;
  for (size_t k = 0; k < bag.scans.size(); ++k) {
    const auto& a = bag.scans[k];
    const auto& b = carmen.scans[k];
    ASSERT_EQ(a.ranges.size(), b.ranges.size()) << "scan " << k;
    EXPECT_NEAR(a.start_angle, b.start_angle, 1e-6);
    EXPECT_NEAR(a.angle_increment, b.angle_increment, 1e-6);
    for (size_t i = 0; i < a.ranges.size(); ++i) {
      ASSERT_EQ(a.Kind(i), b.Kind(i)) << "scan " << k << " beam " << i << ": " << a.ranges[i] << " vs " << b.ranges[i];
      if (a.Kind(i) != BeamKind::kHit) continue;
      ASSERT_NEAR(a.ranges[i], b.ranges[i], 1e-3) << "scan " << k << " beam " << i;
      ++hits;
    }
  }
  EXPECT_GT(hits, 100000);
}

}  // namespace lookout::datasets
