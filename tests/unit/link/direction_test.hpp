#pragma once
// What the emulator's fault-model tests (frame units and serial bytes) share: a fixture whose Direction
// runs on its FakeClock with the file's fixed seed, printed when the Direction (or its Dice) is made (STYLE.md 14),
// and its deliveries taken as the output side takes them.
#include <gtest/gtest.h>

#include <cstdint>
#include <iostream>
#include <vector>

#include "skytrack/linkemu/fault_model.hpp"
#include "skytrack/shared/clock.hpp"

namespace skytrack::link::test {

class DirectionTest : public ::testing::Test {
 protected:
  explicit DirectionTest(std::uint64_t seed) : seed_{seed} {}

  [[nodiscard]] emu::Direction direction(const emu::DirectionConfig& config,
                                         emu::Framing framing = emu::Framing::automatic) const {
    print_seed();
    return emu::Direction{config, framing, seed_, clock.now()};
  }
  // The dice a Direction rolls, for the byte-fault functions tested on their own.
  [[nodiscard]] emu::Dice seeded_dice() const {
    print_seed();
    return emu::Dice{seed_};
  }

  // Everything due now, each accepted by the output.
  std::vector<emu::Delivery> deliver_due(emu::Direction& d) const {
    auto out = d.take_due(clock.now());
    for (const auto& del : out) d.delivered(del);
    return out;
  }

  FakeClock clock;

 private:
  void print_seed() const { std::cout << "seed=" << seed_ << '\n'; }
  std::uint64_t seed_;
};

}  // namespace skytrack::link::test
