// RobotModel: loads a robot folder (robot.yaml), or an MJCF/URDF file through MuJoCo and the
// limits file beside it.
#include "mujoco_error_handlers.hpp"
#include "robot_model_impl.hpp"
#include "urdf_check.hpp"
#include "urdf_limits.hpp"

#include <ahqp/robot/limits_file.hpp>
#include <ahqp/robot/robot_description.hpp>

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <string>

namespace ahqp::robot {
namespace {

std::string name_or_empty(const mjModel* m, int type, int id) {
  const char* name = mj_id2name(m, type, id);
  return name != nullptr ? std::string(name) : std::string();
}

// MuJoCo's messages span lines; errors here are one line.
std::string mujoco_message(std::string text) {
  while (!text.empty() && (text.back() == '\n' || text.back() == ' ')) text.pop_back();
  for (char& c : text) {
    if (c == '\n') c = ' ';
  }
  return text;
}

MjModelPtr load_mujoco_model(const std::filesystem::path& file) {
  if (!std::filesystem::is_regular_file(file)) {
    throw ModelError(file.string() + ": model file not found");
  }
  check_if_urdf(file);  // urdfdom first: MuJoCo crashes on some invalid URDF
  std::array<char, 1024> error{};
  MjModelPtr model;
  try {
    model.reset(mj_loadXML(file.string().c_str(), nullptr, error.data(), error.size()));
  } catch (const detail::MujocoAbort& e) {
    throw ModelError(file.string() + ": MuJoCo error: " + mujoco_message(e.what()));
  }
  if (!model)
    throw ModelError(file.string() + ": MuJoCo could not load it: " + mujoco_message(error.data()));
  if (error[0] != '\0')
    throw ModelError(file.string() + ": MuJoCo warning: " + mujoco_message(error.data()));
  return model;
}

// The controlled joints: those the limits file names, else every hinge/slide joint in order.
void select_joints(RobotModelImpl& impl, const LimitsFile& limits_file) {
  const mjModel* m = impl.mj_model.get();
  const std::string model_file = impl.file.string();
  for (int j = 0; j < m->njnt; ++j) {
    if (m->jnt_type[j] == mjJNT_FREE || m->jnt_type[j] == mjJNT_BALL) {
      throw ModelError(model_file + ": joint '" + name_or_empty(m, mjOBJ_JOINT, j) +
                       "' is a free or ball joint; only fixed-base arms of hinge/slide joints "
                       "are supported");
    }
  }
  if (!limits_file.joints.empty()) {
    for (const std::string& name : limits_file.joints) {
      const int id = mj_name2id(m, mjOBJ_JOINT, name.c_str());
      if (id < 0) {
        throw ModelError(limits_file.file.string() + ": joint '" + name + "' is not in " +
                         model_file);
      }
      impl.joint_ids.push_back(id);
    }
  } else {
    for (int j = 0; j < m->njnt; ++j) impl.joint_ids.push_back(j);
  }
  const auto n = static_cast<Eigen::Index>(impl.joint_ids.size());
  const Eigen::Index listed =
      std::max(limits_file.limits.dq_max.size(), limits_file.limits.ddq_max.size());
  if (n != listed) {
    throw ModelError("joint count mismatch: " + model_file + " has " + std::to_string(n) +
                     " hinge/slide joints, " + limits_file.file.string() + " has limits for " +
                     std::to_string(listed));
  }
  impl.limits = limits_file.limits;
  impl.limits.q_min.resize(n);
  impl.limits.q_max.resize(n);
  impl.home.resize(n);
  impl.joint_damping.resize(n);
  const int home_key = mj_name2id(m, mjOBJ_KEY, "home");
  constexpr double kInf = std::numeric_limits<double>::infinity();
  for (Eigen::Index i = 0; i < n; ++i) {
    const int j = impl.joint_ids[static_cast<std::size_t>(i)];
    impl.joint_names.push_back(name_or_empty(m, mjOBJ_JOINT, j));
    impl.qpos_adr.push_back(m->jnt_qposadr[j]);
    impl.dof_adr.push_back(m->jnt_dofadr[j]);
    impl.joint_damping(i) = m->dof_damping[m->jnt_dofadr[j]];
    const bool limited = m->jnt_limited[j] != 0;
    impl.limits.q_min(i) = limited ? m->jnt_range[2 * j] : -kInf;
    impl.limits.q_max(i) = limited ? m->jnt_range[2 * j + 1] : kInf;
    impl.home(i) = home_key >= 0 ? m->key_qpos[home_key * m->nq + m->jnt_qposadr[j]]
                                 : std::clamp(0.0, impl.limits.q_min(i), impl.limits.q_max(i));
  }
}

void collect_frames(RobotModelImpl& impl, const LimitsFile& limits_file) {
  // robot.yaml's frames when it names them, else the limits file's (default "tcp", "flange").
  RobotDescription& d = impl.description;
  const bool own_flange = !d.flange_frame.empty(), own_tool = !d.tool_frame.empty();
  const std::string flange_name = own_flange ? d.flange_frame : limits_file.flange_frame;
  const std::string tool_name = own_tool ? d.tool_frame : limits_file.tool_frame;
  const auto where = [&](bool own, const char* key, const char* limits_key) {
    return own ? d.file.string() + ": frames." + key
               : limits_file.file.string() + ": " + limits_key;
  };
  const mjModel* m = impl.mj_model.get();
  for (int s = 0; s < m->nsite; ++s) impl.frame_names.push_back(name_or_empty(m, mjOBJ_SITE, s));
  for (int b = 0; b < m->nbody; ++b) impl.frame_names.push_back(name_or_empty(m, mjOBJ_BODY, b));
  const auto find = [&](const std::string& name) {
    const auto it = std::find(impl.frame_names.begin(), impl.frame_names.end(), name);
    return it == impl.frame_names.end() || name.empty()
               ? -1
               : static_cast<int>(it - impl.frame_names.begin());
  };
  // The last controlled joint's body stands in for a missing flange (e.g. a plain URDF).
  const int last_body = m->jnt_bodyid[impl.joint_ids.back()];
  impl.flange_frame = find(flange_name);
  if (impl.flange_frame < 0) {
    if (flange_name != "flange") {
      throw ModelError(where(own_flange, "flange", "flange_frame") + " '" + flange_name +
                       "' is neither a site nor a body of " + impl.file.string());
    }
    impl.flange_frame = m->nsite + last_body;
  }
  impl.tool_frame = find(tool_name);
  if (impl.tool_frame < 0) {
    if (tool_name != "tcp") {
      throw ModelError(where(own_tool, "tool", "tool_frame") + " '" + tool_name +
                       "' is neither a site nor a body of " + impl.file.string());
    }
    impl.tool_frame = impl.flange_frame;
  }
  impl.payload_body = impl.body_of(impl.flange_frame);
  impl.X_BF.setIdentity();
  if (impl.flange_frame < m->nsite) {
    const int s = impl.flange_frame;
    const Eigen::Quaterniond q(m->site_quat[4 * s], m->site_quat[4 * s + 1],
                               m->site_quat[4 * s + 2], m->site_quat[4 * s + 3]);
    impl.X_BF.linear() = q.normalized().toRotationMatrix();
    impl.X_BF.translation() =
        Eigen::Vector3d(m->site_pos[3 * s], m->site_pos[3 * s + 1], m->site_pos[3 * s + 2]);
  }
}

// The robot.yaml's per-joint items, checked against the n controlled joints: home, gains,
// friction, armature (written into the model, so that H(q) carries it).
void apply_description(RobotModelImpl& impl) {
  RobotDescription& d = impl.description;
  const auto n = static_cast<Eigen::Index>(impl.joint_ids.size());
  const std::string file = d.file.string();
  const auto check = [&](const Eigen::VectorXd& v, const char* key) {
    if (v.size() != 0 && v.size() != n) {
      throw ModelError(file + ": '" + key + "' has " + std::to_string(v.size()) +
                       " entries, the model " + impl.file.string() + " has " + std::to_string(n) +
                       " controlled joints");
    }
  };
  check(d.stiffness, "gains.stiffness");
  check(d.damping, "gains.damping");
  check(d.friction.phi1, "friction.phi1");
  check(d.armature, "armature");
  if (d.home) {
    check(*d.home, "home");
    for (Eigen::Index i = 0; i < n; ++i) {
      if ((*d.home)(i) < impl.limits.q_min(i) || (*d.home)(i) > impl.limits.q_max(i)) {
        throw ModelError(file + ": 'home[" + std::to_string(i) + "]' = " +
                         std::to_string((*d.home)(i)) + " is outside the range of joint '" +
                         impl.joint_names[static_cast<std::size_t>(i)] + "'");
      }
    }
    impl.home = *d.home;
  }
  mjModel* m = impl.mj_model.get();
  if (d.armature.size() == n) {
    for (Eigen::Index i = 0; i < n; ++i) {
      m->dof_armature[impl.dof_adr[static_cast<std::size_t>(i)]] = d.armature(i);
    }
  } else if (impl.file.extension() == ".urdf") {
    bool any = false;
    for (Eigen::Index i = 0; i < n; ++i) {
      any = any || m->dof_armature[impl.dof_adr[static_cast<std::size_t>(i)]] > 0.0;
    }
    if (!any) {
      impl.warnings.push_back(
          impl.file.string() +
          ": a URDF carries no armature (reflected motor inertia), so H(q) has none and light "
          "distal joints make a 1 kHz impedance loop stiff to integrate; give 'armature' (kg·m² "
          "per joint) in the robot folder's robot.yaml");
    }
  }
}

}  // namespace

RobotModel RobotModel::load(const std::filesystem::path& path,
                            const std::filesystem::path& limits_file) {
  detail::install_mujoco_handlers();
  auto impl = std::make_unique<RobotModelImpl>();
  const std::filesystem::path description_file = find_robot_description(path);
  if (!description_file.empty()) {
    impl->description = read_robot_description(description_file);
  }
  // A model file named directly wins over the folder's `model` (e.g. a variant in the folder).
  const bool named_model = description_file.empty() ||
                           (description_file != path && !std::filesystem::is_directory(path));
  impl->description.model_file = named_model ? path : impl->description.model_file;
  const std::filesystem::path& model_file = impl->description.model_file;
  impl->file = model_file;
  impl->mj_model = load_mujoco_model(model_file);
  const bool urdf = model_file.extension() == ".urdf";
  std::filesystem::path limits_path = limits_file;
  if (limits_path.empty()) limits_path = impl->description.limits_file;
  if (limits_path.empty()) limits_path = model_file.parent_path() / "limits.yaml";
  LimitsFile limits = read_limits_file(limits_path);
  impl->limits_file = limits_path;
  const mjModel* m = impl->mj_model.get();
  impl->name =
      m->nnames > 0 && m->names[0] != '\0' ? std::string(m->names) : model_file.stem().string();
  select_joints(*impl, limits);
  if (urdf) apply_urdf_limits(model_file, *impl);
  for (const auto* key : {"dq_max", "tau_max"}) {
    const Eigen::VectorXd& v = key[0] == 'd' ? impl->limits.dq_max : impl->limits.tau_max;
    if (v.size() != impl->limits.ddq_max.size()) {
      throw ModelError(limits_path.string() + ": missing key '" + key + "' (a list of numbers)");
    }
  }
  apply_description(*impl);
  collect_frames(*impl, limits);
  return RobotModel(std::move(impl));
}

RobotModel::RobotModel(std::unique_ptr<RobotModelImpl> impl) : impl_(std::move(impl)) {}
RobotModel::RobotModel(RobotModel&&) noexcept = default;
RobotModel& RobotModel::operator=(RobotModel&&) noexcept = default;
RobotModel::~RobotModel() = default;

const std::string& RobotModel::name() const {
  return impl_->name;
}
int RobotModel::num_joints() const {
  return static_cast<int>(impl_->joint_ids.size());
}
const std::vector<std::string>& RobotModel::joint_names() const {
  return impl_->joint_names;
}
const JointLimits& RobotModel::limits() const {
  return impl_->limits;
}
const Eigen::VectorXd& RobotModel::home() const {
  return impl_->home;
}

const Eigen::VectorXd& RobotModel::joint_damping() const {
  return impl_->joint_damping;
}
const RobotDescription& RobotModel::description() const {
  return impl_->description;
}
const std::vector<std::string>& RobotModel::warnings() const {
  return impl_->warnings;
}
Eigen::VectorXd RobotModel::joint_armature() const {
  Eigen::VectorXd armature(num_joints());
  for (int i = 0; i < num_joints(); ++i) {
    armature(i) = impl_->mj_model->dof_armature[impl_->dof_adr[static_cast<std::size_t>(i)]];
  }
  return armature;
}
const std::filesystem::path& RobotModel::file() const {
  return impl_->file;
}

int RobotModel::find_frame(std::string_view name) const {
  if (name.empty()) return -1;
  const auto& names = impl_->frame_names;
  const auto it = std::find(names.begin(), names.end(), name);
  return it == names.end() ? -1 : static_cast<int>(it - names.begin());
}

int RobotModel::frame_id(std::string_view name) const {
  const int id = find_frame(name);
  if (id < 0) {
    throw ModelError(impl_->file.string() + ": unknown frame '" + std::string(name) +
                     "' (neither a site nor a body)");
  }
  return id;
}

const std::string& RobotModel::frame_name(int frame) const {
  return impl_->frame_names.at(static_cast<std::size_t>(frame));
}
RobotModel::JointBody RobotModel::joint_body(int i) const {
  const RobotModelImpl& mi = *impl_;
  const mjModel* m = mi.mj_model.get();
  const int body = m->jnt_bodyid[mi.joint_ids.at(static_cast<std::size_t>(i))];
  JointBody out;
  out.frame = mi.num_sites() + body;
  out.mass = m->body_subtreemass[body];
  if (static_cast<std::size_t>(i) + 1 < mi.joint_ids.size()) {
    const int next = m->jnt_bodyid[mi.joint_ids[static_cast<std::size_t>(i) + 1]];
    if (next != body) out.mass -= m->body_subtreemass[next];
  }
  out.com = Eigen::Map<const Eigen::Vector3d>(m->body_ipos + 3 * body);
  const int joint = mi.joint_ids[static_cast<std::size_t>(i)];
  out.axis = Eigen::Map<const Eigen::Vector3d>(m->jnt_axis + 3 * joint).normalized();
  return out;
}

int RobotModel::num_frames() const {
  return static_cast<int>(impl_->frame_names.size());
}
int RobotModel::tool_frame() const {
  return impl_->tool_frame;
}
int RobotModel::flange_frame() const {
  return impl_->flange_frame;
}

}  // namespace ahqp::robot
