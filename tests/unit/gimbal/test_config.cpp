// GimbalConfig::validate() names every bad field; make_driver() picks the backend from it.
#include <gtest/gtest.h>

#include <chrono>
#include <functional>
#include <string>
#include <vector>

#include <skytrack/gimbal/config.hpp>
#include <skytrack/gimbal/control_law.hpp>
#include <skytrack/gimbal/factory.hpp>

namespace skytrack::gimbal {
namespace {

struct Case {
  std::string field;
  Backend backend;
  std::function<void(GimbalConfig&)> spoil;
};

class GimbalConfigField : public ::testing::TestWithParam<Case> {};

TEST(GimbalConfig, DefaultsAreValidForEveryBackend) {
  for (const Backend b : {Backend::sim, Backend::faulhaber_serial, Backend::canopen}) {
    GimbalConfig c;
    c.backend = b;
    EXPECT_TRUE(c.validate().empty()) << to_string(b) << ": " << skytrack::to_string(c.validate());
  }
}

TEST_P(GimbalConfigField, IsNamed) {
  GimbalConfig c;
  c.backend = GetParam().backend;
  GetParam().spoil(c);
  const auto r = c.validate();
  ASSERT_FALSE(r.empty());
  EXPECT_EQ(r.front().field, GetParam().field) << skytrack::to_string(r);
  EXPECT_FALSE(r.front().message.empty());
}

const std::vector<Case> kCases{
    {"encoder_rad_per_count", Backend::sim, [](GimbalConfig& c) { c.encoder_rad_per_count = 0.0; }},
    {"pan.min_rad", Backend::sim, [](GimbalConfig& c) { c.pan.min_rad = c.pan.max_rad; }},
    {"tilt.max_rad", Backend::sim, [](GimbalConfig& c) { c.tilt.max_rad = 9.0; }},
    {"pan.max_rate_rads", Backend::sim, [](GimbalConfig& c) { c.pan.max_rate_rads = -1.0; }},
    {"tilt.max_accel_rads2", Backend::sim, [](GimbalConfig& c) { c.tilt.max_accel_rads2 = 0.0; }},
    {"sim.command_delay_s", Backend::sim, [](GimbalConfig& c) { c.sim.command_delay_s = -0.1; }},
    {"sim.measurement_delay_s", Backend::sim, [](GimbalConfig& c) { c.sim.measurement_delay_s = 3.0; }},
    {"sim.initial_pan_rad", Backend::sim, [](GimbalConfig& c) { c.sim.initial_pan_rad = 4.0; }},
    {"sim.initial_tilt_rad", Backend::sim, [](GimbalConfig& c) { c.sim.initial_tilt_rad = -2.0; }},
    {"faulhaber.device", Backend::faulhaber_serial, [](GimbalConfig& c) { c.faulhaber.device.clear(); }},
    {"faulhaber.baud", Backend::faulhaber_serial, [](GimbalConfig& c) { c.faulhaber.baud = 12345; }},
    {"faulhaber.pan.node", Backend::faulhaber_serial, [](GimbalConfig& c) { c.faulhaber.pan.node = 256; }},
    {"faulhaber.tilt.node", Backend::faulhaber_serial, [](GimbalConfig& c) { c.faulhaber.tilt.node = c.faulhaber.pan.node; }},
    {"faulhaber.pan.node", Backend::faulhaber_serial, [](GimbalConfig& c) { c.faulhaber.pan.node = 0; }},
    {"faulhaber.reply_timeout_ms", Backend::faulhaber_serial, [](GimbalConfig& c) { c.faulhaber.reply_timeout_ms = 0; }},
    {"faulhaber.lost_after_timeouts", Backend::faulhaber_serial, [](GimbalConfig& c) { c.faulhaber.lost_after_timeouts = 0; }},
    {"faulhaber.cycle_ms", Backend::faulhaber_serial, [](GimbalConfig& c) { c.faulhaber.cycle_ms = -5; }},
    {"faulhaber.retry_ms", Backend::faulhaber_serial, [](GimbalConfig& c) { c.faulhaber.retry_ms = 0; }},
    {"faulhaber.status_every", Backend::faulhaber_serial, [](GimbalConfig& c) { c.faulhaber.status_every = 0; }},
    {"canopen.interface", Backend::canopen, [](GimbalConfig& c) { c.canopen.interface = "a-very-long-interface-name"; }},
    {"canopen.pan.node", Backend::canopen, [](GimbalConfig& c) { c.canopen.pan.node = 128; }},
    {"canopen.tilt.node", Backend::canopen, [](GimbalConfig& c) { c.canopen.tilt.node = 0; }},
    {"canopen.sdo_timeout_ms", Backend::canopen, [](GimbalConfig& c) { c.canopen.sdo_timeout_ms = 0; }},
    {"canopen.lost_after_timeouts", Backend::canopen, [](GimbalConfig& c) { c.canopen.lost_after_timeouts = 0; }},
    {"canopen.heartbeat_period_ms", Backend::canopen, [](GimbalConfig& c) { c.canopen.heartbeat_period_ms = 70000; c.canopen.heartbeat_timeout_ms = 80000; }},
    {"canopen.heartbeat_timeout_ms", Backend::canopen, [](GimbalConfig& c) { c.canopen.heartbeat_timeout_ms = 50; }},
    {"canopen.tpdo", Backend::canopen, [](GimbalConfig& c) { c.canopen.tpdo = 5; }},
    {"canopen.cycle_ms", Backend::canopen, [](GimbalConfig& c) { c.canopen.cycle_ms = 0; }},
    {"canopen.profile_velocity_cps", Backend::canopen, [](GimbalConfig& c) { c.canopen.profile_velocity_cps = 0; }},
    {"canopen.profile_accel_cps2", Backend::canopen, [](GimbalConfig& c) { c.canopen.profile_accel_cps2 = 0; }},
};
INSTANTIATE_TEST_SUITE_P(EveryField, GimbalConfigField, ::testing::ValuesIn(kCases), [](const ::testing::TestParamInfo<Case>& tp) {
  std::string n = std::to_string(tp.index) + "_" + tp.param.field;
  for (char& ch : n)
    if (!std::isalnum(static_cast<unsigned char>(ch))) ch = '_';
  return n;
});

TEST(GimbalConfig, ValidateListsEveryBadField) {
  GimbalConfig c;
  c.backend = Backend::canopen;
  c.canopen.pan.node = 0;
  c.canopen.tpdo = 9;
  c.pan.max_rate_rads = 0.0;
  const auto all = c.validate();
  ASSERT_EQ(all.size(), 3u);
  EXPECT_EQ(all[0].field, "pan.max_rate_rads");
  EXPECT_EQ(all[1].field, "canopen.pan.node");
  EXPECT_EQ(all[2].field, "canopen.tpdo");
}

TEST(GimbalConfig, BackendNames) {
  EXPECT_EQ(parse_backend("faulhaber-serial"), Backend::faulhaber_serial);
  EXPECT_EQ(parse_backend("canopen"), Backend::canopen);
  EXPECT_EQ(parse_backend("sim"), Backend::sim);
  EXPECT_FALSE(parse_backend("maxon"));
}

TEST(CameraModel, ValidateNamesTheField) {
  CameraModel cam;
  cam.hfov_rad = 4.0;
  ASSERT_EQ(cam.validate().size(), 1U);
  EXPECT_EQ(cam.validate().front().field, "hfov_rad");
  cam = CameraModel{};
  cam.width_px = 0;
  ASSERT_EQ(cam.validate().size(), 1U);
  EXPECT_EQ(cam.validate().front().field, "width_px");
  EXPECT_TRUE(CameraModel{}.validate().empty());
}

TEST(Factory, BuildsTheSimBackend) {
  GimbalConfig c;
  auto d = make_driver(c, MonoTime{std::chrono::seconds{1}});
  ASSERT_TRUE(d) << d.error().message;
  EXPECT_EQ((*d)->capabilities().backend, "sim");
}

// A config make_driver() must refuse, and what its error must name.
struct Refusal {
  std::string name;  // the test's name
  std::function<void(GimbalConfig&)> spoil;
  std::string named;
  friend void PrintTo(const Refusal& r, std::ostream* os) { *os << r.name; }
};
class FactoryRefuses : public ::testing::TestWithParam<Refusal> {};

TEST_P(FactoryRefuses, WithAClearErrorNamingWhatIsWrong) {
  GimbalConfig c;
  GetParam().spoil(c);
  auto d = make_driver(c, MonoTime{});
  ASSERT_FALSE(d);
  EXPECT_NE(d.error().message.find(GetParam().named), std::string::npos) << d.error().message;
}

INSTANTIATE_TEST_SUITE_P(
    Factory, FactoryRefuses,
    ::testing::Values(Refusal{"AnInvalidConfigNamingTheField",
                              [](GimbalConfig& c) {
                                c.backend = Backend::faulhaber_serial;
                                c.faulhaber.baud = 7;
                              },
                              "gimbal.faulhaber.baud"},
                      Refusal{"AMissingSerialDevice",
                              [](GimbalConfig& c) {
                                c.backend = Backend::faulhaber_serial;
                                c.faulhaber.device = "/nonexistent/ttyGIMBAL";
                              },
                              "/nonexistent/ttyGIMBAL"},
                      // On this host: no AF_CAN in the kernel; elsewhere: no such interface.
                      Refusal{"CanopenWithoutTheInterface",
                              [](GimbalConfig& c) {
                                c.backend = Backend::canopen;
                                c.canopen.interface = "nocan7";
                              },
                              "gimbal canopen"}),
    [](const ::testing::TestParamInfo<Refusal>& case_info) { return case_info.param.name; });

}  // namespace
}  // namespace skytrack::gimbal
