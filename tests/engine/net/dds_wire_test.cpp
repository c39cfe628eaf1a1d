// What goes on the wire is ROS 2's CDR: a known message is written through a
// real Cyclone writer, its bytes taken as the reader got them (dds_takecdr),
// and compared with the layout written out here by hand from the CDR rules
// (XCDR1, little-endian: each primitive aligned to its size from the start
// of the payload, a string as its length with the NUL, its bytes and the
// NUL, a sequence as its count and its elements). So compatibility with
// ROS 2's serialisation is checked, not assumed; and the type names are the
// ones rmw_cyclonedds_cpp matches.
#include <dds/dds.h>
#include <dds/ddsi/ddsi_serdata.h>

#include <gtest/gtest.h>

#include <cstring>
#include <string>
#include <unistd.h>
#include <vector>

#include "falconry_messages.h"
#include "ros_messages.h"

namespace {

using Bytes = std::vector<std::uint8_t>;

// the CDR a hand would write: little-endian, aligned from the payload's start
struct Cdr {
  Bytes b{0x00, 0x01, 0x00, 0x00};  // the encapsulation: CDR_LE (XCDR1), no options
  void align(std::size_t n) {
    while ((b.size() - 4) % n) b.push_back(0);
  }
  template <class T>
  void put(T v) {
    align(sizeof(T));
    std::uint8_t raw[sizeof(T)];
    std::memcpy(raw, &v, sizeof(T));
    b.insert(b.end(), raw, raw + sizeof(T));
  }
  void str(const std::string& s) {
    put<std::uint32_t>(static_cast<std::uint32_t>(s.size() + 1));
    b.insert(b.end(), s.begin(), s.end());
    b.push_back(0);
  }
};

// one participant on the loopback interface, multicast off, in a domain of its own
class Wire : public ::testing::Test {
 protected:
  void SetUp() override {
    domain_ = static_cast<dds_domainid_t>(100 + getpid() % 100);
    const char* xml =
        "<CycloneDDS xmlns=\"https://cdds.io/config\"><Domain id=\"any\"><General><Interfaces>"
        "<NetworkInterface name=\"lo\"/></Interfaces><AllowMulticast>false</AllowMulticast></General>"
        "<Discovery><ParticipantIndex>none</ParticipantIndex><Peers/></Discovery></Domain></CycloneDDS>";
    domain_handle_ = dds_create_domain(domain_, xml);
    participant_ = dds_create_participant(domain_, nullptr, nullptr);
    ASSERT_GT(participant_, 0) << dds_strretcode(participant_);
  }
  void TearDown() override {
    if (participant_ > 0) dds_delete(participant_);
    if (domain_handle_ > 0) dds_delete(domain_handle_);
  }
  // the bytes of `sample` as a reader of `desc` on `topic` receives them
  Bytes wire(const dds_topic_descriptor_t* desc, const char* topic, const void* sample, std::string& type_name) {
    const dds_entity_t t = dds_create_topic(participant_, desc, topic, nullptr, nullptr);
    dds_qos_t* q = dds_create_qos();
    dds_qset_reliability(q, DDS_RELIABILITY_RELIABLE, DDS_SECS(1));
    const dds_entity_t r = dds_create_reader(participant_, t, q, nullptr);
    const dds_entity_t w = dds_create_writer(participant_, t, q, nullptr);
    dds_delete_qos(q);
    EXPECT_EQ(dds_write(w, sample), DDS_RETCODE_OK);
    char name[256] = {};
    dds_get_type_name(t, name, sizeof name);
    type_name = name;
    struct ddsi_serdata* got[1] = {nullptr};
    dds_sample_info_t info[1];
    Bytes bytes;
    for (int i = 0; i < 200 && bytes.empty(); ++i) {
      if (dds_takecdr(r, got, 1, info, 0) == 1) {
        bytes.resize(ddsi_serdata_size(got[0]));
        ddsi_serdata_to_ser(got[0], 0, bytes.size(), bytes.data());
        ddsi_serdata_unref(got[0]);
      } else {
        dds_sleepfor(DDS_MSECS(5));
      }
    }
    return bytes;
  }

