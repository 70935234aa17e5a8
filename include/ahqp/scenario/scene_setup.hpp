// The scene's seeded set-up that every plant of a scenario shares: the in-process runner's and
// `ahqp franka-sim`'s (and the libfranka backend's view of the objects it grasps), so that the
// same seed puts the same objects in the same places.
#pragma once
#include <ahqp/scenario/scenario.hpp>
#include <ahqp/sim/mujoco_plant.hpp>

#include <cstdint>

namespace ahqp::scenario {

/// After plant.reset(): the box-filling scenario's first item at its seeded x in
/// [item1_x_min, item1_x_max] (docs/scenarios.md); nothing for the other kinds. Setup time.
void place_seeded_items(sim::MujocoPlant& plant, const Scenario& scenario, std::uint64_t seed);

}  // namespace ahqp::scenario
