// bcnav-topic as a process against bcnav-sim (real time, 30 Hz camera) on a claimed domain, plus
// topics the test publishes itself: a type built at run time and a deliberate QoS mismatch.
#include <fastrtps/types/DynamicDataFactory.h>
#include <fastrtps/types/DynamicPubSubType.h>
#include <fastrtps/types/DynamicTypeBuilderFactory.h>
#include <fastrtps/types/DynamicTypeBuilderPtr.h>
#include <gtest/gtest.h>

#include <fastdds/dds/domain/DomainParticipant.hpp>
#include <fastdds/dds/domain/qos/DomainParticipantQos.hpp>
#include <fastdds/dds/publisher/DataWriter.hpp>
#include <fastdds/dds/publisher/Publisher.hpp>
#include <fastdds/dds/subscriber/DataReader.hpp>
#include <fastdds/dds/subscriber/Subscriber.hpp>
#include <regex>
#include <thread>
#include <vector>

#include "idl/wire/participant.hpp"
#include "tests/support/programs.hpp"

namespace {

using namespace std::chrono_literals;
using bcnav::test::start_program;
using bcnav::tools::Child;
namespace dds = eprosima::fastdds::dds;
namespace xt = eprosima::fastrtps::types;

struct Run {
  int code;
  std::string out;      // stdout and stderr, without the warning below
  bool warned = false;  // the start-up line "DDS security off: anyone on domain N ..."
};

// Runs bcnav-topic to completion (killed after `limit`), output captured. Without --secure
// every DDS program warns once on stderr that the domain is open; the tool's own output is
// what follows, so the line is taken out here (and its presence kept).
Run topic(const std::vector<std::string>& args, std::chrono::milliseconds limit = 30s) {
  static int n = 0;
  const std::string log = bcnav::test::temp_path("topic_" + std::to_string(++n) + ".log");
  Child p = start_program("bcnav-topic", args, log);
  auto code = p.wait(limit);
  if (!code) p.signal(SIGKILL);
  Run r{code.value_or(-999), bcnav::test::read_file(log)};
  const std::string warning = "bcnav-topic: DDS security off: anyone on domain ";
  if (const auto at = r.out.find(warning); at != std::string::npos) {
    const auto end = r.out.find('\n', at);
    r.out.erase(at, end == std::string::npos ? std::string::npos : end - at + 1);
    r.warned = true;
  }
  return r;
}

double number_after(const std::string& text, const std::string& label) {
  std::smatch m;
  // The last report line: the window is full and the start-up burst is out of it.
  std::string::const_iterator from = text.begin();
  double value = -1;
  const std::regex re(label + " ([0-9.]+)");
  while (std::regex_search(from, text.end(), m, re)) {
    value = std::stod(m[1].str());
    from = m[0].second;
  }
  return value;
}

// Every "min X ms" period of the report lines, signed: a period that is zero or negative means
// arrivals were timed on a clock that is not monotonic, or recorded out of order.
std::vector<double> minimum_periods_ms(const std::string& text) {
  std::vector<double> out;
  const std::regex re("period mean [-0-9.]+ ms min (-?[0-9.]+) ms");
  for (auto it = std::sregex_iterator(text.begin(), text.end(), re); it != std::sregex_iterator();
       ++it) {
    out.push_back(std::stod((*it)[1].str()));
  }
  return out;
}

void expect_positive_periods(const std::string& out) {
  const std::vector<double> mins = minimum_periods_ms(out);
  EXPECT_FALSE(mins.empty()) << out;
  for (const double m : mins) EXPECT_GT(m, 0.0) << out;
}

class TopicTool : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    domain_ = bcnav::test::test_domain(31);
    sim_ = new Child(
        start_program("bcnav-sim",
                      {"--clock", "realtime", "--domain", std::to_string(domain_), "--rate", "30",
                       "--camera-rate", "30", "--laser-rays", "36", "--quiet"},
                      bcnav::test::temp_path("sim.log")));
    // The controller's topics too: bcnav/status is the one non-plain type (strings).
    controller_ =
        new Child(start_program("bcnav-controller",
                                {"--clock", "realtime", "--domain", std::to_string(domain_),
                                 "--mode", "train-laser", "--print-every", "0"},
                                bcnav::test::temp_path("controller.log")));
    std::this_thread::sleep_for(2s);
  }
  static void TearDownTestSuite() {
    controller_->signal(SIGINT);
    controller_->wait(10s);
    delete controller_;
    sim_->signal(SIGINT);
    sim_->wait(5s);
    delete sim_;
  }
  static std::string d() { return std::to_string(domain_); }
  static int domain_;
  static Child* sim_;
  static Child* controller_;
};
int TopicTool::domain_ = 0;
Child* TopicTool::sim_ = nullptr;
Child* TopicTool::controller_ = nullptr;