  dds_domainid_t domain_ = 0;
  dds_entity_t domain_handle_ = 0;
  dds_entity_t participant_ = 0;
};

TEST_F(Wire, AWrenchStampedIsRos2sCdr) {
  geometry_msgs_msg_dds__WrenchStamped_ m{};
  m.header.stamp = {1700000000, 250000000};
  m.header.frame_id = const_cast<char*>("falconry_master");
  m.wrench.force = {1.5, -2.0, 0.25};
  m.wrench.torque = {0.01, 0.0, -0.125};
  std::string type;
  const Bytes got = wire(&geometry_msgs_msg_dds__WrenchStamped__desc, "rt/wire_test/wrench", &m, type);
  EXPECT_EQ(type, "geometry_msgs::msg::dds_::WrenchStamped_");
  Cdr c;
  c.put<std::int32_t>(1700000000);
  c.put<std::uint32_t>(250000000);
  c.str("falconry_master");  // 4 + 16 bytes: the doubles start after 4 bytes of padding, at 32
  for (double v : {1.5, -2.0, 0.25, 0.01, 0.0, -0.125}) c.put<double>(v);
  EXPECT_EQ(c.b.size(), 4u + 32u + 48u);
  // the serialised size may be padded to 4 (the encapsulation's option bits then say how much)
  ASSERT_GE(got.size(), c.b.size());
  EXPECT_EQ(Bytes(got.begin(), got.begin() + static_cast<std::ptrdiff_t>(c.b.size())), c.b);
}

TEST_F(Wire, APoseStampedAndATwistStampedAreRos2sCdr) {
  geometry_msgs_msg_dds__PoseStamped_ p{};
  p.header.stamp = {3, 4};
  p.header.frame_id = const_cast<char*>("ab");
  p.pose.position = {0.1, 0.2, 0.3};
  p.pose.orientation = {0.0, 0.0, 0.6, 0.8};
  std::string type;
  Bytes got = wire(&geometry_msgs_msg_dds__PoseStamped__desc, "rt/wire_test/pose", &p, type);
  EXPECT_EQ(type, "geometry_msgs::msg::dds_::PoseStamped_");
  Cdr c;
  c.put<std::int32_t>(3);
  c.put<std::uint32_t>(4);
  c.str("ab");  // ends at 15: one byte of padding before the first double
  for (double v : {0.1, 0.2, 0.3, 0.0, 0.0, 0.6, 0.8}) c.put<double>(v);
  EXPECT_EQ(c.b.size(), 4u + 16u + 56u);
  ASSERT_GE(got.size(), c.b.size());
  EXPECT_EQ(Bytes(got.begin(), got.begin() + static_cast<std::ptrdiff_t>(c.b.size())), c.b);

  geometry_msgs_msg_dds__TwistStamped_ t{};
  t.header.stamp = {5, 6};
  t.header.frame_id = const_cast<char*>("");
  t.twist.linear = {1, 2, 3};
  t.twist.angular = {4, 5, 6};
  got = wire(&geometry_msgs_msg_dds__TwistStamped__desc, "rt/wire_test/twist", &t, type);
  EXPECT_EQ(type, "geometry_msgs::msg::dds_::TwistStamped_");
  Cdr d;
  d.put<std::int32_t>(5);
  d.put<std::uint32_t>(6);
  d.str("");  // the length 1 and the NUL: 13 bytes, then 3 of padding
  for (double v : {1, 2, 3, 4, 5, 6}) d.put<double>(v);
  ASSERT_GE(got.size(), d.b.size());
  EXPECT_EQ(Bytes(got.begin(), got.begin() + static_cast<std::ptrdiff_t>(d.b.size())), d.b);
}

TEST_F(Wire, AJointStateIsRos2sCdr) {
  const char* names[2] = {"joint1", "joint2"};
  double position[2] = {0.5, -1.25};
  sensor_msgs_msg_dds__JointState_ j{};
  j.header.stamp = {7, 8};
  j.header.frame_id = const_cast<char*>("falconry_slave");
  j.name = {2, 2, const_cast<char**>(names), false};
  j.position = {2, 2, position, false};
  std::string type;
  const Bytes got = wire(&sensor_msgs_msg_dds__JointState__desc, "rt/wire_test/joint_states", &j, type);
  EXPECT_EQ(type, "sensor_msgs::msg::dds_::JointState_");
  Cdr c;
  c.put<std::int32_t>(7);
  c.put<std::uint32_t>(8);
  c.str("falconry_slave");
  c.put<std::uint32_t>(2);  // name: a count, then each string
  c.str("joint1");
  c.str("joint2");
  c.put<std::uint32_t>(2);  // position: a count, then the doubles aligned to 8
  c.put<double>(0.5);
  c.put<double>(-1.25);
  c.put<std::uint32_t>(0);  // velocity and effort: empty
  c.put<std::uint32_t>(0);
  ASSERT_GE(got.size(), c.b.size());
  EXPECT_EQ(Bytes(got.begin(), got.begin() + static_cast<std::ptrdiff_t>(c.b.size())), c.b);
}

TEST_F(Wire, FalconrysChannelStateIsLaidOutAsItsDocumentSays) {
  falconry_msgs_msg_dds__ChannelState_ s{};
  s.header.stamp = {1, 2};
  s.header.frame_id = const_cast<char*>("m");
  s.session = 0x1122334455667788ull;
  s.peer_session = 7;
  s.seq = 42;
  s.sent_ns = 1000000;
  s.echo_seq = 41;
  s.echo_sent_ns = 999000;
  s.echo_held_ns = 300;
  s.channel = 1;
  s.buttons = 3;
  s.degrees_of_freedom = 5;
  s.faults = 32;
  s.pose = {{0.1, 0.2, 0.3}, {0.0, 0.0, 0.0, 1.0}};
  s.twist = {{1, 2, 3}, {4, 5, 6}};
  s.wrench = {{-1, -2, -3}, {-4, -5, -6}};
  s.energy_in_j = 0.5;
  s.energy_in_rotation_j = 0.25;
  for (int i = 0; i < 6; ++i) s.wave[i] = i;
  s.period_s = 0.001;
  std::string type;
  const Bytes got = wire(&falconry_msgs_msg_dds__ChannelState__desc, "rt/wire_test/channel", &s, type);
  EXPECT_EQ(type, "falconry_msgs::msg::dds_::ChannelState_");
  Cdr c;
  c.put<std::int32_t>(1);
  c.put<std::uint32_t>(2);
  c.str("m");
  c.put<std::uint64_t>(0x1122334455667788ull);
  c.put<std::uint64_t>(7);
  c.put<std::uint64_t>(42);
  c.put<std::int64_t>(1000000);
  c.put<std::uint64_t>(41);
  c.put<std::int64_t>(999000);
  c.put<std::int64_t>(300);
  c.put<std::uint8_t>(1);
  c.put<std::uint8_t>(3);
  c.put<std::int32_t>(5);
  c.put<std::uint32_t>(32);
  // the pose (a point and a quaternion), the twist, the wrench: 19 doubles from an 8-aligned offset
  for (double v : {0.1, 0.2, 0.3, 0.0, 0.0, 0.0, 1.0, 1.0, 2.0, 3.0, 4.0, 5.0, 6.0, -1.0, -2.0, -3.0, -4.0, -5.0, -6.0})
    c.put<double>(v);
  c.put<double>(0.5);
  c.put<double>(0.25);
  for (int i = 0; i < 6; ++i) c.put<double>(i);
  c.put<double>(0.001);
  ASSERT_GE(got.size(), c.b.size());
  EXPECT_EQ(Bytes(got.begin(), got.begin() + static_cast<std::ptrdiff_t>(c.b.size())), c.b);
}

}  // namespace
