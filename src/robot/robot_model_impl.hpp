// Private: the MuJoCo side of RobotModel and RobotData. Included by src/robot/*.cpp only.
#pragma once

#include <ahqp/robot/robot_description.hpp>
#include <ahqp/robot/robot_model.hpp>

#include <mujoco/mujoco.h>

#include <Eigen/Core>

#include <filesystem>
#include <memory>
#include <string>
#include <vector>

namespace ahqp::robot {

struct MjModelDeleter {
  void operator()(mjModel* model) const { mj_deleteModel(model); }
};
struct MjDataDeleter {
  void operator()(mjData* data) const { mj_deleteData(data); }
};
using MjModelPtr = std::unique_ptr<mjModel, MjModelDeleter>;
using MjDataPtr = std::unique_ptr<mjData, MjDataDeleter>;

/// Row-major dynamic matrix, the layout MuJoCo writes (Jacobians 3 × nv, dense M nv × nv).
using RowMatrixXd = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;

class RobotModelImpl {
 public:
  MjModelPtr mj_model;
  std::filesystem::path file;
  std::filesystem::path limits_file;  ///< the limits file read
  RobotDescription description;       ///< robot.yaml (empty fields when loaded bare)
  std::vector<std::string> warnings;  ///< load-time warnings (e.g. a URDF without armature)
  std::string name;
  std::vector<std::string> joint_names;
  std::vector<int> joint_ids;  ///< MuJoCo joint id of controlled joint i
  std::vector<int> qpos_adr;   ///< qpos address of controlled joint i
  std::vector<int> dof_adr;    ///< dof (qvel) address of controlled joint i
  JointLimits limits;
  Eigen::VectorXd home;
  Eigen::VectorXd joint_damping;
  std::vector<std::string> frame_names;  ///< sites [0, nsite), then bodies [nsite, nsite + nbody)
  int tool_frame = -1;
  int flange_frame = -1;
  int payload_body = -1;  ///< MuJoCo body that carries the flange (payload is added to it)
  Eigen::Isometry3d X_BF = Eigen::Isometry3d::Identity();  ///< flange frame in that body's frame

  int num_sites() const { return mj_model->nsite; }
  /// MuJoCo body of a frame id.
  int body_of(int frame) const {
    return frame < mj_model->nsite ? mj_model->site_bodyid[frame] : frame - mj_model->nsite;
  }
};

class RobotDataImpl {
 public:
  MjModelPtr mj_model;  ///< own copy: set_payload writes the flange body's inertial here
  MjDataPtr mj_data;
  Payload payload;
  int payload_body = -1;  ///< copies of the model's, so that set_payload needs only the data
  Eigen::Isometry3d X_BF = Eigen::Isometry3d::Identity();
  Eigen::VectorXd gravity;          ///< g(q), n
  Eigen::VectorXd bias;             ///< m(q, q̇), n
  Eigen::MatrixXd mass;             ///< H(q), n × n
  Eigen::VectorXd qfrc;             ///< nv scratch
  RowMatrixXd full_mass;            ///< nv × nv scratch
  mutable RowMatrixXd jac_linear;   ///< 3 × nv scratch of the const Jacobian queries
  mutable RowMatrixXd jac_angular;  ///< 3 × nv scratch
  // The flange body's own inertial, before any payload (from the loaded model).
  double body_mass0 = 0.0;
  Eigen::Vector3d body_com0 = Eigen::Vector3d::Zero();
  Eigen::Matrix3d body_inertia0 = Eigen::Matrix3d::Zero();  ///< about the COM, body axes
  Eigen::VectorXd subtree_mass0;  ///< body_subtreemass of every body, before any payload
};

}  // namespace ahqp::robot
