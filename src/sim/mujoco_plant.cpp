#include <ahqp/sim/gaz_friction.hpp>
#include <ahqp/sim/mujoco_plant.hpp>

#include "../robot/mujoco_error_handlers.hpp"
#include "model_perturbation.hpp"

#include <mujoco/mujoco.h>

#include <array>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <random>

namespace ahqp::sim {

namespace {

constexpr std::array<std::string_view, mjNWARNING> kWarningNames = {
    "inertia",  "contact_full", "constraint_full", "visual_geom_full",
    "bad_qpos", "bad_qvel",     "bad_qacc",        "bad_ctrl"};

struct PointLoad {
  int body = -1;
  Eigen::Vector3d p_B = Eigen::Vector3d::Zero();  // point in the body frame
  Eigen::Vector3d force_W = Eigen::Vector3d::Zero();
  Eigen::Vector3d torque_W = Eigen::Vector3d::Zero();
};

struct Grasp {
  int equality = -1;
  int object = -1;
};

Eigen::Vector3d to_W(const mjData* d, int body, const Eigen::Vector3d& p_B) {
  const Eigen::Map<const Eigen::Matrix<double, 3, 3, Eigen::RowMajor>> R(d->xmat + 9 * body);
  return Eigen::Map<const Eigen::Vector3d>(d->xpos + 3 * body) + R * p_B;
}

// Velocity of a point p_W moving with `body`; cvel is [ω; v] at the subtree COM of its root.
Eigen::Vector3d velocity_of(const mjModel* m, const mjData* d, int body,
                            const Eigen::Vector3d& p_W) {
  const Eigen::Map<const Eigen::Vector3d> w(d->cvel + 6 * body);
  const Eigen::Map<const Eigen::Vector3d> v(d->cvel + 6 * body + 3);
  const Eigen::Map<const Eigen::Vector3d> c(d->subtree_com + 3 * m->body_rootid[body]);
  return v + w.cross(p_W - c);
}

}  // namespace

struct MujocoPlant::Impl {
  PlantSettings settings;
  mjModel* m = nullptr;
  mjData* d = nullptr;
  mjData* gravity_data = nullptr;  // true_gravity()'s own data (enable_true_gravity())
  std::vector<mjtNum> gravity_bias;

  std::vector<std::string> joint_names;
  std::vector<int> qpos_adr, dof_adr, actuator, arm_bodies;
  int n = 0;
  int hand = -1;
  int flange_site = -1;
  std::vector<double> initial_qpos, initial_qvel;  // the scene's initial state (all joints)

  Eigen::VectorXd q_true, dq_true, q_measured, dq_measured, tau;
  double t_measured = 0.0;
  int corrupt_index = -1, corrupt_ticks = 0, frozen_ticks = 0;
  double corrupt_value = 0.0;
  detail::BodyInertial flange_body_nominal;  // the flange site's body before any payload
  std::mt19937_64 rng;
  std::normal_distribution<double> normal{0.0, 1.0};
  GazFriction gaz;
  bool use_gaz = false;

  std::vector<PointLoad> loads;
  std::vector<Grasp> grasps;
  std::vector<ContactInfo> contacts;  // snapshot after the last step (capacity nconmax)
  int num_contacts = 0;

  PlantStatus status = PlantStatus::kOk;
  int warning = -1;
  std::array<int, mjNWARNING> warning_counts{};
  bool kinematics_dirty = true;

  ~Impl() {
    if (gravity_data) mj_deleteData(gravity_data);
    if (d) mj_deleteData(d);
    if (m) mj_deleteModel(m);
  }

