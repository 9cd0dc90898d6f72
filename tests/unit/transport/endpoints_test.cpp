// Typed writers and readers over real Cyclone DDS (loopback, own domain): every plain type
// arrives bit-identical, with ROS 2 topic names.
#include "legwheel/transport/endpoints.hpp"

#include <gtest/gtest.h>

#include <chrono>
#include <thread>

#include "dds_test_env.hpp"
#include "test_samples.hpp"

namespace legwheel::transport {
namespace {

// Waits until `writer` and `reader` see each other, up to 5 s.
template <class W, class R>
bool WaitMatched(const W& writer, const R& reader) {
  for (int i = 0; i < 500; ++i) {
    if (writer.MatchedReaders() > 0 && reader.MatchedWriters() > 0) return true;
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  return false;
}

class EndpointsTest : public ::testing::Test {
 protected:
  void SetUp() override {
    test::UseLoopbackDds();
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    options_.domain_id = test::UniqueDomainId(1 + static_cast<uint32_t>(info->line()) % 97);
    options_.ns = std::string("/unit_ep_") + info->name() + "/";
  }
  TransportOptions options_;
};

TEST_F(EndpointsTest, TopicNamesFollowRos2Mapping) {
  Participant p(options_);
  EXPECT_EQ(p.options().ns, "unit_ep_TopicNamesFollowRos2Mapping");
  EXPECT_EQ(p.TopicName(topic::kSensorSample),
            "rt/unit_ep_TopicNamesFollowRos2Mapping/sensor_sample");
  EXPECT_EQ(MakeTopicName("", "imu"), "rt/imu");
  EXPECT_EQ(MakeTopicName("a/b", "joint_states"), "rt/a/b/joint_states");
}

TEST_F(EndpointsTest, InvalidNamespaceIsRejectedWithItsName) {
  options_.ns = "bad ns";
  try {
    Participant p(options_);
    FAIL() << "expected TransportError";
  } catch (const TransportError& e) {
    EXPECT_NE(std::string(e.what()).find("'bad ns'"), std::string::npos) << e.what();
  }
  EXPECT_THROW(NormalizeNamespace("a//b"), TransportError);
  EXPECT_THROW(NormalizeNamespace("1robot"), TransportError);
  EXPECT_EQ(NormalizeNamespace("/robot_1/sub/"), "robot_1/sub");
}

TEST_F(EndpointsTest, SensorSamplesArriveBitIdenticalAndInOrder) {
  Participant pub(options_);
  Participant sub(options_);
  Writer<SensorSample> writer(pub, pub.TopicName(topic::kSensorSample), qos::kSensorSample);
  Reader<SensorSample> reader(sub, sub.TopicName(topic::kSensorSample), qos::kSensorSample);
  ASSERT_TRUE(WaitMatched(writer, reader));
  for (uint64_t k = 0; k < 50; ++k) {
    ASSERT_TRUE(writer.Write(test::MakeSample(k, 4)));
    ASSERT_TRUE(reader.Wait(2.0)) << "sample " << k << " did not arrive";
    SensorSample got;
    SampleMeta meta;
    ASSERT_TRUE(reader.Take(&got, &meta));
    test::ExpectEqual(test::MakeSample(k, 4), got);
    EXPECT_EQ(meta.robot_id, 4u);
    EXPECT_GT(meta.source_time_ns, 0);
  }
  SensorSample none;
  EXPECT_FALSE(reader.Take(&none));
}

TEST_F(EndpointsTest, GroundTruthAndEstimatesArriveBitIdentical) {
  Participant pub(options_);
  Participant sub(options_);
  Writer<GroundTruth> tw(pub, pub.TopicName(topic::kGroundTruth), qos::kGroundTruth);
  Reader<GroundTruth> tr(sub, sub.TopicName(topic::kGroundTruth), qos::kGroundTruth);
  Writer<ContactEstimate> ew(pub, pub.TopicName(topic::kContactEstimate),
                             qos::kContactEstimateWriter);
  Reader<ContactEstimate> er(sub, sub.TopicName(topic::kContactEstimate),
                             qos::kContactEstimateReader);
  ASSERT_TRUE(WaitMatched(tw, tr));
  ASSERT_TRUE(WaitMatched(ew, er));
  ASSERT_TRUE(tw.Write(test::MakeTruth(3), 9));
  ASSERT_TRUE(ew.Write(test::MakeEstimate(3, 9)));
  ASSERT_TRUE(tr.Wait(2.0));
  ASSERT_TRUE(er.Wait(2.0));
  GroundTruth truth;
  SampleMeta meta;
  ASSERT_TRUE(tr.Take(&truth, &meta));
  test::ExpectEqual(test::MakeTruth(3), truth);
  EXPECT_EQ(meta.robot_id, 9u);
  ContactEstimate est;
  ASSERT_TRUE(er.Take(&est));
  test::ExpectEqual(test::MakeEstimate(3, 9), est);
}

TEST_F(EndpointsTest, DifferentNamespacesDoNotSeeEachOther) {
  TransportOptions other = options_;
  other.ns = options_.ns + "other";
  Participant a(options_);
  Participant b(other);
  Writer<SensorSample> writer(a, a.TopicName(topic::kSensorSample), qos::kSensorSample);
  Reader<SensorSample> reader(b, b.TopicName(topic::kSensorSample), qos::kSensorSample);
  std::this_thread::sleep_for(std::chrono::milliseconds(300));
  EXPECT_EQ(writer.MatchedReaders(), 0);
  writer.Write(test::MakeSample(1));
  EXPECT_FALSE(reader.Wait(0.2));
}

}  // namespace
}  // namespace legwheel::transport
