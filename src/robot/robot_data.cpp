// RobotData and the per-tick functions: update, poses, Jacobians, dynamics, payload.
#include "mujoco_error_handlers.hpp"
#include "parallel_axis.hpp"
#include "robot_model_impl.hpp"

#include <Eigen/Eigenvalues>

#include <cmath>

namespace ahqp::robot {
namespace {

Eigen::Matrix3d body_inertia_matrix(const mjModel* m, int body) {
  const Eigen::Quaterniond q(m->body_iquat[4 * body], m->body_iquat[4 * body + 1],
                             m->body_iquat[4 * body + 2], m->body_iquat[4 * body + 3]);
  const Eigen::Matrix3d R = q.normalized().toRotationMatrix();
  const Eigen::Vector3d diagonal(m->body_inertia[3 * body], m->body_inertia[3 * body + 1],
                                 m->body_inertia[3 * body + 2]);
  return R * diagonal.asDiagonal() * R.transpose();
}

}  // namespace

RobotData::RobotData(const RobotModel& model) : impl_(std::make_unique<RobotDataImpl>()) {
  const RobotModelImpl& mi = model.impl();
  RobotDataImpl& d = *impl_;
  try {
    d.mj_model.reset(mj_copyModel(nullptr, mi.mj_model.get()));
    d.mj_data.reset(mj_makeData(d.mj_model.get()));
  } catch (const detail::MujocoAbort& e) {
    throw ModelError(mi.file.string() + ": MuJoCo error: " + e.what());
  }
  if (!d.mj_model || !d.mj_data) throw ModelError(mi.file.string() + ": out of memory");
  const mjModel* m = d.mj_model.get();
  const auto n = static_cast<Eigen::Index>(model.num_joints());
  d.gravity = Eigen::VectorXd::Zero(n);
  d.bias = Eigen::VectorXd::Zero(n);
  d.mass = Eigen::MatrixXd::Identity(n, n);
  d.qfrc = Eigen::VectorXd::Zero(m->nv);
  d.full_mass = RowMatrixXd::Zero(m->nv, m->nv);
  d.jac_linear = RowMatrixXd::Zero(3, m->nv);
  d.jac_angular = RowMatrixXd::Zero(3, m->nv);
  const int b = mi.payload_body;
  d.payload_body = b;
  d.X_BF = mi.X_BF;
  d.body_mass0 = m->body_mass[b];
  d.body_com0 =
      Eigen::Vector3d(m->body_ipos[3 * b], m->body_ipos[3 * b + 1], m->body_ipos[3 * b + 2]);
  d.body_inertia0 = body_inertia_matrix(m, b);
  d.subtree_mass0 = Eigen::Map<const Eigen::VectorXd>(m->body_subtreemass, m->nbody);
  // Joints that are not controlled (fingers) stay at their reference position qpos0.
  mju_copy(d.mj_data->qpos, m->qpos0, m->nq);
  update(model, *this, model.home(), Eigen::VectorXd::Zero(n));
}

RobotData::RobotData(RobotData&&) noexcept = default;
RobotData& RobotData::operator=(RobotData&&) noexcept = default;
RobotData::~RobotData() = default;

PayloadError RobotData::set_payload(const Payload& payload) {
  const PayloadError error = validate(payload);
  if (error != PayloadError::none) return error;
  RobotDataImpl& d = *impl_;
  mjModel* m = d.mj_model.get();
  const int b = d.payload_body;

  // Payload in the body frame of the flange's body.
  const Eigen::Matrix3d R_BF = d.X_BF.linear();
  const Eigen::Vector3d com_p = d.X_BF * payload.com;
  const Eigen::Matrix3d inertia_p = R_BF * payload.inertia * R_BF.transpose();

  // Body + payload as one rigid body: total mass, combined COM, inertia about it.
  const double mass = d.body_mass0 + payload.mass;
  Eigen::Vector3d com = d.body_com0;
  Eigen::Matrix3d inertia = d.body_inertia0;
  if (mass > 0.0) {
    com = (d.body_mass0 * d.body_com0 + payload.mass * com_p) / mass;
    inertia = detail::shifted_inertia(d.body_mass0, d.body_inertia0, d.body_com0 - com) +
              detail::shifted_inertia(payload.mass, inertia_p, com_p - com);
  }
  // MuJoCo stores principal moments and the principal axes' orientation (body_iquat).
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eigen(inertia);
  Eigen::Matrix3d axes = eigen.eigenvectors();
  if (axes.determinant() < 0.0) axes.col(2) = -axes.col(2);
  const Eigen::Quaterniond q_axes(axes);
  const Eigen::Vector3d moments = eigen.eigenvalues().cwiseMax(0.0);

  m->body_mass[b] = mass;
  for (int k = 0; k < 3; ++k) {
    m->body_ipos[3 * b + k] = com(k);
    m->body_inertia[3 * b + k] = moments(k);
  }
  m->body_iquat[4 * b] = q_axes.w();
  m->body_iquat[4 * b + 1] = q_axes.x();
  m->body_iquat[4 * b + 2] = q_axes.y();
  m->body_iquat[4 * b + 3] = q_axes.z();
  // Keep the subtree masses consistent for the body and its ancestors.
  for (int i = 0; i < m->nbody; ++i) m->body_subtreemass[i] = d.subtree_mass0(i);
  for (int i = b; i > 0; i = m->body_parentid[i]) m->body_subtreemass[i] += payload.mass;
  m->body_subtreemass[0] += payload.mass;
  d.payload = payload;
  return PayloadError::none;
}

const Payload& RobotData::payload() const {
  return impl_->payload;
}

void update(const RobotModel& model, RobotData& data, const Eigen::Ref<const Eigen::VectorXd>& q,
            const Eigen::Ref<const Eigen::VectorXd>& dq) {
  const RobotModelImpl& mi = model.impl();
  RobotDataImpl& d = data.impl();
  const mjModel* m = d.mj_model.get();
  mjData* md = d.mj_data.get();
  const int n = model.num_joints();
  mju_zero(md->qvel, m->nv);
  for (int i = 0; i < n; ++i) md->qpos[mi.qpos_adr[i]] = q(i);

  // Position stages: poses, composite inertias, joint-space inertia (with armature).
  mj_kinematics(m, md);
  mj_comPos(m, md);
  mj_crb(m, md);

  // g(q): the bias forces at zero velocity (mj_comVel must see the zeroed velocities).
  mj_comVel(m, md);
  mj_rne(m, md, 0, d.qfrc.data());
  for (int i = 0; i < n; ++i) d.gravity(i) = d.qfrc(mi.dof_adr[i]);

  // m(q, q̇) = C(q, q̇) q̇ + g(q).
  for (int i = 0; i < n; ++i) md->qvel[mi.dof_adr[i]] = dq(i);
  mj_comVel(m, md);
  mj_rne(m, md, 0, d.qfrc.data());
  for (int i = 0; i < n; ++i) d.bias(i) = d.qfrc(mi.dof_adr[i]);

  // H(q): the controlled rows and columns of the dense qM (other joints are held fixed).
  mj_fullM(m, d.full_mass.data(), md->qM);
  for (int i = 0; i < n; ++i) {
    for (int j = 0; j < n; ++j) d.mass(i, j) = d.full_mass(mi.dof_adr[i], mi.dof_adr[j]);
  }
}

Eigen::Isometry3d frame_pose(const RobotModel& model, const RobotData& data, int frame) {
  const RobotModelImpl& mi = model.impl();
  const mjData* md = data.impl().mj_data.get();
  const bool site = frame < mi.num_sites();
  const int id = site ? frame : frame - mi.num_sites();
  const mjtNum* p = site ? md->site_xpos + 3 * id : md->xpos + 3 * id;
  const mjtNum* R = site ? md->site_xmat + 9 * id : md->xmat + 9 * id;
  Eigen::Isometry3d X_WF = Eigen::Isometry3d::Identity();
  X_WF.linear() = Eigen::Map<const Eigen::Matrix<double, 3, 3, Eigen::RowMajor>>(R);
  X_WF.translation() = Eigen::Map<const Eigen::Vector3d>(p);
  return X_WF;
}

namespace {

// Copies the controlled columns of MuJoCo's 3 × nv Jacobians into J (6 × n).
void select_columns(const RobotModelImpl& mi, const RobotDataImpl& d,
                    Eigen::Ref<Eigen::MatrixXd> J) {
  const auto n = static_cast<int>(mi.dof_adr.size());
  for (int i = 0; i < n; ++i) {
    J.block<3, 1>(0, i) = d.jac_linear.col(mi.dof_adr[i]);
    J.block<3, 1>(3, i) = d.jac_angular.col(mi.dof_adr[i]);
  }
}

}  // namespace

void frame_jacobian(const RobotModel& model, const RobotData& data, int frame,
                    Eigen::Ref<Eigen::MatrixXd> J_WF) {
  const RobotModelImpl& mi = model.impl();
  const RobotDataImpl& d = data.impl();
  const mjModel* m = d.mj_model.get();
  if (frame < mi.num_sites()) {
    mj_jacSite(m, d.mj_data.get(), d.jac_linear.data(), d.jac_angular.data(), frame);
  } else {
    mj_jacBody(m, d.mj_data.get(), d.jac_linear.data(), d.jac_angular.data(),
               frame - mi.num_sites());
  }
  select_columns(mi, d, J_WF);
}

void point_jacobian(const RobotModel& model, const RobotData& data, int frame,
                    const Eigen::Vector3d& p_W, Eigen::Ref<Eigen::MatrixXd> J_point) {
  const RobotModelImpl& mi = model.impl();
  const RobotDataImpl& d = data.impl();
  mj_jac(d.mj_model.get(), d.mj_data.get(), d.jac_linear.data(), d.jac_angular.data(), p_W.data(),
         mi.body_of(frame));
  select_columns(mi, d, J_point);
}

const Eigen::VectorXd& gravity(const RobotData& data) {
  return data.impl().gravity;
}
const Eigen::MatrixXd& mass_matrix(const RobotData& data) {
  return data.impl().mass;
}
const Eigen::VectorXd& bias(const RobotData& data) {
  return data.impl().bias;
}

void inverse_dynamics(const RobotModel& /*model*/, const RobotData& data,
                      const Eigen::Ref<const Eigen::VectorXd>& ddq,
                      Eigen::Ref<Eigen::VectorXd> tau) {
  const RobotDataImpl& d = data.impl();
  tau.noalias() = d.mass * ddq;
  tau += d.bias;
}

}  // namespace ahqp::robot
