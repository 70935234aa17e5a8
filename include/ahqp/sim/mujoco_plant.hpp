// The simulated robot: its own MuJoCo model and data loaded from a scene file, stepped at the
// control rate with the commanded joint torques. It never shares state with the controller's
// robot model; the controller sees it only through robot::RobotInterface.
#pragma once

#include <ahqp/robot/payload.hpp>
#include <ahqp/robot/robot_interface.hpp>
#include <ahqp/sim/plant_settings.hpp>
#include <ahqp/sim/plant_status.hpp>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

struct mjModel_;
struct mjData_;

namespace ahqp::sim {

/// One contact between two geoms, from the last step.
struct ContactInfo {
  int body1 = -1;                                      ///< body of the first geom
  int body2 = -1;                                      ///< body of the second geom
  double normal_force = 0.0;                           ///< N, >= 0 (the constraint's normal force)
  Eigen::Vector3d position = Eigen::Vector3d::Zero();  ///< contact point in W
};

/// A box geom of the scene (e.g. a container's wall): its centre in W and its half sizes (m, along
/// the geom's own axes; MuJoCo's geom size).
struct GeomBox {
  Eigen::Vector3d center = Eigen::Vector3d::Zero();
  Eigen::Vector3d half_size = Eigen::Vector3d::Zero();
};

/// A torque-driven MuJoCo plant. Setup (the constructor, add_point_load(), the lookups by name)
/// allocates and may throw PlantSetupError; everything else is real-time: no allocation, no throw,
/// no print, no lock.
///
/// Invariant between calls: the kinematics of the data (body poses, velocities, contacts) belong
/// to the current state, so queries read the state the controller will measure next.
class MujocoPlant final : public robot::RobotInterface {
 public:
  /// Validates the settings, loads the scene, perturbs the model, resets to the scene's initial
  /// state (its first keyframe, else qpos0). Throws PlantSetupError naming the file or field.
  explicit MujocoPlant(const PlantSettings& settings);
  ~MujocoPlant() override;
  MujocoPlant(const MujocoPlant&) = delete;
  MujocoPlant& operator=(const MujocoPlant&) = delete;

  // --- robot::RobotInterface -------------------------------------------------------------
  int num_joints() const override;
  const std::vector<std::string>& joint_names() const override;
  double period() const override;
  /// The measured state (true state plus the seeded noise of this tick), stamped with time().
  robot::RobotInterfaceStatus read_state(robot::RobotState& state) override;
  /// set_torque(tau) then step(). A rejected command still advances the plant, with the previous
  /// torque; a failed step returns kDeviceFault.
  robot::RobotInterfaceStatus write_torque(double t,
                                           const Eigen::Ref<const Eigen::VectorXd>& tau) override;

  // --- stepping ---------------------------------------------------------------------------
  /// Puts the plant at time 0 with the arm at (q, dq) (n each) and every other joint at the
  /// scene's initial state; clears the fault latch, the torque, the point forces (the points
  /// stay) and the grasps; restarts the noise sequence from its seed.
  PlantError reset(const Eigen::Ref<const Eigen::VectorXd>& q,
                   const Eigen::Ref<const Eigen::VectorXd>& dq);
  /// Sets the arm's true state only (time, objects and grasps unchanged).
  PlantError set_arm_state(const Eigen::Ref<const Eigen::VectorXd>& q,
                           const Eigen::Ref<const Eigen::VectorXd>& dq);
  /// The joint torques (n, N·m) held over the next control period (the scene's motors clamp them
  /// to their ctrlrange, i.e. τ_max).
  PlantError set_torque(const Eigen::Ref<const Eigen::VectorXd>& tau);
  /// Advances one control period (PlantSettings::substeps physics steps).
  PlantStatus step();
  double time() const;
  PlantStatus last_status() const;
  /// The mjtWarning index of the warning that faulted the plant, -1 when none.
  int last_warning() const;
  /// A short name of last_warning() ("none" when none), e.g. "bad_qvel".
  std::string_view last_warning_name() const;
  /// The message of the last MuJoCo error or warning text captured by the handlers ("" if none).
  std::string_view last_message() const;

  /// The true (noise-free) arm state, n each.
  const Eigen::VectorXd& true_q() const;
  const Eigen::VectorXd& true_dq() const;

