#include <ahqp/scenario/scene_setup.hpp>

#include <random>

namespace ahqp::scenario {

void place_seeded_items(sim::MujocoPlant& plant, const Scenario& scenario, std::uint64_t seed) {
  const BoxFillingSection& box = scenario.box_filling;
  std::mt19937_64 random(seed);
  if (scenario.kind == ScenarioKind::kBoxFilling && !box.items.empty() &&
      box.item1_x_max > box.item1_x_min) {
    const int item1 = plant.body_id(box.items.front());
    Eigen::Isometry3d X = plant.body_pose(item1);
    std::uniform_real_distribution<double> uniform(box.item1_x_min, box.item1_x_max);
    X.translation().x() = uniform(random);
    plant.set_free_body_pose(item1, X);
  }
}

}  // namespace ahqp::scenario
