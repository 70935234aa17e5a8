// Private: edits of the plant's own mjModel that make it differ from the nominal robot.
#pragma once

#include <ahqp/robot/payload.hpp>
#include <ahqp/sim/plant_settings.hpp>

#include <mujoco/mujoco.h>

#include <vector>

namespace ahqp::sim::detail {

/// A body's inertial description in its own frame (what mjModel stores, as full matrices).
struct BodyInertial {
  double mass = 0.0;
  Eigen::Vector3d com = Eigen::Vector3d::Zero();      ///< body frame
  Eigen::Matrix3d inertia = Eigen::Matrix3d::Zero();  ///< about the COM, body axes
};

BodyInertial read_inertial(const mjModel* m, int body);
/// Writes mass, COM and the principal axes/moments of `inertial` into the body. No allocation.
void write_inertial(mjModel* m, int body, const BodyInertial& inertial);
/// The rigid union of a body and a payload given in the frame of `site` (a site on that body).
BodyInertial add_payload(const mjModel* m, const BodyInertial& body, int site,
                         const robot::Payload& payload);

/// Scales the mass and inertia of each arm joint's body (scale and seeded random factor) and sets
/// the arm joints' frictionloss. `arm_dofs`/`arm_bodies` hold one entry per arm joint. Throws
/// PlantSetupError when a vector's size is not the number of arm joints.
void perturb_links(mjModel* m, const PlantPerturbation& perturbation,
                   const std::vector<int>& arm_bodies, const std::vector<int>& arm_dofs);

}  // namespace ahqp::sim::detail
