// The participant id choice (idl/wire/participant_id.hpp): ids whose shared-memory ports have
// ever had a listener, alive or dead, are passed over; so are the process's own.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <string>

#include "idl/wire/participant_id.hpp"

namespace bcnav::wire {
namespace {

class ParticipantId : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = std::filesystem::temp_directory_path() /
           ("bcnav_participant_id_" + std::to_string(::getpid()) + "_" +
            ::testing::UnitTest::GetInstance()->current_test_info()->name());
    std::filesystem::remove_all(dir_);
    std::filesystem::create_directories(dir_);
  }
  void TearDown() override { std::filesystem::remove_all(dir_); }
  void touch(const std::string& name) { std::ofstream(dir_ / name) << ""; }

  std::filesystem::path dir_;
  UnicastPortRule rule_;
};

TEST_F(ParticipantId, PortsFollowTheRtpsRule) {
  EXPECT_EQ(rule_.metatraffic_port(0, 0), 7410);
  EXPECT_EQ(rule_.user_port(0, 0), 7411);
  EXPECT_EQ(rule_.metatraffic_port(103, 3), 7400 + 250 * 103 + 10 + 6);
  EXPECT_EQ(rule_.user_port(103, 3), 7400 + 250 * 103 + 11 + 6);
}

TEST_F(ParticipantId, AnEmptyFolderGivesTheFirstId) {
  EXPECT_EQ(unused_participant_id(7, rule_, dir_, {}), 0);
}

TEST_F(ParticipantId, AnIdWhosePortsHadAListenerIsPassedOver) {
  const int d = 42;
  // Id 0: its metatraffic port has an exclusive listener lock (a live or dead process's).
  touch("fastrtps_port" + std::to_string(rule_.metatraffic_port(d, 0)) + "_el");
  // Id 1: only its user port does.
  touch("fastrtps_port" + std::to_string(rule_.user_port(d, 1)) + "_el");
  // Id 2: a shared lock.
  touch("fastrtps_port" + std::to_string(rule_.metatraffic_port(d, 2)) + "_sl");
  // Id 3: port segments a writer created before any listener existed: no lock, still free.
  touch("fastrtps_port" + std::to_string(rule_.metatraffic_port(d, 3)));
  touch("fastrtps_port" + std::to_string(rule_.user_port(d, 3)));
  EXPECT_EQ(unused_participant_id(d, rule_, dir_, {}), 3);
  // Another domain's files do not matter.
  EXPECT_EQ(unused_participant_id(d + 1, rule_, dir_, {}), 0);
}

TEST_F(ParticipantId, TheProcessOwnIdsArePassedOver) {
  EXPECT_EQ(unused_participant_id(5, rule_, dir_, {0, 1, 3}), 2);
}

TEST_F(ParticipantId, NoneWhenEveryIdWasUsed) {
  const int d = 9;
  for (int id = 0; id < kMaxParticipantIds; ++id) {
    touch("fastrtps_port" + std::to_string(rule_.metatraffic_port(d, id)) + "_el");
  }
  EXPECT_FALSE(unused_participant_id(d, rule_, dir_, {}).has_value());
}

TEST_F(ParticipantId, NoIdWhosePortsPassSixteenBits) {
  // Domain 232's id 63 would need port 65537.
  std::set<int> low;
  for (int id = 0; id < 50; ++id) low.insert(id);
  const auto id = unused_participant_id(232, rule_, dir_, low);
  ASSERT_TRUE(id.has_value());
  EXPECT_LE(rule_.user_port(232, *id), 65535);
  EXPECT_EQ(*id, 50);
  for (int i = 0; i <= 62; ++i) low.insert(i);
  EXPECT_FALSE(unused_participant_id(232, rule_, dir_, low).has_value());
}

}  // namespace
}  // namespace bcnav::wire