// The controller's status over TypeLookup. With a sequence of structs in ControllerStatus this
// crashed Fast DDS 2.9 inside the tool, while resolving the type (docs/tools.md).
TEST_F(TopicTool, TheControllersStatusResolvesAndDecodes) {
  auto r = topic({"info", "bcnav/status", "--domain", d(), "--timeout", "5"});
  ASSERT_EQ(r.code, 0) << r.out;
  EXPECT_NE(r.out.find("type source: typelookup"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("double stage_mean_us[8];"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("participant 'bcnav-controller'"), std::string::npos) << r.out;
  r = topic({"echo", "bcnav/status", "--once", "--field", "stage_names", "--domain", d(),
             "--timeout", "5"});
  ASSERT_EQ(r.code, 0) << r.out;
  EXPECT_NE(r.out.find("read,labels,"), std::string::npos) << r.out;
  r = topic({"echo", "bcnav/drive", "--once", "--field", "linear_mps", "--domain", d(), "--timeout",
             "5"});
  EXPECT_EQ(r.code, 0) << r.out;
}

TEST_F(TopicTool, ListShowsTheSimTopicsWithTypesAndPublishers) {
  const auto r = topic({"list", "--domain", d(), "--timeout", "5"});
  ASSERT_EQ(r.code, 0) << r.out;
  for (const char* line : {"bcnav/scan  [bcnav::msg::LaserScan]  publishers: 1",
                           "bcnav/camera  [bcnav::msg::CameraFrame]  publishers: 1",
                           "bcnav/pose  [bcnav::msg::Pose2D]  publishers: 1",
                           "bcnav/clock  [bcnav::msg::SimTick]  publishers: 1"}) {
    EXPECT_NE(r.out.find(line), std::string::npos) << line << "\n" << r.out;
  }
  EXPECT_NE(r.out.find("RELIABLE TRANSIENT_LOCAL"), std::string::npos) << r.out;  // the clock
}

TEST_F(TopicTool, EchoOnceFieldAndCsv) {
  auto r = topic({"echo", "bcnav/scan", "--once", "--domain", d(), "--timeout", "5"});
  ASSERT_EQ(r.code, 0) << r.out;
  EXPECT_TRUE(r.warned) << "no --secure: the open domain is said at start-up";
  EXPECT_NE(r.out.find("count: 36\n"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("(1440 items)]"), std::string::npos) << r.out;

  r = topic({"echo", "bcnav/scan", "--field", "header.seq", "--count", "3", "--domain", d()});
  ASSERT_EQ(r.code, 0) << r.out;
  std::istringstream lines(r.out);
  std::vector<long long> seqs;
  for (std::string l; std::getline(lines, l);) seqs.push_back(std::stoll(l));
  ASSERT_EQ(seqs.size(), 3u) << r.out;
  EXPECT_EQ(seqs[1], seqs[0] + 1);
  EXPECT_EQ(seqs[2], seqs[1] + 1);

  r = topic({"echo", "bcnav/pose", "--csv", "--count", "2", "--domain", d()});
  ASSERT_EQ(r.code, 0) << r.out;
  EXPECT_EQ(r.out.rfind("header.stamp_ns,header.seq,x_m,y_m,yaw_rad,forward_mps,yaw_rate_rps\n", 0),
            0u)
      << r.out;
  EXPECT_EQ(std::count(r.out.begin(), r.out.end(), '\n'), 3) << r.out;

  r = topic({"echo", "bcnav/scan", "--field", "header.nope", "--once", "--domain", d()});
  EXPECT_EQ(r.code, 1) << r.out;
  EXPECT_NE(r.out.find("no member 'nope'"), std::string::npos) << r.out;
}

TEST_F(TopicTool, HzOfThe30HzCameraAndScan) {
  auto r = topic({"hz", "bcnav/camera", "--window", "60", "--duration", "5", "--domain", d()});
  ASSERT_EQ(r.code, 0) << r.out;
  const double camera = number_after(r.out, "rate");
  EXPECT_NEAR(camera, 30.0, 1.5) << r.out;
  EXPECT_NE(r.out.find("lost 0"), std::string::npos) << r.out;
  expect_positive_periods(r.out);
  r = topic({"hz", "bcnav/scan", "--window", "60", "--duration", "4", "--domain", d()});
  ASSERT_EQ(r.code, 0) << r.out;
  EXPECT_NEAR(number_after(r.out, "rate"), 30.0, 1.5) << r.out;
  expect_positive_periods(r.out);
}

TEST_F(TopicTool, BwOfTheCameraIsAFramePerSample) {
  const auto r = topic({"bw", "bcnav/camera", "--duration", "4", "--domain", d()});
  ASSERT_EQ(r.code, 0) << r.out;
  const double per_sample = number_after(r.out, "per sample mean");
  EXPECT_GT(per_sample, 196608.0) << r.out;          // the pixels alone
  EXPECT_LT(per_sample, 196608.0 + 256.0) << r.out;  // plus header fields and encapsulation
  // Bytes per second: 30 frames a second, within 5 %.
  EXPECT_NEAR(number_after(r.out, "bcnav/camera:"), 30.0 * per_sample, 0.05 * 30.0 * per_sample)
      << r.out;
}

TEST_F(TopicTool, InfoShowsIdlAndTheTypeSource) {
  const auto r = topic({"info", "bcnav/scan", "--domain", d(), "--timeout", "5"});
  ASSERT_EQ(r.code, 0) << r.out;
  // Measured on Fast DDS 2.9.1: register_remote_type answers (TypeLookup) — see the report.
  EXPECT_NE(r.out.find("type source: typelookup"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("struct LaserScan {"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("float ranges_m[1440];"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("participant 'bcnav-sim'"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("qos mismatches: 0"), std::string::npos) << r.out;
}

TEST(TopicToolEmpty, NothingOnTheDomainExitsOneInTime) {
  const std::string dom = std::to_string(bcnav::test::test_domain(77));
  for (auto args :
       {std::vector<std::string>{"list", "--domain", dom, "--timeout", "1"},
        std::vector<std::string>{"echo", "bcnav/scan", "--domain", dom, "--timeout", "1"}}) {
    const auto start = std::chrono::steady_clock::now();
    const auto r = topic(args, 10s);
    EXPECT_LT(std::chrono::steady_clock::now() - start, 3s) << args[0];
    EXPECT_EQ(r.code, 1) << r.out;
    EXPECT_NE(r.out.find("bcnav-topic:"), std::string::npos) << r.out;
    EXPECT_NE(r.out.find("domain " + dom), std::string::npos) << r.out;
  }
}

// The test process's own participant, with TypeLookup server on like every bcnav process.
class OwnParticipant {
 public:
  explicit OwnParticipant(int domain) {
    dds::DomainParticipantQos qos = bcnav::wire::base_participant_qos("topic-tool-test");
    qos.wire_protocol().builtin.typelookup_config.use_server = true;
    p = bcnav::wire::create_domain_participant(domain, qos);
    pub = p->create_publisher(dds::PUBLISHER_QOS_DEFAULT);
    sub = p->create_subscriber(dds::SUBSCRIBER_QOS_DEFAULT);
  }
  ~OwnParticipant() { bcnav::wire::delete_domain_participant(p); }
  dds::DomainParticipant* p;
  dds::Publisher* pub;
  dds::Subscriber* sub;
};

xt::DynamicType_ptr runtime_type() {
  auto* f = xt::DynamicTypeBuilderFactory::get_instance();
  xt::DynamicTypeBuilder_ptr b = f->create_struct_builder();
  b->set_name("test::Weather");
  b->add_member(0, "station", f->create_string_type(32));
  b->add_member(1, "temperature_c", f->create_float64_type());
  b->add_member(2, "samples", f->create_uint32_type());
  return b->build();
}

TEST(TopicToolOwn, RunTimeTypeIsListedAndEchoed) {
  const int domain = bcnav::test::test_domain(55);
  OwnParticipant own(domain);
  auto type = runtime_type();
  dds::TypeSupport ts(new xt::DynamicPubSubType(type));
  ts->auto_fill_type_information(true);
  ts->auto_fill_type_object(true);
  ASSERT_EQ(ts.register_type(own.p), eprosima::fastrtps::types::ReturnCode_t::RETCODE_OK);
  auto* t = own.p->create_topic("test/weather", "test::Weather", dds::TOPIC_QOS_DEFAULT);
  dds::DataWriterQos wq = dds::DATAWRITER_QOS_DEFAULT;
  wq.reliability().kind = dds::RELIABLE_RELIABILITY_QOS;
  auto* w = own.pub->create_datawriter(t, wq);
  ASSERT_NE(w, nullptr);
  std::atomic<bool> stop{false};
  std::thread writer([&] {
    xt::DynamicData* data = xt::DynamicDataFactory::get_instance()->create_data(type);
    for (std::uint32_t i = 0; !stop; ++i) {
      data->set_string_value("north", 0);
      data->set_float64_value(21.5, 1);
      data->set_uint32_value(i, 2);
      w->write(data);
      std::this_thread::sleep_for(50ms);
    }
    xt::DynamicDataFactory::get_instance()->delete_data(data);
  });
  const auto list = topic({"list", "--domain", std::to_string(domain), "--timeout", "5"});
  auto echo = topic(
      {"echo", "test/weather", "--once", "--domain", std::to_string(domain), "--timeout", "5"});
  auto info = topic({"info", "test/weather", "--domain", std::to_string(domain), "--timeout", "5"});
  stop = true;
  writer.join();
  EXPECT_NE(list.out.find("test/weather  [test::Weather]  publishers: 1"), std::string::npos)
      << list.out;
  EXPECT_EQ(echo.code, 0) << echo.out;
  EXPECT_NE(echo.out.find("station: \"north\""), std::string::npos) << echo.out;
  EXPECT_NE(echo.out.find("temperature_c: 21.5"), std::string::npos) << echo.out;
  // Not a bcnav type: the definition can only have come over the wire.
  EXPECT_EQ(info.out.find("type source: generated"), std::string::npos) << info.out;
  EXPECT_NE(info.out.find("string<32> station;"), std::string::npos) << info.out;
}

TEST(TopicToolOwn, InfoNamesAQosMismatch) {
  const int domain = bcnav::test::test_domain(66);
  OwnParticipant own(domain);
  auto type = runtime_type();
  dds::TypeSupport ts(new xt::DynamicPubSubType(type));
  ASSERT_EQ(ts.register_type(own.p), eprosima::fastrtps::types::ReturnCode_t::RETCODE_OK);
  auto* t = own.p->create_topic("test/mismatch", "test::Weather", dds::TOPIC_QOS_DEFAULT);
  dds::DataWriterQos wq = dds::DATAWRITER_QOS_DEFAULT;
  wq.reliability().kind = dds::BEST_EFFORT_RELIABILITY_QOS;
  dds::DataReaderQos rq = dds::DATAREADER_QOS_DEFAULT;
  rq.reliability().kind = dds::RELIABLE_RELIABILITY_QOS;
  ASSERT_NE(own.pub->create_datawriter(t, wq), nullptr);
  ASSERT_NE(own.sub->create_datareader(t, rq), nullptr);
  const auto r =
      topic({"info", "test/mismatch", "--domain", std::to_string(domain), "--timeout", "5"});
  ASSERT_EQ(r.code, 0) << r.out;
  EXPECT_NE(r.out.find("qos mismatches: 1"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("reliability: writer offers BEST_EFFORT, reader requests RELIABLE"),
            std::string::npos)
      << r.out;
  EXPECT_NE(r.out.find("participant 'topic-tool-test'"), std::string::npos) << r.out;
}

}  // namespace