  // --- faults (issue 6) ---------------------------------------------------------------------
  /// Replaces the payload at the flange while running (a sudden load change): the body that holds
  /// the flange site becomes the rigid union of its nominal inertial and `payload`. No allocation;
  /// MuJoCo's constraint scaling (invweight0) keeps its setup value. kBadPayload when invalid.
  PlantError set_payload(const robot::Payload& payload);
  /// The measurements of the next `ticks` steps have entry `index` of [q; q̇] (0 <= index < 2n)
  /// replaced by `value` (e.g. NaN or ±Inf); the true state is untouched.
  PlantError corrupt_measurement(int index, double value, int ticks = 1);
  /// The next `ticks` steps do not refresh the measurement: read_state() repeats the last one,
  /// time stamp included (stale packets).
  PlantError freeze_measurement(int ticks);

  // --- names (setup; throw PlantSetupError when unknown) ------------------------------------
  int body_id(std::string_view body) const;
  /// Id or -1 (never throws).
  int find_body(std::string_view body) const;
  int hand_body() const;
  /// The body below the world whose subtree holds `body` (MuJoCo's root body: the robot's base
  /// for every link of the arm); -1 for an id out of range.
  int root_body(int body) const;
  /// The geom named `geom` at the current state, or empty when the scene has none.
  std::optional<GeomBox> find_geom(std::string_view geom) const;

  // --- forces at points ---------------------------------------------------------------------
  /// A point fixed on a body, named by a site (its body and position) or by a body (its origin)
  /// plus `offset` in that body's (or site's) frame. Setup: throws when unknown or too many.
  int add_point_load(std::string_view site_or_body,
                     const Eigen::Vector3d& offset = Eigen::Vector3d::Zero());
  /// A point of `body` given by its current position p_W in W (then carried with the body).
  int add_point_load_at(int body, const Eigen::Vector3d& p_W);
  /// Force (N) and torque (N·m), both in W, applied at the point from the next step on, until
  /// changed. MuJoCo applies body wrenches at the COM, so the moment (p − c) × f is added here.
  PlantError set_point_force(int point, const Eigen::Vector3d& force_W,
                             const Eigen::Vector3d& torque_W = Eigen::Vector3d::Zero());
  void clear_point_forces();
  /// Position and linear velocity of the point in W (current state).
  Eigen::Vector3d point_position(int point) const;
  Eigen::Vector3d point_velocity(int point) const;

  // --- grasping -----------------------------------------------------------------------------
  /// Id of the scene's weld equality between the hand body and `object` (a body), or -1.
  int find_grasp(std::string_view object) const;
  /// As find_grasp(), throwing PlantSetupError when the scene has no such weld.
  int grasp_id(std::string_view object) const;
  /// Switches the weld on with the object's current pose relative to the hand (no jump).
  PlantError attach(int grasp);
  PlantError release(int grasp);
  bool attached(int grasp) const;

  // --- scene queries (current state) --------------------------------------------------------
  Eigen::Isometry3d body_pose(int body) const;
  /// Moves a body with a free joint (an object) to X_W, at rest. kBadId for other bodies.
  PlantError set_free_body_pose(int body, const Eigen::Isometry3d& X_W);
  /// Linear velocity of the body's origin in W.
  Eigen::Vector3d body_velocity(int body) const;
  double body_mass(int body) const;
  int num_contacts() const;
  ContactInfo contact(int i) const;
  /// Sum of the normal forces (N) of the contacts between body a and body b, in either order.
  /// With `whole_subtrees`, a body matches when it lies in the subtree of a (or b) below the world,
  /// e.g. the robot's base body stands for the whole arm.
  double contact_normal_force(int body_a, int body_b, bool whole_subtrees = false) const;

  // --- the plant's own dynamics ---------------------------------------------------------------
  /// Prepares true_gravity(). Setup: allocates a MuJoCo data of its own, so that the query never
  /// touches the plant's state.
  void enable_true_gravity();
  /// The plant's true gravity torque g(q) (N·m) at its current configuration, for the n arm
  /// joints: its own masses (perturbed or not), payload and attached objects — the torque that
  /// holds the arm up, which a scenario measures the commanded τ against. kBadArgument before
  /// enable_true_gravity() or when `g` is not of size n. No allocation.
  PlantError true_gravity(Eigen::Ref<Eigen::VectorXd> g) const;

  /// The scene's whole generalised position (MuJoCo qpos: nq entries, free objects included), as
  /// render::SnapshotRenderer::render() takes it. A view into the plant's data: valid until the
  /// next step.
  Eigen::Map<const Eigen::VectorXd> scene_qpos() const;

  /// The plant's own MuJoCo model and data (read-only; e.g. for rendering).
  const mjModel_* mj_model() const;
  const mjData_* mj_data() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace ahqp::sim
