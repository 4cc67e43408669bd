// TrackPhase is the payload's own phase (mode_logic.hpp); SKYTRACK_TRACKER_STATE is what goes on the wire.
// The one mapping between them is tracker_state() in telemetry.cpp, reached through make_tracker_status().
#include <gtest/gtest.h>

#include <string>
#include <utility>

#include <skytrack/payload/telemetry.hpp>

namespace skytrack::payload {
namespace {

using Wire = protocol::SkytrackTrackerState;

TEST(TrackerStateWire, EveryPhaseGoesOutAsTheDialectStateOfItsName) {
  const std::pair<TrackPhase, Wire> phases[] = {
      {TrackPhase::idle, Wire::IDLE},         {TrackPhase::acquiring, Wire::ACQUIRING},
      {TrackPhase::tracking, Wire::TRACKING}, {TrackPhase::coasting, Wire::COASTING},
      {TrackPhase::lost, Wire::LOST},
  };
  for (const auto& [phase, wire] : phases) {
    LoopSnapshot s;
    s.phase = phase;
    EXPECT_EQ(make_tracker_status(s).state, std::to_underlying(wire)) << to_string(phase);
    // The log's name of a phase is the dialect's name without its prefix.
    EXPECT_EQ("SKYTRACK_TRACKER_STATE_" + std::string{to_string(phase)}, protocol::to_string(wire));
  }
}

}  // namespace
}  // namespace skytrack::payload
