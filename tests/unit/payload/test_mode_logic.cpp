#include <gtest/gtest.h>

#include <skytrack/payload/mode_logic.hpp>

namespace skytrack::payload {
namespace {

TEST(ModeLogic, IdleHoldsAndIgnoresTrackerPhases) {
  ModeLogic m;
  EXPECT_FALSE(m.engaged());
  EXPECT_EQ(m.control_source(false), ControlSource::hold);
  EXPECT_FALSE(m.on_phase(TrackPhase::tracking));
  EXPECT_EQ(m.phase(), TrackPhase::idle);
}

TEST(ModeLogic, LockLostReacquiredEventsOnce) {
  ModeLogic m;
  m.engage(TemplateSource::stored);
  EXPECT_EQ(m.phase(), TrackPhase::acquiring);
  EXPECT_EQ(m.control_source(false), ControlSource::hold);
  EXPECT_FALSE(m.on_phase(TrackPhase::acquiring));
  auto e = m.on_phase(TrackPhase::tracking);
  ASSERT_TRUE(e);
  EXPECT_EQ(e->kind, EventKind::target_locked);
  EXPECT_EQ(m.control_source(false), ControlSource::tracker);
  EXPECT_FALSE(m.on_phase(TrackPhase::tracking));
  EXPECT_FALSE(m.on_phase(TrackPhase::coasting));   // wobble: no message
  EXPECT_EQ(m.control_source(false), ControlSource::tracker);
  EXPECT_FALSE(m.on_phase(TrackPhase::tracking));
  e = m.on_phase(TrackPhase::lost);
  ASSERT_TRUE(e);
  EXPECT_EQ(e->kind, EventKind::target_lost);
  EXPECT_EQ(e->severity, protocol::MavSeverity::WARNING);
  EXPECT_EQ(m.control_source(false), ControlSource::hold);
  e = m.on_phase(TrackPhase::tracking);
  ASSERT_TRUE(e);
  EXPECT_EQ(e->kind, EventKind::target_reacquired);
}

TEST(ModeLogic, ManualWinsOverTrackingAndTrackingResumes) {
  ModeLogic m;
  m.engage(TemplateSource::selection);
  (void)m.on_phase(TrackPhase::tracking);
  EXPECT_EQ(m.control_source(true), ControlSource::manual);
  EXPECT_EQ(m.control_source(false), ControlSource::tracker);
  m.disengage();
  EXPECT_EQ(m.control_source(false), ControlSource::hold);
  EXPECT_EQ(m.control_source(true), ControlSource::manual);
}

TEST(ModeLogic, ANewTargetStartsOver) {
  ModeLogic m;
  m.engage(TemplateSource::stored);
  (void)m.on_phase(TrackPhase::tracking);
  m.engage(TemplateSource::upload);
  EXPECT_EQ(m.source(), TemplateSource::upload);
  EXPECT_EQ(m.phase(), TrackPhase::acquiring);
  const auto e = m.on_phase(TrackPhase::tracking);
  ASSERT_TRUE(e);
  EXPECT_EQ(e->kind, EventKind::target_locked);
}

TEST(StatusEvents, TextsAreAtMost50BytesAndCarryTheReason) {
  const auto e = make_event(EventKind::template_rejected, "template has no contrast");
  EXPECT_EQ(e.text, "template rejected: template has no contrast");
  EXPECT_EQ(e.severity, protocol::MavSeverity::WARNING);
  const auto long_one = make_event(EventKind::camera_failed, std::string(200, 'x'));
  EXPECT_EQ(long_one.text.size(), 50U);
  EXPECT_EQ(make_event(EventKind::link_lost).text, "link lost");
  EXPECT_EQ(make_event(EventKind::link_back).text, "link back");
}

}  // namespace
}  // namespace skytrack::payload
