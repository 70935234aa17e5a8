// The soak runner against the Panda plant: each fault ends in its documented state, the runner
// catches a controller whose limits are switched off, and a seed gives bit-identical runs.
#include <ahqp/faults/soak_runner.hpp>

#include <gtest/gtest.h>

#include <string>

namespace ahqp::faults {
namespace {

SoakSettings small_soak(long ticks, std::uint64_t seed) {
  SoakSettings settings;
  settings.ticks = ticks;
  settings.seed = seed;
  settings.episode_ticks = 2000;
  settings.model_file = std::string(AHQP_SOURCE_DIR) + "/models/panda/panda.xml";
  settings.scene_file = std::string(AHQP_SOURCE_DIR) + "/models/scenes/panda_table.xml";
  return settings;
}

std::string describe(const SoakReport& report) {
  std::string text = "violations " + std::to_string(report.limit_violations) + ", unhandled " +
                     std::to_string(report.faults_unhandled) + ", unexpected safe states " +
                     std::to_string(report.unexpected_safe_states) + "\n";
  for (const UnhandledFault& u : report.unhandled) {
    text += "  episode " + std::to_string(u.episode) + " " + std::string(to_string(u.fault)) +
            ": " + u.what + "\n";
  }
  for (const std::string& v : report.violation_examples) text += "  " + v + "\n";
  return text;
}

TEST(SoakRunner, EpisodesWithoutFaultsKeepEveryLimit) {
  SoakSettings settings = small_soak(8000, 3);
  settings.fault_probability = 0.0;
  const SoakReport report = run_soak(settings);
  EXPECT_EQ(report.ticks, 8000);
  EXPECT_EQ(report.faults_injected, 0);
  EXPECT_EQ(report.limit_violations, 0) << describe(report);
  EXPECT_EQ(report.nan_torques, 0);
  EXPECT_EQ(report.unexpected_safe_states, 0) << describe(report);
  EXPECT_EQ(report.plant_faults, 0);
  // Reaches, short pushes and announced grasps only: nothing a person holds, so no switch.
  EXPECT_EQ(report.switched_by_kind[0], 0) << "max deviation " << report.max_deviation_by_kind[0];
}

TEST(SoakRunner, CatchesAControllerWithItsLimitsOff) {
  SoakSettings settings = small_soak(8000, 3);
  settings.fault_probability = 0.0;
  settings.stack.hard_limits = false;
  settings.controller.limit_torque = false;
  const SoakReport report = run_soak(settings);
  EXPECT_GT(report.limit_violations, 0) << describe(report);
}

TEST(SoakRunner, SameSeedGivesBitIdenticalRuns) {
  SoakSettings settings = small_soak(6000, 11);
  const SoakReport a = run_soak(settings);
  const SoakReport b = run_soak(settings);
  EXPECT_EQ(a.digest, b.digest);
  EXPECT_EQ(a.faults_injected, b.faults_injected);
  EXPECT_EQ(a.limit_violations, b.limit_violations);
  EXPECT_EQ(a.safe_state_entries, b.safe_state_entries);
  EXPECT_EQ(a.injected_by_kind, b.injected_by_kind);
  settings.seed = 12;
  const SoakReport c = run_soak(settings);
  EXPECT_NE(a.digest, c.digest);
}

TEST(SoakRunner, AShortLastEpisodeInjectsNoFaultItCannotCheck) {
  // 2600 ticks: one episode of 2500 and a last one of 100, too short for a fault to start (tick
  // 300 at the earliest) and be checked 1.2 s later.
  SoakSettings settings = small_soak(2600, 1);
  settings.episode_ticks = 2500;
  settings.fault_probability = 1.0;
  const SoakReport report = run_soak(settings);
  EXPECT_EQ(report.ticks, 2600);
  EXPECT_EQ(report.episodes, 2);
  EXPECT_EQ(report.faults_injected, 1);
  EXPECT_EQ(report.faults_unhandled, 0) << describe(report);
  // The command's own settings (`ahqp soak --ticks 2600 --seed 1`).
  settings.fault_probability = SoakSettings{}.fault_probability;
  EXPECT_EQ(run_soak(settings).faults_unhandled, 0);
}

// Every episode's recovery figures within the bounds (issue 11: measured speeds back within
// their limits 0.3 s after each disturbance, no saturated run beyond 50 ticks, the arm at rest).
void expect_recovered(const SoakReport& report) {
  std::string not_recovered;
  for (const std::string& line : report.not_recovered) not_recovered += line + "\n";
  EXPECT_EQ(report.limit_violations, 0) << describe(report);
  EXPECT_EQ(report.faults_unhandled, 0) << describe(report);
  EXPECT_EQ(report.episodes_not_recovered, 0) << not_recovered;
  EXPECT_LE(report.max_measured_speed_ratio, 1.0) << not_recovered;
  EXPECT_LE(report.max_saturated_run_ticks, kMaxSaturatedRunTicks) << not_recovered;
  EXPECT_EQ(report.disturbances_not_at_rest, 0);
  EXPECT_EQ(report.episodes_ending_braked, 0);
}

// A soak whose every episode carries a fault of `kind`.
SoakReport soak_of(EpisodeFault kind, long ticks, std::uint64_t seed) {
  SoakSettings settings = small_soak(ticks, seed);
  settings.kinds = {kind};
  settings.fault_probability = 1.0;
  return run_soak(settings);
}

TEST(SoakRunner, LargePushesAreRecoveredFrom) {
  const SoakReport report = soak_of(EpisodeFault::kLargePush, 8000, 21);
  EXPECT_EQ(report.faults_injected, 4);
  EXPECT_GE(report.disturbances, 4);
  expect_recovered(report);
}

TEST(SoakRunner, StaleRunsDuringFastReachesLeaveNoOverspeed) {
  // 50 episodes, each with 1-20 repeated measurements in a reach at up to 0.95 q̇_max. Bridged by
  // extrapolating at constant q̇, the impedance's error terms wound up while the reference
  // accelerated, and 2 of these episodes ended 1.14 q̇_max fast after the repeats (1 braked).
  const SoakReport report = soak_of(EpisodeFault::kStale, 100000, 3);
  EXPECT_EQ(report.faults_injected, 50);
  expect_recovered(report);
}

TEST(SoakRunner, LargePushesAreBrakedBeforeTheSpringClosesTheirGap) {
  // 40 pushes of 100-300 N. Without the overspeed braking (the braking mode beyond 1.05 q̇_max),
  // a push that left a joint 0.1 rad behind its reference, still at speed, had the spring close
  // that gap: a joint at its torque limit for 89 ticks after the recovery window.
  const SoakReport report = soak_of(EpisodeFault::kLargePush, 80000, 3);
  EXPECT_EQ(report.faults_injected, 40);
  EXPECT_GT(report.braking_entries, 0);
  EXPECT_EQ(report.braking_exits, report.braking_entries);
  expect_recovered(report);
}

TEST(SoakRunner, AnArmClosingItsLagStaysWithinItsSpeedLimits) {
  // 40 episodes of contradictory constraints (the arm cannot follow its reference and lags it by
  // up to 60 mrad). The law (5) has no feed-forward: catching up, the spring drove the arm past
  // the reference's 0.95 q̇_max, and the Coriolis torque of the other joints on top of it; 2 of
  // these episodes reached 1.02 and 1.04 q̇_max. The joint limits' lag-aware piece bounds what
  // the impedance will drive the arm to (JointLimitsSettings::lag_speed_fraction).
  const SoakReport report = soak_of(EpisodeFault::kContradictoryConstraints, 80000, 2);
  EXPECT_EQ(report.faults_injected, 40);
  expect_recovered(report);
}

TEST(SoakRunner, WithTheFullJointLimitsTheMeasuredSpeedsStayWithinThem) {
  // The reference at 1.0 (not the soak's 0.95) of the joint limits, link masses off by up to
  // ±50 % (the controller's model is not told): catching up with a reference at q̇_max the arm
  // went past it by up to 4 %; with the lag-aware piece the measured speeds stay within q̇_max.
  SoakSettings settings = small_soak(40000, 5);
  settings.kinds = {EpisodeFault::kMassMismatch};
  settings.fault_probability = 1.0;
  settings.stack.joint_limits.scale = 1.0;
  const SoakReport report = run_soak(settings);
  EXPECT_EQ(report.faults_injected, 20);
  expect_recovered(report);
}

// One fault kind per test, on the nominal plant (episode 0) and on the perturbed one (±20 %
// masses, friction, noise; episode 1), twice each.
class EachFault : public ::testing::TestWithParam<EpisodeFault> {};

TEST_P(EachFault, EndsInItsDocumentedState) {
  SoakSettings settings = small_soak(8000, 100 + static_cast<int>(GetParam()));
  settings.kinds = {GetParam()};
  settings.fault_probability = 1.0;
  const SoakReport report = run_soak(settings);
  EXPECT_EQ(report.faults_injected, 4);
  EXPECT_EQ(report.faults_unhandled, 0) << describe(report);
  EXPECT_EQ(report.nan_torques, 0);
  EXPECT_EQ(report.plant_faults, 0);
  const FaultOutcome expected = documented_outcome(GetParam());
  if (expected.safe_state) {
    EXPECT_EQ(report.safe_state_entries, 4);
  } else {
    EXPECT_EQ(report.safe_state_entries, 0);
  }
  // Every episode is of this kind: its share of the output stage's engagements is all of them.
  const auto kind = static_cast<std::size_t>(GetParam());
  EXPECT_EQ(report.tau_saturated_by_kind[kind], report.tau_saturated_ticks);
  EXPECT_EQ(report.rate_limited_by_kind[kind], report.rate_limited_ticks);
}

INSTANTIATE_TEST_SUITE_P(Faults, EachFault,
                         ::testing::Values(EpisodeFault::kNaN, EpisodeFault::kInf,
                                           EpisodeFault::kStale, EpisodeFault::kNoise,
                                           EpisodeFault::kDroppedCommand,
                                           EpisodeFault::kPayloadChange, EpisodeFault::kPersonPull,
                                           EpisodeFault::kUnreachableTarget,
                                           EpisodeFault::kContradictoryConstraints,
                                           EpisodeFault::kLargePush, EpisodeFault::kHeavyNoise,
                                           EpisodeFault::kMassMismatch, EpisodeFault::kDryFriction),
                         [](const ::testing::TestParamInfo<EpisodeFault>& info) {
                           return std::string(to_string(info.param));
                         });

}  // namespace
}  // namespace ahqp::faults
