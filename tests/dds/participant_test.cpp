// dds/src/participant.cpp: configuration sources and their error paths. Runs inside
// tests/dds/netns.sh (loopback only).

#include <gtest/gtest.h>

#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <string>

#include "holdfast/dds/participant.hpp"
#include "holdfast/model/input_error.hpp"

namespace hd = holdfast::dds;

namespace {

TEST(DdsParticipant, ShippedLoopbackConfigIsTheFileInTheTree) {
  std::ifstream file(HOLDFAST_SOURCE_DIR "/dds/config/cyclone-loopback.xml");
  ASSERT_TRUE(file.good());
  std::stringstream text;
  text << file.rdbuf();
  EXPECT_EQ(hd::loopback_config_xml(), text.str());
  EXPECT_NE(text.str().find("<NetworkInterface name=\"lo\"/>"), std::string::npos);
  EXPECT_NE(text.str().find("<AllowMulticast>false</AllowMulticast>"), std::string::npos);
}

TEST(DdsParticipant, LoopbackSwitchSelectsOnlyTheLoopbackInterface) {
  // Cyclone's own trace says which interfaces it selected; ask for it next to the loopback
  // configuration (a configuration is a comma-separated list of XML fragments).
  const std::string trace = testing::TempDir() + "holdfast_dds_participant_trace.log";
  std::remove(trace.c_str());
  hd::ParticipantSettings settings;
  settings.domain_id = 12;
  settings.config = hd::loopback_config_xml() +
                    ",<CycloneDDS><Domain id=\"any\"><Tracing><Category>config</Category>"
                    "<OutputFile>" + trace + "</OutputFile></Tracing></Domain></CycloneDDS>";
  {
    hd::Participant participant(settings);
    EXPECT_EQ(participant.config_source(), hd::ConfigSource::kExplicit);
    EXPECT_EQ(participant.domain_id(), 12u);
  }
  std::ifstream file(trace);
  ASSERT_TRUE(file.good()) << trace;
  std::stringstream text;
  text << file.rdbuf();
  const std::string log = text.str();
  const auto at = log.find("selected interfaces: ");
  ASSERT_NE(at, std::string::npos) << log.substr(0, 2000);
  const std::string line = log.substr(at, log.find('\n', at) - at);
  EXPECT_NE(line.find("lo"), std::string::npos) << line;
  EXPECT_EQ(line.find("eth"), std::string::npos) << line;
}

TEST(DdsParticipant, TwoParticipantsShareALoopbackDomain) {
  hd::ParticipantSettings settings;
  settings.domain_id = 13;
  settings.loopback_only = true;
  hd::Participant first(settings);
  hd::Participant second(settings);
  EXPECT_EQ(first.config_source(), hd::ConfigSource::kLoopback);
  EXPECT_EQ(second.config_source(), hd::ConfigSource::kLoopback);
  hd::Participant moved = std::move(first);
  EXPECT_EQ(moved.domain_id(), 13u);
}

TEST(DdsParticipant, RejectedConfigurationIsBadInputNamingTheSource) {
  hd::ParticipantSettings settings;
  settings.domain_id = 14;
  settings.config = "<CycloneDDS><Domain id=\"any\"><General><NoSuchSetting>1</NoSuchSetting>"
                    "</General></Domain></CycloneDDS>";
  try {
    hd::Participant participant(settings);
    FAIL() << "expected InputError";
  } catch (const holdfast::InputError& e) {
    EXPECT_EQ(e.file(), "ParticipantSettings.config");
    EXPECT_EQ(e.key(), "domain 14");
    EXPECT_NE(std::string(e.what()).find("rejected the configuration"), std::string::npos)
        << e.what();
  }
}

// The default configuration source is Cyclone's standard CYCLONEDDS_URI. (The variable is
// process-wide: these two cases set it and restore it.)
class DdsEnvironmentConfig : public testing::Test {
 protected:
  void SetUp() override {
    const char* old = std::getenv("CYCLONEDDS_URI");
    had_ = old != nullptr;
    if (had_) old_ = old;
  }
  void TearDown() override {
    if (had_) setenv("CYCLONEDDS_URI", old_.c_str(), 1);
    else unsetenv("CYCLONEDDS_URI");
  }

 private:
  bool had_ = false;
  std::string old_;
};

TEST_F(DdsEnvironmentConfig, DefaultComesFromCycloneddsUri) {
  setenv("CYCLONEDDS_URI", "file://" HOLDFAST_SOURCE_DIR "/dds/config/cyclone-loopback.xml", 1);
  hd::ParticipantSettings settings;
  settings.domain_id = 15;
  hd::Participant participant(settings);
  EXPECT_EQ(participant.config_source(), hd::ConfigSource::kEnvironment);
}

TEST_F(DdsEnvironmentConfig, BadCycloneddsUriIsBadInputNamingTheVariable) {
  setenv("CYCLONEDDS_URI", "file:///nonexistent/holdfast-no-such-config.xml", 1);
  hd::ParticipantSettings settings;
  settings.domain_id = 16;
  try {
    hd::Participant participant(settings);
    FAIL() << "expected InputError";
  } catch (const holdfast::InputError& e) {
    EXPECT_EQ(e.file(), "CYCLONEDDS_URI");
    EXPECT_NE(std::string(e.what()).find("holdfast-no-such-config.xml"), std::string::npos)
        << e.what();
  }
}

TEST(DdsParticipant, DomainIdOutOfRangeIsBadInput) {
  hd::ParticipantSettings settings;
  settings.domain_id = 231;
  settings.loopback_only = true;
  try {
    hd::Participant participant(settings);
    FAIL() << "expected InputError";
  } catch (const holdfast::InputError& e) {
    EXPECT_EQ(e.key(), "domain_id");
    EXPECT_NE(std::string(e.what()).find("231 is out of range, expected 0..230"), std::string::npos)
        << e.what();
  }
}

}  // namespace