  // ---- setup -------------------------------------------------------------------------------
  void load();
  void map_arm_joints();
  void perturb();
  void apply_payload(const robot::Payload& payload);
  // ---- real time ---------------------------------------------------------------------------
  bool warnings_raised();
  void run_step1();
  /// run_step1() outside a step: a warning or error it raises latches the fault.
  void refresh_kinematics();
  void apply_inputs();
  void snapshot_contacts();
  void read_true_state();
  void measure();
};

void MujocoPlant::Impl::load() {
  robot::detail::install_mujoco_handlers();
  const std::string file = settings.scene_file.string();
  if (!std::filesystem::is_regular_file(settings.scene_file)) {
    throw PlantSetupError("scene file '" + file + "': not found or not a file");
  }
  char error[1024] = "";
  try {
    // MuJoCo resolves <include file=...> relative to the including file's directory.
    m = mj_loadXML(file.c_str(), nullptr, error, sizeof(error));
  } catch (const std::exception& e) {
    std::strncpy(error, e.what(), sizeof(error) - 1);
    m = nullptr;
  } catch (...) {
    std::strncpy(error, robot::detail::last_mujoco_message().data(), sizeof(error) - 1);
    m = nullptr;
  }
  if (!m) throw PlantSetupError("scene file '" + file + "': " + error);
  d = mj_makeData(m);
  if (!d) throw PlantSetupError("scene file '" + file + "': MuJoCo could not make its data");
}

void MujocoPlant::Impl::map_arm_joints() {
  const std::string scene = "scene file '" + settings.scene_file.string() + "': ";
  std::vector<int> joints;
  if (settings.arm_joints.empty()) {
    for (int a = 0; a < m->nu; ++a) {
      if (m->actuator_trntype[a] != mjTRN_JOINT) continue;
      const int j = m->actuator_trnid[2 * a];
      if (m->jnt_type[j] == mjJNT_HINGE || m->jnt_type[j] == mjJNT_SLIDE) joints.push_back(j);
    }
    if (joints.empty())
      throw PlantSetupError(scene + "no joint motors to take the arm joints from");
  } else {
    for (const std::string& joint : settings.arm_joints) {
      const int j = mj_name2id(m, mjOBJ_JOINT, joint.c_str());
      if (j < 0) throw PlantSetupError(scene + "no joint named '" + joint + "'");
      if (m->jnt_type[j] != mjJNT_HINGE && m->jnt_type[j] != mjJNT_SLIDE) {
        throw PlantSetupError(scene + "joint '" + joint + "' is not a hinge or slide joint");
      }
      joints.push_back(j);
    }
  }
  n = static_cast<int>(joints.size());
  for (int j : joints) {
    const char* joint_name = mj_id2name(m, mjOBJ_JOINT, j);
    joint_names.emplace_back(joint_name ? joint_name : "joint" + std::to_string(j));
    qpos_adr.push_back(m->jnt_qposadr[j]);
    dof_adr.push_back(m->jnt_dofadr[j]);
    arm_bodies.push_back(m->jnt_bodyid[j]);
    int motor = -1;
    for (int a = 0; a < m->nu; ++a) {
      if (m->actuator_trntype[a] == mjTRN_JOINT && m->actuator_trnid[2 * a] == j &&
          m->actuator_gaintype[a] == mjGAIN_FIXED && m->actuator_biastype[a] == mjBIAS_NONE) {
        motor = a;
      }
    }
    actuator.push_back(motor);
  }
  hand = mj_name2id(m, mjOBJ_BODY, settings.hand_body.c_str());
  if (hand < 0) throw PlantSetupError(scene + "no body named '" + settings.hand_body + "'");
  flange_site = mj_name2id(m, mjOBJ_SITE, settings.flange_site.c_str());
  if (flange_site < 0 && settings.perturbation.payload.mass > 0.0) {
    throw PlantSetupError(scene + "no site named '" + settings.flange_site +
                          "' to carry the payload");
  }
  for (int e = 0; e < m->neq; ++e) {
    if (m->eq_type[e] != mjEQ_WELD) continue;
    const int b1 = m->eq_obj1id[e], b2 = m->eq_obj2id[e];
    if (b1 == hand && b2 != hand) grasps.push_back({e, b2});
    if (b2 == hand && b1 != hand) grasps.push_back({e, b1});
  }
}

void MujocoPlant::Impl::perturb() {
  m->opt.timestep = settings.control_period / settings.substeps;
  m->opt.integrator =
      settings.integrator == PlantIntegrator::kImplicit ? mjINT_IMPLICIT : mjINT_EULER;
  detail::perturb_links(m, settings.perturbation, arm_bodies, dof_adr);
  if (flange_site >= 0) {
    flange_body_nominal = detail::read_inertial(m, m->site_bodyid[flange_site]);
    apply_payload(settings.perturbation.payload);
  }
  if (settings.perturbation.gaz_friction) {
    if (settings.perturbation.gaz_parameters.size() != n) {
      throw PlantSetupError(
          "PlantSettings.perturbation.gaz_friction: needs friction parameters for the " +
          std::to_string(n) + " arm joints (perturbation.gaz_parameters, the robot folder's " +
          "robot.yaml 'friction'), got " +
          std::to_string(settings.perturbation.gaz_parameters.size()));
    }
    gaz = settings.perturbation.gaz_parameters;
    use_gaz = true;
  }
  if (!settings.armature.empty()) {
    if (static_cast<int>(settings.armature.size()) != n) {
      throw PlantSetupError("PlantSettings.armature: expected " + std::to_string(n) +
                            " entries (one per arm joint), got " +
                            std::to_string(settings.armature.size()));
    }
    for (int i = 0; i < n; ++i) m->dof_armature[dof_adr[i]] = settings.armature[i];
  }
  // Quantities derived from masses (subtree masses, constraint scaling) follow the edits.
  mj_setConst(m, d);
}

void MujocoPlant::Impl::apply_payload(const robot::Payload& payload) {
  const int body = m->site_bodyid[flange_site];
  detail::write_inertial(m, body,
                         detail::add_payload(m, flange_body_nominal, flange_site, payload));
  // Subtree masses enter the COM-based quantities of the next position stage (mj_comPos).
  for (int b = 0; b < m->nbody; ++b) m->body_subtreemass[b] = m->body_mass[b];
  for (int b = m->nbody - 1; b > 0; --b) {
    m->body_subtreemass[m->body_parentid[b]] += m->body_subtreemass[b];
  }
  kinematics_dirty = true;
}

bool MujocoPlant::Impl::warnings_raised() {
  bool raised = false;
  for (int w = 0; w < mjNWARNING; ++w) {
    if (d->warning[w].number != warning_counts[w]) {
      if (!raised && warning < 0) warning = w;
      warning_counts[w] = d->warning[w].number;
      raised = true;
    }
  }
  return raised;
}

void MujocoPlant::Impl::run_step1() {
  mj_step1(m, d);
  kinematics_dirty = false;
}

void MujocoPlant::Impl::refresh_kinematics() {
  try {
    run_step1();
    if (warnings_raised() && status == PlantStatus::kOk) status = PlantStatus::kMujocoWarning;
  } catch (...) {
    status = PlantStatus::kMujocoError;
  }
}

void MujocoPlant::Impl::apply_inputs() {
  for (int i = 0; i < n; ++i) {
    double applied = 0.0;
    if (actuator[i] >= 0) {
      d->ctrl[actuator[i]] = tau[i];
    } else {
      applied = tau[i];
    }
    if (use_gaz) {
      applied -= settings.perturbation.gaz_friction_scale * gaz.torque(i, d->qvel[dof_adr[i]]);
    }
    d->qfrc_applied[dof_adr[i]] = applied;
  }
  mju_zero(d->xfrc_applied, 6 * m->nbody);
  for (const PointLoad& load : loads) {
    const int b = load.body;
    const Eigen::Vector3d p_W = to_W(d, b, load.p_B);
    const Eigen::Map<const Eigen::Vector3d> com(d->xipos + 3 * b);
    const Eigen::Vector3d moment = load.torque_W + (p_W - com).cross(load.force_W);
    for (int k = 0; k < 3; ++k) {
      d->xfrc_applied[6 * b + k] += load.force_W[k];
      d->xfrc_applied[6 * b + 3 + k] += moment[k];
    }
  }
}

void MujocoPlant::Impl::snapshot_contacts() {
  num_contacts = std::min<int>(d->ncon, static_cast<int>(contacts.size()));
  for (int i = 0; i < num_contacts; ++i) {
    const mjContact& c = d->contact[i];
    mjtNum wrench[6];
    mj_contactForce(m, d, i, wrench);
    ContactInfo& info = contacts[i];
    info.body1 = m->geom_bodyid[c.geom1];
    info.body2 = m->geom_bodyid[c.geom2];
    info.normal_force = std::max(0.0, static_cast<double>(wrench[0]));
    info.position = Eigen::Vector3d(c.pos[0], c.pos[1], c.pos[2]);
  }
}

void MujocoPlant::Impl::read_true_state() {
  for (int i = 0; i < n; ++i) {
    q_true[i] = d->qpos[qpos_adr[i]];
    dq_true[i] = d->qvel[dof_adr[i]];
  }
}

void MujocoPlant::Impl::measure() {
  if (frozen_ticks > 0) {
    --frozen_ticks;
    return;
  }
  t_measured = d->time;
  q_measured = q_true;
  dq_measured = dq_true;
  if (settings.noise.q_stddev > 0.0) {
    for (int i = 0; i < n; ++i) q_measured[i] += settings.noise.q_stddev * normal(rng);
  }
  if (settings.noise.dq_stddev > 0.0) {
    for (int i = 0; i < n; ++i) dq_measured[i] += settings.noise.dq_stddev * normal(rng);
  }
  if (corrupt_ticks > 0) {
    --corrupt_ticks;
    if (corrupt_index < n) {
      q_measured[corrupt_index] = corrupt_value;
    } else {
      dq_measured[corrupt_index - n] = corrupt_value;
    }
  }
}

// ---- MujocoPlant ---------------------------------------------------------------------------

MujocoPlant::MujocoPlant(const PlantSettings& settings) : impl_(std::make_unique<Impl>()) {
  const std::string problem = settings.validate();
  if (!problem.empty()) throw PlantSetupError(problem);
  Impl& s = *impl_;
  s.settings = settings;
  s.load();
  s.map_arm_joints();
  s.perturb();
  s.q_true.setZero(s.n);
  s.dq_true.setZero(s.n);
  s.q_measured.setZero(s.n);
  s.dq_measured.setZero(s.n);
  s.tau.setZero(s.n);
  s.loads.reserve(static_cast<std::size_t>(settings.max_point_loads));
  s.contacts.resize(static_cast<std::size_t>(std::max(s.m->nconmax, 0)));
  // The scene's initial state: its first keyframe (in the scene file itself), else qpos0.
  if (s.m->nkey > 0) {
    mj_resetDataKeyframe(s.m, s.d, 0);
  } else {
    mj_resetData(s.m, s.d);
  }
  s.initial_qpos.assign(s.d->qpos, s.d->qpos + s.m->nq);
  s.initial_qvel.assign(s.d->qvel, s.d->qvel + s.m->nv);
  Eigen::VectorXd q0(s.n), dq0 = Eigen::VectorXd::Zero(s.n);
  for (int i = 0; i < s.n; ++i) q0[i] = s.initial_qpos[s.qpos_adr[i]];
  reset(q0, dq0);
}

MujocoPlant::~MujocoPlant() = default;

int MujocoPlant::num_joints() const {
  return impl_->n;
}
const std::vector<std::string>& MujocoPlant::joint_names() const {
  return impl_->joint_names;
}
double MujocoPlant::period() const {
  return impl_->settings.control_period;
}

robot::RobotInterfaceStatus MujocoPlant::read_state(robot::RobotState& state) {
  const Impl& s = *impl_;
  if (state.q.size() != s.n || state.dq.size() != s.n) {
    return robot::RobotInterfaceStatus::kSizeMismatch;
  }
  state.t = s.t_measured;
  state.q = s.q_measured;
  state.dq = s.dq_measured;
  return s.status == PlantStatus::kOk ? robot::RobotInterfaceStatus::kOk
                                      : robot::RobotInterfaceStatus::kDeviceFault;
}

robot::RobotInterfaceStatus MujocoPlant::write_torque(
    double /*t*/, const Eigen::Ref<const Eigen::VectorXd>& tau) {
  const PlantError error = set_torque(tau);
  const PlantStatus status = step();
  if (status != PlantStatus::kOk) return robot::RobotInterfaceStatus::kDeviceFault;
  return error == PlantError::kNone ? robot::RobotInterfaceStatus::kOk
                                    : robot::RobotInterfaceStatus::kRejectedCommand;
}

PlantError MujocoPlant::reset(const Eigen::Ref<const Eigen::VectorXd>& q,
                              const Eigen::Ref<const Eigen::VectorXd>& dq) {
  Impl& s = *impl_;
  if (q.size() != s.n || dq.size() != s.n) return PlantError::kSizeMismatch;
  if (!q.allFinite() || !dq.allFinite()) return PlantError::kNonFinite;
  mj_resetData(s.m, s.d);
  mju_copy(s.d->qpos, s.initial_qpos.data(), s.m->nq);
  mju_copy(s.d->qvel, s.initial_qvel.data(), s.m->nv);
  for (const Grasp& g : s.grasps) s.m->eq_active[g.equality] = 0;
  clear_point_forces();
  s.tau.setZero();
  s.status = PlantStatus::kOk;
  s.warning = -1;
  for (int w = 0; w < mjNWARNING; ++w) s.warning_counts[w] = s.d->warning[w].number;
  s.rng.seed(s.settings.noise.seed);
  s.corrupt_ticks = 0;
  s.frozen_ticks = 0;
  robot::detail::clear_mujoco_message();
  return set_arm_state(q, dq);
}

PlantError MujocoPlant::set_arm_state(const Eigen::Ref<const Eigen::VectorXd>& q,
                                      const Eigen::Ref<const Eigen::VectorXd>& dq) {
  Impl& s = *impl_;
  if (q.size() != s.n || dq.size() != s.n) return PlantError::kSizeMismatch;
  if (!q.allFinite() || !dq.allFinite()) return PlantError::kNonFinite;
  for (int i = 0; i < s.n; ++i) {
    s.d->qpos[s.qpos_adr[i]] = q[i];
    s.d->qvel[s.dof_adr[i]] = dq[i];
  }
  s.kinematics_dirty = true;
  s.refresh_kinematics();
  s.num_contacts = 0;
  s.read_true_state();
  s.measure();
  return PlantError::kNone;
}

PlantError MujocoPlant::set_torque(const Eigen::Ref<const Eigen::VectorXd>& tau) {
  Impl& s = *impl_;
  if (tau.size() != s.n) return PlantError::kSizeMismatch;
  if (!tau.allFinite()) return PlantError::kNonFinite;
  s.tau = tau;
  return PlantError::kNone;
}

PlantStatus MujocoPlant::step() {
  Impl& s = *impl_;
  if (s.status != PlantStatus::kOk) return PlantStatus::kFaulted;
  try {
    for (int k = 0; k < s.settings.substeps; ++k) {
      if (s.kinematics_dirty) s.run_step1();
      s.apply_inputs();
      mj_step2(s.m, s.d);
      s.snapshot_contacts();
      // Bring the kinematics to the new state: queries and the next step read it.
      s.run_step1();
      if (s.warnings_raised()) {
        s.status = PlantStatus::kMujocoWarning;
        break;
      }
    }
  } catch (...) {
    s.status = PlantStatus::kMujocoError;
  }
  s.read_true_state();
  s.measure();
  return s.status;
}

double MujocoPlant::time() const {
  return impl_->d->time;
}
PlantStatus MujocoPlant::last_status() const {
  return impl_->status;
}
int MujocoPlant::last_warning() const {
  return impl_->warning;
}
std::string_view MujocoPlant::last_warning_name() const {
  return impl_->warning < 0 ? std::string_view("none") : kWarningNames[impl_->warning];
}
std::string_view MujocoPlant::last_message() const {
  return robot::detail::last_mujoco_message();
}
const Eigen::VectorXd& MujocoPlant::true_q() const {
  return impl_->q_true;
}
const Eigen::VectorXd& MujocoPlant::true_dq() const {
  return impl_->dq_true;
}

PlantError MujocoPlant::set_payload(const robot::Payload& payload) {
  Impl& s = *impl_;
  if (s.flange_site < 0) return PlantError::kBadId;
  if (robot::validate(payload) != robot::PayloadError::none) return PlantError::kBadPayload;
  s.apply_payload(payload);
  return PlantError::kNone;
}

PlantError MujocoPlant::corrupt_measurement(int index, double value, int ticks) {
  Impl& s = *impl_;
  if (index < 0 || index >= 2 * s.n || ticks < 0) return PlantError::kBadArgument;
  s.corrupt_index = index;
  s.corrupt_value = value;
  s.corrupt_ticks = ticks;
  return PlantError::kNone;
}

PlantError MujocoPlant::freeze_measurement(int ticks) {
  if (ticks < 0) return PlantError::kBadArgument;
  impl_->frozen_ticks = ticks;
  return PlantError::kNone;
}

int MujocoPlant::find_body(std::string_view body) const {
  return mj_name2id(impl_->m, mjOBJ_BODY, std::string(body).c_str());
}

int MujocoPlant::body_id(std::string_view body) const {
  const int id = find_body(body);
  if (id < 0) {
    throw PlantSetupError("scene file '" + impl_->settings.scene_file.string() +
                          "': no body named '" + std::string(body) + "'");
  }
  return id;
}

int MujocoPlant::hand_body() const {
  return impl_->hand;
}

int MujocoPlant::add_point_load(std::string_view site_or_body, const Eigen::Vector3d& offset) {
  Impl& s = *impl_;
  const std::string name(site_or_body);
  PointLoad load;
  const int site = mj_name2id(s.m, mjOBJ_SITE, name.c_str());
  if (site >= 0) {
    load.body = s.m->site_bodyid[site];
    const Eigen::Quaterniond q(s.m->site_quat[4 * site], s.m->site_quat[4 * site + 1],
                               s.m->site_quat[4 * site + 2], s.m->site_quat[4 * site + 3]);
    load.p_B =
        Eigen::Map<const Eigen::Vector3d>(s.m->site_pos + 3 * site) + q.normalized() * offset;
  } else {
    load.body = body_id(name);
    load.p_B = offset;
  }
  if (static_cast<int>(s.loads.size()) >= s.settings.max_point_loads) {
    throw PlantSetupError("MujocoPlant::add_point_load('" + name + "'): more than " +
                          std::to_string(s.settings.max_point_loads) +
                          " point loads (PlantSettings.max_point_loads)");
  }
  s.loads.push_back(load);
  return static_cast<int>(s.loads.size()) - 1;
}

int MujocoPlant::add_point_load_at(int body, const Eigen::Vector3d& p_W) {
  Impl& s = *impl_;
  if (body < 0 || body >= s.m->nbody) {
    throw PlantSetupError("MujocoPlant::add_point_load_at: no body with id " +
                          std::to_string(body));
  }
  const Eigen::Map<const Eigen::Matrix<double, 3, 3, Eigen::RowMajor>> R(s.d->xmat + 9 * body);
  const Eigen::Vector3d p_B =
      R.transpose() * (p_W - Eigen::Map<const Eigen::Vector3d>(s.d->xpos + 3 * body));
  const char* name = mj_id2name(s.m, mjOBJ_BODY, body);
  return add_point_load(name ? name : "", p_B);
}

PlantError MujocoPlant::set_point_force(int point, const Eigen::Vector3d& force_W,
                                        const Eigen::Vector3d& torque_W) {
  Impl& s = *impl_;
  if (point < 0 || point >= static_cast<int>(s.loads.size())) return PlantError::kBadId;
  if (!force_W.allFinite() || !torque_W.allFinite()) return PlantError::kNonFinite;
  s.loads[point].force_W = force_W;
  s.loads[point].torque_W = torque_W;
  return PlantError::kNone;
}

void MujocoPlant::clear_point_forces() {
  for (PointLoad& load : impl_->loads) {
    load.force_W.setZero();
    load.torque_W.setZero();
  }
}

Eigen::Vector3d MujocoPlant::point_position(int point) const {
  const Impl& s = *impl_;
  if (point < 0 || point >= static_cast<int>(s.loads.size())) return Eigen::Vector3d::Zero();
  return to_W(s.d, s.loads[point].body, s.loads[point].p_B);
}

Eigen::Vector3d MujocoPlant::point_velocity(int point) const {
  const Impl& s = *impl_;
  if (point < 0 || point >= static_cast<int>(s.loads.size())) return Eigen::Vector3d::Zero();
  const PointLoad& load = s.loads[point];
  return velocity_of(s.m, s.d, load.body, to_W(s.d, load.body, load.p_B));
}

int MujocoPlant::find_grasp(std::string_view object) const {
  const Impl& s = *impl_;
  const int body = find_body(object);
  for (std::size_t g = 0; g < s.grasps.size(); ++g) {
    if (s.grasps[g].object == body) return static_cast<int>(g);
  }
  return -1;
}

int MujocoPlant::grasp_id(std::string_view object) const {
  const int g = find_grasp(object);
  if (g < 0) {
    throw PlantSetupError("scene file '" + impl_->settings.scene_file.string() +
                          "': no weld equality between body '" + impl_->settings.hand_body +
                          "' and body '" + std::string(object) + "' to grasp it with");
  }
  return g;
}

PlantError MujocoPlant::attach(int grasp) {
  Impl& s = *impl_;
  if (grasp < 0 || grasp >= static_cast<int>(s.grasps.size())) return PlantError::kBadId;
  const int e = s.grasps[grasp].equality;
  const int b1 = s.m->eq_obj1id[e], b2 = s.m->eq_obj2id[e];
  if (s.kinematics_dirty) s.refresh_kinematics();
  // MuJoCo 2.2.2 weld data: anchor (3), then relpose = pose of body2 in body1's frame (3 + 4),
  // then torquescale. Set relpose to the current relative pose so that nothing jumps.
  mjtNum* data = s.m->eq_data + mjNEQDATA * e;
  mjtNum dp[3], q1_inv[4];
  mju_sub3(dp, s.d->xpos + 3 * b2, s.d->xpos + 3 * b1);
  mju_rotVecMatT(data + 3, dp, s.d->xmat + 9 * b1);
  mju_negQuat(q1_inv, s.d->xquat + 4 * b1);
  mju_mulQuat(data + 6, q1_inv, s.d->xquat + 4 * b2);
  s.m->eq_active[e] = 1;
  s.kinematics_dirty = true;  // the constraint rows are built in the position stage
  return PlantError::kNone;
}

PlantError MujocoPlant::release(int grasp) {
  Impl& s = *impl_;
  if (grasp < 0 || grasp >= static_cast<int>(s.grasps.size())) return PlantError::kBadId;
  s.m->eq_active[s.grasps[grasp].equality] = 0;
  s.kinematics_dirty = true;
  return PlantError::kNone;
}

bool MujocoPlant::attached(int grasp) const {
  const Impl& s = *impl_;
  if (grasp < 0 || grasp >= static_cast<int>(s.grasps.size())) return false;
  return s.m->eq_active[s.grasps[grasp].equality] != 0;
}

Eigen::Isometry3d MujocoPlant::body_pose(int body) const {
  const Impl& s = *impl_;
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  if (body < 0 || body >= s.m->nbody) return X;
  X.linear() = Eigen::Map<const Eigen::Matrix<double, 3, 3, Eigen::RowMajor>>(s.d->xmat + 9 * body);
  X.translation() = Eigen::Map<const Eigen::Vector3d>(s.d->xpos + 3 * body);
  return X;
}

PlantError MujocoPlant::set_free_body_pose(int body, const Eigen::Isometry3d& X_W) {
  Impl& s = *impl_;
  if (body < 0 || body >= s.m->nbody || s.m->body_jntnum[body] != 1) return PlantError::kBadId;
  const int j = s.m->body_jntadr[body];
  if (s.m->jnt_type[j] != mjJNT_FREE) return PlantError::kBadId;
  if (!X_W.matrix().allFinite()) return PlantError::kNonFinite;
  const Eigen::Quaterniond q(X_W.linear());
  mjtNum* qpos = s.d->qpos + s.m->jnt_qposadr[j];
  for (int k = 0; k < 3; ++k) qpos[k] = X_W.translation()[k];
  qpos[3] = q.w();
  qpos[4] = q.x();
  qpos[5] = q.y();
  qpos[6] = q.z();
  mju_zero(s.d->qvel + s.m->jnt_dofadr[j], 6);
  s.kinematics_dirty = true;
  s.refresh_kinematics();
  return PlantError::kNone;
}

Eigen::Vector3d MujocoPlant::body_velocity(int body) const {
  const Impl& s = *impl_;
  if (body < 0 || body >= s.m->nbody) return Eigen::Vector3d::Zero();
  return velocity_of(s.m, s.d, body, Eigen::Map<const Eigen::Vector3d>(s.d->xpos + 3 * body));
}

double MujocoPlant::body_mass(int body) const {
  const Impl& s = *impl_;
  if (body < 0 || body >= s.m->nbody) return 0.0;
  return s.m->body_mass[body];
}

int MujocoPlant::num_contacts() const {
  return impl_->num_contacts;
}

ContactInfo MujocoPlant::contact(int i) const {
  const Impl& s = *impl_;
  if (i < 0 || i >= s.num_contacts) return {};
  return s.contacts[i];
}

double MujocoPlant::contact_normal_force(int body_a, int body_b, bool whole_subtrees) const {
  const Impl& s = *impl_;
  auto matches = [&](int body, int wanted) {
    return body == wanted || (whole_subtrees && wanted > 0 && s.m->body_rootid[body] == wanted);
  };
  double total = 0.0;
  for (int i = 0; i < s.num_contacts; ++i) {
    const ContactInfo& c = s.contacts[i];
    if ((matches(c.body1, body_a) && matches(c.body2, body_b)) ||
        (matches(c.body1, body_b) && matches(c.body2, body_a))) {
      total += c.normal_force;
    }
  }
  return total;
}

int MujocoPlant::root_body(int body) const {
  const Impl& s = *impl_;
  if (body < 0 || body >= s.m->nbody) return -1;
  return s.m->body_rootid[body];
}

std::optional<GeomBox> MujocoPlant::find_geom(std::string_view geom) const {
  const Impl& s = *impl_;
  const int id = mj_name2id(s.m, mjOBJ_GEOM, std::string(geom).c_str());
  if (id < 0) return std::nullopt;
  GeomBox box;
  box.center = Eigen::Map<const Eigen::Vector3d>(s.d->geom_xpos + 3 * id);
  box.half_size = Eigen::Map<const Eigen::Vector3d>(s.m->geom_size + 3 * id);
  return box;
}

void MujocoPlant::enable_true_gravity() {
  Impl& s = *impl_;
  if (s.gravity_data != nullptr) return;
  s.gravity_data = mj_makeData(s.m);
  if (s.gravity_data == nullptr) throw PlantSetupError("true gravity: MuJoCo could not make data");
  s.gravity_bias.assign(static_cast<std::size_t>(s.m->nv), 0.0);
}

PlantError MujocoPlant::true_gravity(Eigen::Ref<Eigen::VectorXd> g) const {
  Impl& s = *impl_;
  if (s.gravity_data == nullptr || g.size() != s.n) return PlantError::kBadArgument;
  // At rest (q̇ = 0) the bias forces of the recursive Newton-Euler pass are gravity alone.
  mjData* data = s.gravity_data;
  mju_copy(data->qpos, s.d->qpos, s.m->nq);
  mju_zero(data->qvel, s.m->nv);
  mj_kinematics(s.m, data);
  mj_comPos(s.m, data);
  mj_comVel(s.m, data);
  mj_rne(s.m, data, 0, s.gravity_bias.data());
  for (int i = 0; i < s.n; ++i) g(i) = s.gravity_bias[static_cast<std::size_t>(s.dof_adr[i])];
  return PlantError::kNone;
}

Eigen::Map<const Eigen::VectorXd> MujocoPlant::scene_qpos() const {
  return Eigen::Map<const Eigen::VectorXd>(impl_->d->qpos, impl_->m->nq);
}

const mjModel_* MujocoPlant::mj_model() const {
  return impl_->m;
}
const mjData_* MujocoPlant::mj_data() const {
  return impl_->d;
}

}  // namespace ahqp::sim
