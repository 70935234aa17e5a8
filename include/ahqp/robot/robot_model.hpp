// The controller's robot model: kinematics and dynamics of a serial arm from an MJCF (or URDF)
// file, as a constant RobotModel and a per-tick RobotData. MuJoCo appears only in the
// implementation files. Frames: world W at the robot base, z up; Jacobians 6 × n, rows linear
// velocity (in W) over angular velocity (in W).
#pragma once

#include <ahqp/robot/joint_limits.hpp>
#include <ahqp/robot/payload.hpp>
#include <ahqp/robot/robot_description.hpp>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include <filesystem>
#include <memory>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

namespace ahqp::robot {

/// Thrown by the loading functions only (never from a tick): names the file and the item.
class ModelError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

class RobotModelImpl;  // private (MuJoCo)
class RobotDataImpl;   // private (MuJoCo)

/// Constant description of the robot. Only the arm's hinge/slide joints listed in the limits file
/// are the controlled joints q (n of them); other joints in the file (fingers) are held fixed.
class RobotModel {
 public:
  /// Loads a robot: `path` is a robot folder (models/<robot>/), its robot.yaml, or a model file
  /// (MJCF .xml, or .urdf through MuJoCo's loader). A model file inside a robot folder is loaded
  /// with that folder's robot.yaml (docs/robot-model.md); a bare one has no default gains, box or
  /// friction. `limits_file` (YAML) overrides the folder's; default: `limits.yaml` beside the
  /// model. A URDF's velocity and effort limits are used where the limits file gives none. Throws
  /// ModelError naming the file and item.
  static RobotModel load(const std::filesystem::path& path,
                         const std::filesystem::path& limits_file = {});

  RobotModel(RobotModel&&) noexcept;
  RobotModel& operator=(RobotModel&&) noexcept;
  ~RobotModel();

  const std::string& name() const;
  int num_joints() const;
  const std::vector<std::string>& joint_names() const;
  const JointLimits& limits() const;
  /// The model's home configuration (its "home" keyframe, else zeros clamped into the range).
  const Eigen::VectorXd& home() const;
  /// Viscous damping of each controlled joint (N·m·s/rad, the file's `damping`; 0 when none). Not
  /// part of the dynamics terms of RobotData; the compliance supervisor's lag model reads it.
  const Eigen::VectorXd& joint_damping() const;
  const std::filesystem::path& file() const;
  /// The robot folder's description (robot.yaml): default gains, workspace box, friction, armature,
  /// frames, home, scene. Its `file` is empty when the model was loaded without a folder.
  const RobotDescription& description() const;
  /// Warnings of the load (e.g. a URDF without armature); callers print them.
  const std::vector<std::string>& warnings() const;
  /// The armature (reflected motor inertia, kg·m²) of each controlled joint, as in H(q).
  Eigen::VectorXd joint_armature() const;

  /// The body controlled joint i moves (0 ≤ i < n): its frame id (a body frame), and the mass
  /// that moves with joint i but not with joint i + 1 (the body and the bodies fixed to it, kg)
  /// with the body's own centre of mass and the joint's axis (unit) in its frame, from the file
  /// (no payload).
  struct JointBody {
    int frame = -1;
    double mass = 0.0;
    Eigen::Vector3d com = Eigen::Vector3d::Zero();
    Eigen::Vector3d axis = Eigen::Vector3d::UnitZ();
  };
  JointBody joint_body(int i) const;

  /// Id of a frame: a site name first, else a body name. Throws ModelError when unknown.
  int frame_id(std::string_view name) const;
  /// Id or -1 when unknown (never throws).
  int find_frame(std::string_view name) const;
  const std::string& frame_name(int frame) const;
  /// Number of frames: the sites, then the bodies (frame ids 0 .. num_frames() - 1).
  int num_frames() const;
  /// The tool-centre frame (site "tcp") and the flange frame (site/body "flange").
  int tool_frame() const;
  int flange_frame() const;

  const RobotModelImpl& impl() const { return *impl_; }

 private:
  explicit RobotModel(std::unique_ptr<RobotModelImpl> impl);
  std::unique_ptr<RobotModelImpl> impl_;
};

/// Everything a tick computes from (q, q̇). Built once per model; updates never allocate.
class RobotData {
 public:
  explicit RobotData(const RobotModel& model);
  RobotData(RobotData&&) noexcept;
  RobotData& operator=(RobotData&&) noexcept;
  ~RobotData();

  /// Sets the payload at the flange (replacing the previous one); it enters g, H and m from the
  /// next update(). A payload that fails validate() is refused (the previous one stays) and its
  /// error returned. Real-time safe: no allocation, no throw.
  PayloadError set_payload(const Payload& payload);
  const Payload& payload() const;

  RobotDataImpl& impl() { return *impl_; }
  const RobotDataImpl& impl() const { return *impl_; }

 private:
  std::unique_ptr<RobotDataImpl> impl_;
};

/// Computes poses, Jacobians, g(q), H(q) and m(q, q̇) at (q, q̇) (n each). Never allocates.
void update(const RobotModel& model, RobotData& data, const Eigen::Ref<const Eigen::VectorXd>& q,
            const Eigen::Ref<const Eigen::VectorXd>& dq);

/// Pose of `frame` in W (X_WF), from the last update.
Eigen::Isometry3d frame_pose(const RobotModel& model, const RobotData& data, int frame);
/// 6 × n Jacobian of `frame` (linear over angular, in W), from the last update.
void frame_jacobian(const RobotModel& model, const RobotData& data, int frame,
                    Eigen::Ref<Eigen::MatrixXd> J_WF);
/// Jacobian of a point fixed on the body of `frame`, given in W (for obstacles along the chain).
void point_jacobian(const RobotModel& model, const RobotData& data, int frame,
                    const Eigen::Vector3d& p_W, Eigen::Ref<Eigen::MatrixXd> J_point);
/// g(q) (n), H(q) (n × n, symmetric positive definite), m(q, q̇) = Coriolis + centrifugal + g (n).
const Eigen::VectorXd& gravity(const RobotData& data);
const Eigen::MatrixXd& mass_matrix(const RobotData& data);
const Eigen::VectorXd& bias(const RobotData& data);
/// τ = H(q) q̈ + m(q, q̇) at the last update (n). Never allocates.
void inverse_dynamics(const RobotModel& model, const RobotData& data,
                      const Eigen::Ref<const Eigen::VectorXd>& ddq,
                      Eigen::Ref<Eigen::VectorXd> tau);

}  // namespace ahqp::robot
