// The simulated Panda behind `ahqp franka-sim`. One thread: each millisecond it reads the TCP
// command port, sends the robot state over UDP, waits for the client's command of that state,
// applies the controller the running motion asks for (external torque + gravity, or the internal
// joint impedance behind a joint motion generator) and the robot's reflexes, and steps the plant.
// The message layouts are libfranka's research_interface headers (common/), the protocol itself.
#include <ahqp/franka/fci_sim.hpp>
#include <ahqp/robot/robot_model.hpp>
#include <ahqp/scenario/scene_setup.hpp>
#include <ahqp/sim/force_impulse.hpp>
#include <ahqp/sim/human_hand.hpp>
#include <ahqp/sim/mujoco_plant.hpp>

#include <research_interface/robot/error.h>
#include <research_interface/robot/rbk_types.h>
#include <research_interface/robot/service_types.h>

#include <arpa/inet.h>
#include <fcntl.h>
#include <netinet/in.h>
#include <netinet/tcp.h>
#include <poll.h>
#include <sys/socket.h>
#include <unistd.h>

#include <nlohmann/json.hpp>

#include <algorithm>
#include <array>
#include <cerrno>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <limits>
#include <optional>
#include <stdexcept>
#include <thread>

namespace ahqp::franka {
namespace {

namespace ri = research_interface::robot;
using Clock = std::chrono::steady_clock;
using Vector7 = Eigen::Matrix<double, 7, 1>;

constexpr double kDt = 1e-3;
// The robot's torque-rate limit on the external controller's command (N·m/s), libfranka's
// kMaxTorqueRate without its margin (rate_limiting.h).
constexpr double kTorqueRateLimit = 1000.0;
// Joint motion generator limits (rad/s, rad/s², rad/s³): libfranka 0.9.2's rate_limiting.h values
// without their safety margins (the robot's own limits; the client's limitRate stays inside them).
constexpr std::array<double, 7> kDqMax{2.175, 2.175, 2.175, 2.175, 2.61, 2.61, 2.61};
constexpr std::array<double, 7> kDdqMax{15.0, 7.5, 10.0, 12.5, 15.0, 20.0, 20.0};
constexpr std::array<double, 7> kDddqMax{7500.0, 3750.0, 5000.0, 6250.0, 7500.0, 10000.0, 10000.0};
// The checks are against the documented limits themselves (Franka's "Limits for Panda",
// ../shared/reference/panda-parameters.md table 2); libfranka's limitRate keeps its commands
// kLimitEps = 1e-3 inside them. This factor only absorbs the round-off of finite differences.
constexpr double kLimitTolerance = 1.0 + 1e-9;
// The robot's joint impedance before any setJointImpedance (N·m/rad), libfranka's examples' value.
constexpr std::array<double, 7> kDefaultJointStiffness{3000, 3000, 3000, 2500, 2500, 2000, 2000};

std::string errno_text() {
  return std::strerror(errno);
}

class Socket {
 public:
  Socket() = default;
  explicit Socket(int fd) : fd_(fd) {}
  Socket(Socket&& other) noexcept : fd_(std::exchange(other.fd_, -1)) {}
  Socket& operator=(Socket&& other) noexcept {
    if (this != &other) {
      close();
      fd_ = std::exchange(other.fd_, -1);
    }
    return *this;
  }
  ~Socket() { close(); }
  void close() {
    if (fd_ >= 0) ::close(fd_);
    fd_ = -1;
  }
  int fd() const { return fd_; }

 private:
  int fd_ = -1;
};

sockaddr_in ipv4(const std::string& address, std::uint16_t port) {
  sockaddr_in a{};
  a.sin_family = AF_INET;
  a.sin_port = htons(port);
  if (inet_pton(AF_INET, address.c_str(), &a.sin_addr) != 1) {
    throw std::runtime_error("franka-sim: --address '" + address +
                             "' is not an IPv4 address (e.g. 127.0.0.1)");
  }
  return a;
}

// Which of the 41 robot errors (research_interface's Error order, as franka::Errors prints them).
std::string error_name(ri::Error e) {
  switch (e) {
    case ri::Error::kJointPositionLimitsViolation:
      return "joint_position_limits_violation";
    case ri::Error::kJointVelocityViolation:
      return "joint_velocity_violation";
    case ri::Error::kJointReflex:
      return "joint_reflex";
    case ri::Error::kCartesianReflex:
      return "cartesian_reflex";
    case ri::Error::kJointPositionMotionGeneratorStartPoseInvalid:
      return "joint_position_motion_generator_start_pose_invalid";
    case ri::Error::kJointMotionGeneratorPositionLimitsViolation:
      return "joint_motion_generator_position_limits_violation";
    case ri::Error::kJointMotionGeneratorVelocityLimitsViolation:
      return "joint_motion_generator_velocity_limits_violation";
    case ri::Error::kJointMotionGeneratorVelocityDiscontinuity:
      return "joint_motion_generator_velocity_discontinuity";
    case ri::Error::kJointMotionGeneratorAccelerationDiscontinuity:
      return "joint_motion_generator_acceleration_discontinuity";
    case ri::Error::kCommunicationConstraintsViolation:
      return "communication_constraints_violation";
    case ri::Error::kControllerTorqueDiscontinuity:
      return "controller_torque_discontinuity";
    case ri::Error::kTauJRangeViolation:
      return "tau_j_range_violation";
    case ri::Error::kInstabilityDetection:
      return "instability_detected";
    default:
      return "error_" + std::to_string(static_cast<int>(e));
  }
}

template <std::size_t N>
std::array<double, N> to_array(const Eigen::Ref<const Eigen::VectorXd>& v) {
  std::array<double, N> a{};
  for (std::size_t i = 0; i < N; ++i) a[i] = v(static_cast<Eigen::Index>(i));
  return a;
}

std::array<double, 16> column_major(const Eigen::Isometry3d& X) {
  std::array<double, 16> a{};
  Eigen::Map<Eigen::Matrix4d>(a.data()) = X.matrix();
  return a;
}

bool all_finite(const double* v, std::size_t n) {
  for (std::size_t i = 0; i < n; ++i)
    if (!std::isfinite(v[i])) return false;
  return true;
}

struct CollisionThresholds {
  std::array<double, 7> lower_torque, upper_torque;  // nominal (N·m)
  std::array<double, 7> lower_torque_acc, upper_torque_acc;
  std::array<double, 6> lower_force, upper_force;  // nominal (N, N·m)
  std::array<double, 6> lower_force_acc, upper_force_acc;
};

// The robot's default collision thresholds before any setCollisionBehavior: libfranka's examples'
// setDefaultBehavior values (examples_common.cpp).
CollisionThresholds default_thresholds() {
  CollisionThresholds c;
  c.lower_torque.fill(10.0);
  c.upper_torque.fill(10.0);
  c.lower_torque_acc.fill(20.0);
  c.upper_torque_acc.fill(20.0);
  c.lower_force.fill(10.0);
  c.upper_force.fill(10.0);
  c.lower_force_acc.fill(20.0);
  c.upper_force_acc.fill(20.0);
  return c;
}

class Simulator {
 public:
  Simulator(const scenario::Scenario& scenario, const FciSimSettings& settings)
      : scenario_(scenario),
        settings_(settings),
        model_(load_model(scenario)),
        data_(model_),
        plant_(make_plant(scenario, model_)),
        pushes_(scenario.disturbances) {
    if (model_.num_joints() != 7) {
      throw std::runtime_error(scenario.file.string() + ": robot.model has " +
                               std::to_string(model_.num_joints()) +
                               " joints; the FCI protocol carries a 7-joint arm");
    }
    if (scenario.human) hand_.emplace(*scenario.human);
    tool_ = plant_.add_point_load(scenario.tool_point);
    for (const scenario::GraspEvent& g : scenario.grasps)
      grasp_ids_.push_back(plant_.grasp_id(g.object));
    Eigen::VectorXd q0 = model_.home();
    if (scenario.initial_q) q0 = *scenario.initial_q;
    plant_.reset(q0, Eigen::VectorXd::Zero(7));
    scenario::place_seeded_items(plant_, scenario, scenario.seed);  // as the in-process runner
    // An object grasped at t = 0 is in the hand from the start (it would fall while the robot
    // waits for the client's first torque command).
    while (next_grasp_ < scenario.grasps.size() && scenario.grasps[next_grasp_].t <= 0.5 * kDt) {
      if (scenario.grasps[next_grasp_].attach) plant_.attach(grasp_ids_[next_grasp_]);
      ++next_grasp_;
    }
    measured_.resize(7);
    plant_.read_state(measured_);
    q_hold_ = measured_.q;
    q_d_ = measured_.q;
    K_theta_ = Eigen::Map<const Vector7>(kDefaultJointStiffness.data());
    thresholds_ = default_thresholds();
    J_.setZero(6, 7);
    log_.reserve(1 << 16);
  }

  FciSimReport serve();

 private:
  static robot::RobotModel load_model(const scenario::Scenario& s) {
    try {
      return robot::RobotModel::load(s.robot_model, s.robot_limits);
    } catch (const std::exception& e) {
      throw std::runtime_error(s.file.string() + ": robot.model: " + e.what());
    }
  }
  static sim::MujocoPlant make_plant(const scenario::Scenario& s, const robot::RobotModel& model) {
    sim::PlantSettings p = s.plant;
    p.arm_joints = model.joint_names();
    p.noise.seed = s.seed;
    p.perturbation.link_mass_seed = s.seed;
    try {
      return sim::MujocoPlant(p);
    } catch (const std::exception& e) {
      throw std::runtime_error(s.file.string() + ": plant: " + e.what());
    }
  }

  // --- network ---------------------------------------------------------------------------
  void listen_and_accept();
  bool read_tcp();  // false when the client closed the connection
  void handle_message(const std::vector<std::uint8_t>& message);
  template <typename T, typename... Args>
  void respond(std::uint32_t command_id, Args&&... args) {
    using Message = typename T::template Message<typename T::Response>;
    Message message(typename T::Header(T::kCommand, command_id, sizeof(Message)),
                    typename T::Response(std::forward<Args>(args)...));
    send_tcp(&message, sizeof(message));
  }
  template <typename T>
  typename T::Request request(const std::vector<std::uint8_t>& message) const {
    using Message = typename T::template Message<typename T::Request>;
    if (message.size() < sizeof(Message)) {
      throw std::runtime_error("franka-sim: a " + std::to_string(static_cast<int>(T::kCommand)) +
                               " request of " + std::to_string(message.size()) +
                               " bytes, expected " + std::to_string(sizeof(Message)));
    }
    Message m;
    std::memcpy(&m, message.data(), sizeof(Message));
    return m.getInstance();
  }
  void send_tcp(const void* data, std::size_t size);
  void send_state(bool corrupt);
  // Waits until `deadline` for the command answering state message_id_; true when one came.
  bool receive_command(Clock::time_point deadline, ri::RobotCommand& command);

  // --- the robot ---------------------------------------------------------------------------
  void start_move(std::uint32_t id, const ri::Move::Request& r);
  void stop_motion(ri::Move::Status status);
  void reflex(ri::Error error);
  void control_step(const ri::RobotCommand* command);
  void check_reflexes();
  bool setter_allowed() const { return robot_mode_ == ri::RobotMode::kIdle; }

  void write_outputs(const FciSimReport& report) const;

  const scenario::Scenario& scenario_;
  FciSimSettings settings_;
  robot::RobotModel model_;
  robot::RobotData data_;
  sim::MujocoPlant plant_;
  std::optional<sim::HumanHand> hand_;
  sim::DisturbanceSchedule pushes_;
  int tool_ = -1;
  std::vector<int> grasp_ids_;
  std::size_t next_grasp_ = 0;

  Socket listener_, tcp_, udp_;
  sockaddr_in client_udp_{};
  bool connected_ = false;
  std::vector<std::uint8_t> tcp_buffer_;

  // Robot state.
  std::uint64_t message_id_ = 0;
  ri::RobotMode robot_mode_ = ri::RobotMode::kIdle;
  ri::MotionGeneratorMode motion_mode_ = ri::MotionGeneratorMode::kIdle;
  ri::ControllerMode controller_mode_ = ri::ControllerMode::kJointImpedance;
  std::uint32_t move_id_ = 0;
  bool first_command_seen_ = false;  // of the running motion
  std::array<bool, 41> errors_{};
  std::array<bool, 41> reflex_reason_{};
  // Which joints / Cartesian components exceeded their collision threshold; they stay set until
  // an error recovery (libfranka's RobotState::joint_collision, cartesian_collision).
  std::array<bool, 7> joint_collision_{};
  std::array<bool, 6> cartesian_collision_{};
  Vector7 start_excess_ = Vector7::Zero();  // how far each joint was beyond its range at Move
  robot::RobotState measured_;
  Eigen::VectorXd q_hold_;  // idle / after a reflex: the robot holds this position
  Vector7 q_d_ = Vector7::Zero(), dq_d_ = Vector7::Zero(), ddq_d_ = Vector7::Zero();
  Vector7 tau_J_d_ = Vector7::Zero(), tau_J_ = Vector7::Zero(), dtau_J_ = Vector7::Zero();
  Vector7 tau_ext_ = Vector7::Zero();
  Eigen::Matrix<double, 6, 1> F_ext_ = Eigen::Matrix<double, 6, 1>::Zero();
  Vector7 K_theta_;
  CollisionThresholds thresholds_;
  robot::Payload load_;
  std::array<double, 16> NE_T_EE_{1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1};
  std::array<double, 16> EE_T_K_{1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1};
  Eigen::MatrixXd J_;
  std::array<bool, 100> success_window_{};
  int success_index_ = 0, success_count_ = 0;
  long missed_in_row_ = 0;

  // The scenario clock: starts at the first command of the first torque-control motion.
  bool scenario_started_ = false;
  long scenario_tick_ = 0;

  FciSimReport report_;
  struct LogRow {
    double t;
    std::uint64_t id;
    int mode;
    bool command;
    Vector7 q, dq, tau_J_d, tau;
    Eigen::Vector3d f, p_tool;
  };
  std::vector<LogRow> log_;
};

void Simulator::listen_and_accept() {
  const sockaddr_in address = ipv4(settings_.address, settings_.command_port);
  listener_ = Socket(::socket(AF_INET, SOCK_STREAM, 0));
  if (listener_.fd() < 0) throw std::runtime_error("franka-sim: socket: " + errno_text());
  const int yes = 1;
  setsockopt(listener_.fd(), SOL_SOCKET, SO_REUSEADDR, &yes, sizeof(yes));
  if (::bind(listener_.fd(), reinterpret_cast<const sockaddr*>(&address), sizeof(address)) != 0) {
    throw std::runtime_error("franka-sim: cannot listen on " + settings_.address + ":" +
                             std::to_string(settings_.command_port) + ": " + errno_text());
  }
  if (::listen(listener_.fd(), 1) != 0)
    throw std::runtime_error("franka-sim: listen: " + errno_text());
  udp_ = Socket(::socket(AF_INET, SOCK_DGRAM, 0));
  sockaddr_in udp_address = ipv4(settings_.address, 0);
  if (udp_.fd() < 0 || ::bind(udp_.fd(), reinterpret_cast<const sockaddr*>(&udp_address),
                              sizeof(udp_address)) != 0) {
    throw std::runtime_error("franka-sim: UDP socket on " + settings_.address + ": " +
                             errno_text());
  }
  fcntl(udp_.fd(), F_SETFL, O_NONBLOCK);
  if (settings_.on_listening) settings_.on_listening(settings_.address);
  sockaddr_in peer{};
  socklen_t length = sizeof(peer);
  tcp_ = Socket(::accept(listener_.fd(), reinterpret_cast<sockaddr*>(&peer), &length));
  if (tcp_.fd() < 0) throw std::runtime_error("franka-sim: accept: " + errno_text());
  setsockopt(tcp_.fd(), IPPROTO_TCP, TCP_NODELAY, &yes, sizeof(yes));
  fcntl(tcp_.fd(), F_SETFL, O_NONBLOCK);
  client_udp_ = peer;  // the port comes with Connect
  listener_.close();
}

void Simulator::send_tcp(const void* data, std::size_t size) {
  const auto* bytes = static_cast<const std::uint8_t*>(data);
  std::size_t sent = 0;
  while (sent < size) {
    const ssize_t r = ::send(tcp_.fd(), bytes + sent, size - sent, MSG_NOSIGNAL);
    if (r > 0) {
      sent += static_cast<std::size_t>(r);
    } else if (r < 0 && (errno == EAGAIN || errno == EINTR)) {
      pollfd p{tcp_.fd(), POLLOUT, 0};
      ::poll(&p, 1, 10);
    } else {
      return;  // the client is gone; read_tcp() sees it
    }
  }
}

bool Simulator::read_tcp() {
  std::array<std::uint8_t, 4096> chunk{};
  for (;;) {
    const ssize_t r = ::recv(tcp_.fd(), chunk.data(), chunk.size(), 0);
    if (r > 0) {
      tcp_buffer_.insert(tcp_buffer_.end(), chunk.begin(), chunk.begin() + r);
      continue;
    }
    if (r == 0) return false;
    if (errno == EAGAIN || errno == EWOULDBLOCK) break;
    if (errno == EINTR) continue;
    return false;
  }
  while (tcp_buffer_.size() >= sizeof(ri::CommandHeader)) {
    ri::CommandHeader header;
    std::memcpy(&header, tcp_buffer_.data(), sizeof(header));
    if (header.size < sizeof(header) || header.size > 65536) {
      throw std::runtime_error("franka-sim: protocol error: a TCP message of size " +
                               std::to_string(header.size));
    }
    if (tcp_buffer_.size() < header.size) break;
    std::vector<std::uint8_t> message(tcp_buffer_.begin(), tcp_buffer_.begin() + header.size);
    tcp_buffer_.erase(tcp_buffer_.begin(), tcp_buffer_.begin() + header.size);
    handle_message(message);
  }
  return true;
}

void Simulator::handle_message(const std::vector<std::uint8_t>& message) {
  ri::CommandHeader header;
  std::memcpy(&header, message.data(), sizeof(header));
  const std::uint32_t id = header.command_id;
  switch (header.command) {
    case ri::Command::kConnect: {
      const auto r = request<ri::Connect>(message);
      if (r.version != ri::kVersion) {
        respond<ri::Connect>(id, ri::Connect::Status::kIncompatibleLibraryVersion);
        return;
      }
      client_udp_.sin_port = htons(r.udp_port);
      connected_ = true;
      respond<ri::Connect>(id, ri::Connect::Status::kSuccess);
      return;
    }
    case ri::Command::kMove:
      start_move(id, request<ri::Move>(message));
      return;
    case ri::Command::kStopMove:
      if (robot_mode_ == ri::RobotMode::kMove) stop_motion(ri::Move::Status::kPreempted);
      respond<ri::StopMove>(id, ri::StopMove::Status::kSuccess);
      return;
    case ri::Command::kGetCartesianLimit:
      respond<ri::GetCartesianLimit>(id, ri::GetCartesianLimit::Status::kSuccess);
      return;
    case ri::Command::kSetCollisionBehavior: {
      const auto r = request<ri::SetCollisionBehavior>(message);
      using S = ri::SetCollisionBehavior::Status;
      if (!setter_allowed())
        return respond<ri::SetCollisionBehavior>(id, S::kCommandNotPossibleRejected);
      CollisionThresholds c;
      c.lower_torque_acc = r.lower_torque_thresholds_acceleration;
      c.upper_torque_acc = r.upper_torque_thresholds_acceleration;
      c.lower_torque = r.lower_torque_thresholds_nominal;
      c.upper_torque = r.upper_torque_thresholds_nominal;
      c.lower_force_acc = r.lower_force_thresholds_acceleration;
      c.upper_force_acc = r.upper_force_thresholds_acceleration;
      c.lower_force = r.lower_force_thresholds_nominal;
      c.upper_force = r.upper_force_thresholds_nominal;
      bool valid = true;
      for (std::size_t i = 0; i < 7; ++i) {
        valid = valid && std::isfinite(c.lower_torque[i]) && std::isfinite(c.upper_torque[i]) &&
                c.lower_torque[i] >= 0.0 && c.lower_torque[i] <= c.upper_torque[i] &&
                c.lower_torque_acc[i] >= 0.0 && c.lower_torque_acc[i] <= c.upper_torque_acc[i];
      }
      for (std::size_t i = 0; i < 6; ++i) {
        valid = valid && std::isfinite(c.lower_force[i]) && std::isfinite(c.upper_force[i]) &&
                c.lower_force[i] >= 0.0 && c.lower_force[i] <= c.upper_force[i] &&
                c.lower_force_acc[i] >= 0.0 && c.lower_force_acc[i] <= c.upper_force_acc[i];
      }
      if (!valid) return respond<ri::SetCollisionBehavior>(id, S::kInvalidArgumentRejected);
      thresholds_ = c;
      return respond<ri::SetCollisionBehavior>(id, S::kSuccess);
    }
    case ri::Command::kSetJointImpedance: {
      const auto r = request<ri::SetJointImpedance>(message);
      using S = ri::SetJointImpedance::Status;
      if (!setter_allowed())
        return respond<ri::SetJointImpedance>(id, S::kCommandNotPossibleRejected);
      for (double k : r.K_theta) {
        if (!std::isfinite(k) || k < 0.0)
          return respond<ri::SetJointImpedance>(id, S::kInvalidArgumentRejected);
      }
      K_theta_ = Eigen::Map<const Vector7>(r.K_theta.data());
      return respond<ri::SetJointImpedance>(id, S::kSuccess);
    }
    case ri::Command::kSetCartesianImpedance: {
      // Accepted and kept; Cartesian impedance (with Cartesian motion generators) is out of scope.
      using S = ri::SetCartesianImpedance::Status;
      const auto r = request<ri::SetCartesianImpedance>(message);
      if (!setter_allowed())
        return respond<ri::SetCartesianImpedance>(id, S::kCommandNotPossibleRejected);
      if (!all_finite(r.K_x.data(), 6))
        return respond<ri::SetCartesianImpedance>(id, S::kInvalidArgumentRejected);
      return respond<ri::SetCartesianImpedance>(id, S::kSuccess);
    }
    case ri::Command::kSetGuidingMode: {
      using S = ri::SetGuidingMode::Status;
      return respond<ri::SetGuidingMode>(
          id, setter_allowed() ? S::kSuccess : S::kCommandNotPossibleRejected);
    }
    case ri::Command::kSetEEToK: {
      using S = ri::SetEEToK::Status;
      const auto r = request<ri::SetEEToK>(message);
      if (!setter_allowed()) return respond<ri::SetEEToK>(id, S::kCommandNotPossibleRejected);
      if (!all_finite(r.EE_T_K.data(), 16))
        return respond<ri::SetEEToK>(id, S::kInvalidArgumentRejected);
      EE_T_K_ = r.EE_T_K;
      return respond<ri::SetEEToK>(id, S::kSuccess);
    }
    case ri::Command::kSetNEToEE: {
      using S = ri::SetNEToEE::Status;
      const auto r = request<ri::SetNEToEE>(message);
      if (!setter_allowed()) return respond<ri::SetNEToEE>(id, S::kCommandNotPossibleRejected);
      if (!all_finite(r.NE_T_EE.data(), 16))
        return respond<ri::SetNEToEE>(id, S::kInvalidArgumentRejected);
      NE_T_EE_ = r.NE_T_EE;
      return respond<ri::SetNEToEE>(id, S::kSuccess);
    }
    case ri::Command::kSetLoad: {
      using S = ri::SetLoad::Status;
      const auto r = request<ri::SetLoad>(message);
      if (!setter_allowed()) return respond<ri::SetLoad>(id, S::kCommandNotPossibleRejected);
      robot::Payload load;
      load.mass = r.m_load;
      load.com = Eigen::Map<const Eigen::Vector3d>(r.F_x_Cload.data());
      load.inertia = Eigen::Map<const Eigen::Matrix3d>(r.I_load.data());
      if (!std::isfinite(r.m_load) || r.m_load < 0.0 || !all_finite(r.F_x_Cload.data(), 3) ||
          !all_finite(r.I_load.data(), 9) || data_.set_payload(load) != robot::PayloadError::none) {
        data_.set_payload(load_);
        return respond<ri::SetLoad>(id, S::kInvalidArgumentRejected);
      }
      load_ = load;
      {
        // On the scenario clock once it runs (a grasp's setLoad), else since connecting.
        const double t =
            static_cast<double>(scenario_started_ ? scenario_tick_ : message_id_) * kDt;
        report_.loads.push_back({t, load.mass, {load.com.x(), load.com.y(), load.com.z()}});
      }
      return respond<ri::SetLoad>(id, S::kSuccess);
    }
    case ri::Command::kSetFilters: {
      using S = ri::SetFilters::Status;
      return respond<ri::SetFilters>(
          id, setter_allowed() ? S::kSuccess : S::kCommandNotPossibleRejected);
    }
    case ri::Command::kAutomaticErrorRecovery: {
      using S = ri::AutomaticErrorRecovery::Status;
      if (robot_mode_ == ri::RobotMode::kMove)
        return respond<ri::AutomaticErrorRecovery>(id, S::kCommandNotPossibleRejected);
      if (robot_mode_ == ri::RobotMode::kReflex) {
        errors_.fill(false);
        joint_collision_.fill(false);
        cartesian_collision_.fill(false);
        robot_mode_ = ri::RobotMode::kIdle;
        q_hold_ = measured_.q;
        ++report_.recoveries;
      }
      return respond<ri::AutomaticErrorRecovery>(id, S::kSuccess);
    }
    case ri::Command::kLoadModelLibrary:
      // The model library (a binary the robot serves) is out of scope: the robot's error answer.
      respond<ri::LoadModelLibrary>(id, ri::LoadModelLibrary::Status::kError);
      return;
  }
  throw std::runtime_error("franka-sim: protocol error: unknown command " +
                           std::to_string(static_cast<std::uint32_t>(header.command)));
}

void Simulator::start_move(std::uint32_t id, const ri::Move::Request& r) {
  using S = ri::Move::Status;
  if (robot_mode_ != ri::RobotMode::kIdle) {
    respond<ri::Move>(id, S::kCommandNotPossibleRejected);
    return;
  }
  // Cartesian motion generators and the internal Cartesian impedance are out of scope.
  const bool joint_generator =
      r.motion_generator_mode == ri::Move::MotionGeneratorMode::kJointPosition ||
      r.motion_generator_mode == ri::Move::MotionGeneratorMode::kJointVelocity;
  if (!joint_generator || r.controller_mode == ri::Move::ControllerMode::kCartesianImpedance) {
    respond<ri::Move>(id, S::kCommandNotPossibleRejected);
    return;
  }
  robot_mode_ = ri::RobotMode::kMove;
  motion_mode_ = r.motion_generator_mode == ri::Move::MotionGeneratorMode::kJointPosition
                     ? ri::MotionGeneratorMode::kJointPosition
                     : ri::MotionGeneratorMode::kJointVelocity;
  controller_mode_ = r.controller_mode == ri::Move::ControllerMode::kExternalController
                         ? ri::ControllerMode::kExternalController
                         : ri::ControllerMode::kJointImpedance;
  move_id_ = id;
  first_command_seen_ = false;
  reflex_reason_.fill(false);
  q_d_ = measured_.q;
  dq_d_.setZero();
  ddq_d_.setZero();
  tau_J_d_.setZero();  // an external controller starts from zero torque
  const robot::JointLimits& L = model_.limits();
  for (int i = 0; i < 7; ++i) {
    start_excess_(i) =
        std::max(0.0, std::max(L.q_min(i) - measured_.q(i), measured_.q(i) - L.q_max(i)));
  }
  missed_in_row_ = 0;
  ++report_.motions;
  respond<ri::Move>(id, S::kMotionStarted);
}

void Simulator::stop_motion(ri::Move::Status status) {
  robot_mode_ =
      status == ri::Move::Status::kReflexAborted ? ri::RobotMode::kReflex : ri::RobotMode::kIdle;
  motion_mode_ = ri::MotionGeneratorMode::kIdle;
  controller_mode_ = ri::ControllerMode::kJointImpedance;
  q_hold_ = measured_.q;
  dq_d_.setZero();
  ddq_d_.setZero();
  tau_J_d_.setZero();
  respond<ri::Move>(move_id_, status);
}

void Simulator::reflex(ri::Error error) {
  const auto index = static_cast<std::size_t>(error);
  errors_[index] = true;
  reflex_reason_[index] = true;
  if (robot_mode_ == ri::RobotMode::kMove) {
    // On the scenario clock (since the first torque command) once it runs, else since connecting.
    const double t = static_cast<double>(scenario_started_ ? scenario_tick_ : message_id_) * kDt;
    char text[160];
    std::snprintf(text, sizeof(text), "t=%.3f s (message %llu): ", t,
                  static_cast<unsigned long long>(message_id_));
    report_.reflexes.push_back(text + error_name(error));
    stop_motion(ri::Move::Status::kReflexAborted);
  }
}

void Simulator::send_state(bool corrupt) {
  ri::RobotState s{};
  s.message_id = message_id_;
  robot::update(model_, data_, measured_.q, Eigen::VectorXd::Zero(7));
  const Eigen::Isometry3d X_WF = robot::frame_pose(model_, data_, model_.flange_frame());
  const Eigen::Isometry3d X_WE = robot::frame_pose(model_, data_, model_.tool_frame());
  s.O_T_EE = column_major(X_WE);
  s.O_T_EE_d = s.O_T_EE;
  s.O_T_EE_c = s.O_T_EE;
  s.F_T_EE = column_major(X_WF.inverse() * X_WE);
  s.F_T_NE = s.F_T_EE;
  s.NE_T_EE = NE_T_EE_;
  s.EE_T_K = EE_T_K_;
  s.m_load = load_.mass;
  s.F_x_Cload = to_array<3>(load_.com);
  Eigen::Map<Eigen::Matrix3d>(s.I_load.data()) = load_.inertia;
  s.elbow = {measured_.q(2), measured_.q(3) < 0.0 ? -1.0 : 1.0};
  s.elbow_d = s.elbow;
  s.elbow_c = s.elbow;
  s.tau_J = to_array<7>(tau_J_);
  s.tau_J_d = to_array<7>(tau_J_d_);
  s.dtau_J = to_array<7>(dtau_J_);
  s.q = to_array<7>(measured_.q);
  s.dq = to_array<7>(measured_.dq);
  s.q_d = to_array<7>(q_d_);
  s.dq_d = to_array<7>(dq_d_);
  s.ddq_d = to_array<7>(ddq_d_);
  for (std::size_t i = 0; i < 7; ++i) {
    const double a = std::abs(tau_ext_(static_cast<Eigen::Index>(i)));
    s.joint_contact[i] = a > thresholds_.lower_torque[i] ? 1.0 : 0.0;
    s.joint_collision[i] = joint_collision_[i] ? 1.0 : 0.0;
  }
  for (std::size_t i = 0; i < 6; ++i) {
    const double a = std::abs(F_ext_(static_cast<Eigen::Index>(i)));
    s.cartesian_contact[i] = a > thresholds_.lower_force[i] ? 1.0 : 0.0;
    s.cartesian_collision[i] = cartesian_collision_[i] ? 1.0 : 0.0;
  }
  s.tau_ext_hat_filtered = to_array<7>(tau_ext_);
  s.O_F_ext_hat_K = to_array<6>(F_ext_);
  s.K_F_ext_hat_K = s.O_F_ext_hat_K;
  s.theta = s.q;
  s.dtheta = s.dq;
  s.motion_generator_mode = motion_mode_;
  s.controller_mode = controller_mode_;
  s.errors = errors_;
  s.reflex_reason = reflex_reason_;
  s.robot_mode = robot_mode_;
  s.control_command_success_rate = static_cast<double>(success_count_) / 100.0;
  if (corrupt) s.q[0] = std::numeric_limits<double>::quiet_NaN();
  ::sendto(udp_.fd(), &s, sizeof(s), 0, reinterpret_cast<const sockaddr*>(&client_udp_),
           sizeof(client_udp_));
  ++report_.ticks;
}

bool Simulator::receive_command(Clock::time_point deadline, ri::RobotCommand& command) {
  bool found = false;
  for (;;) {
    ri::RobotCommand c{};
    const ssize_t r = ::recv(udp_.fd(), &c, sizeof(c), 0);
    if (r == static_cast<ssize_t>(sizeof(c))) {
      if (c.message_id == message_id_) {
        command = c;
        found = true;
      }
      continue;  // older (late) commands are dropped, as the robot does
    }
    if (found) return true;
    const auto now = Clock::now();
    if (now >= deadline) return false;
    const auto wait = std::chrono::duration_cast<std::chrono::microseconds>(deadline - now);
    pollfd p{udp_.fd(), POLLIN, 0};
    timespec ts{0, static_cast<long>(std::min<long>(wait.count(), 100000) * 1000)};
    ::ppoll(&p, 1, &ts, nullptr);
  }
}

void Simulator::control_step(const ri::RobotCommand* command) {
  const Eigen::VectorXd zero = Eigen::VectorXd::Zero(7);
  robot::update(model_, data_, measured_.q, zero);
  const Vector7 g = robot::gravity(data_);
  const Eigen::MatrixXd& H = robot::mass_matrix(data_);
  Vector7 tau = Vector7::Zero();
  const Vector7 q = measured_.q, dq = measured_.dq;
  Vector7 D;
  for (int i = 0; i < 7; ++i) D(i) = 2.0 * std::sqrt(K_theta_(i) * H(i, i));

  if (robot_mode_ == ri::RobotMode::kMove && command != nullptr) {
    const ri::MotionGeneratorCommand& m = command->motion;
    if (controller_mode_ == ri::ControllerMode::kExternalController) {
      const Vector7 tau_c = Eigen::Map<const Vector7>(command->control.tau_J_d.data());
      if (!tau_c.allFinite()) {
        reflex(ri::Error::kTauJRangeViolation);
      } else if ((tau_c - tau_J_d_).cwiseAbs().maxCoeff() >
                 kTorqueRateLimit * kDt * kLimitTolerance) {
        reflex(ri::Error::kControllerTorqueDiscontinuity);
      } else {
        tau_J_d_ = tau_c;
      }
    }
    if (robot_mode_ == ri::RobotMode::kMove) {
      // The joint motion generator (with an external controller, it only moves q_d).
      Vector7 q_c;
      if (motion_mode_ == ri::MotionGeneratorMode::kJointPosition) {
        q_c = Eigen::Map<const Vector7>(m.q_c.data());
      } else {
        q_c = q_d_ + kDt * Eigen::Map<const Vector7>(m.dq_c.data());
      }
      if (!q_c.allFinite()) {
        reflex(ri::Error::kJointMotionGeneratorPositionLimitsViolation);
      } else {
        const Vector7 dq_c = (q_c - q_d_) / kDt;
        const Vector7 ddq_c = (dq_c - dq_d_) / kDt;
        const Vector7 dddq_c = (ddq_c - ddq_d_) / kDt;
        const robot::JointLimits& L = model_.limits();
        for (int i = 0; i < 7 && robot_mode_ == ri::RobotMode::kMove; ++i) {
          const auto k = static_cast<std::size_t>(i);
          const double excess = std::max(L.q_min(i) - q_c(i), q_c(i) - L.q_max(i));
          if (excess > 0.0 && excess > start_excess_(i) + (start_excess_(i) > 0.0 ? 1e-3 : 0.0)) {
            // Outside the range (a motion that starts outside may stay or go back in).
            reflex(ri::Error::kJointMotionGeneratorPositionLimitsViolation);
          } else if (std::abs(dq_c(i)) > kDqMax[k] * kLimitTolerance) {
            reflex(ri::Error::kJointMotionGeneratorVelocityLimitsViolation);
          } else if (std::abs(ddq_c(i)) > kDdqMax[k] * kLimitTolerance) {
            reflex(ri::Error::kJointMotionGeneratorVelocityDiscontinuity);
          } else if (std::abs(dddq_c(i)) > kDddqMax[k] * kLimitTolerance) {
            reflex(ri::Error::kJointMotionGeneratorAccelerationDiscontinuity);
          }
        }
        if (robot_mode_ == ri::RobotMode::kMove) {
          q_d_ = q_c;
          ddq_d_ = ddq_c;
          dq_d_ = dq_c;
        }
      }
    }
    if (robot_mode_ == ri::RobotMode::kMove && m.motion_generation_finished) {
      stop_motion(ri::Move::Status::kSuccess);
    }
  }

  if (robot_mode_ == ri::RobotMode::kMove) {
    if (controller_mode_ == ri::ControllerMode::kExternalController) {
      tau = tau_J_d_ + g;
    } else {
      tau = K_theta_.cwiseProduct(q_d_ - q) + D.cwiseProduct(dq_d_ - dq) + g;
    }
  } else {
    // Idle or after a reflex: the robot holds its position (the brakes of the real one).
    tau = K_theta_.cwiseProduct(Vector7(q_hold_) - q) - D.cwiseProduct(dq) + g;
  }

  // The person and the pushes, on the scenario clock.
  Eigen::Vector3d f = Eigen::Vector3d::Zero();
  if (scenario_started_) {
    const double t = static_cast<double>(scenario_tick_) * kDt;
    while (next_grasp_ < scenario_.grasps.size() &&
           scenario_.grasps[next_grasp_].t <= t + 0.5 * kDt) {
      if (scenario_.grasps[next_grasp_].attach) {
        plant_.attach(grasp_ids_[next_grasp_]);
      } else {
        plant_.release(grasp_ids_[next_grasp_]);
      }
      ++next_grasp_;
    }
    const Eigen::Vector3d p = plant_.point_position(tool_);
    if (hand_) f += hand_->force(t, p, plant_.point_velocity(tool_));
    f += pushes_.force(t);
    ++scenario_tick_;
  }
  plant_.set_point_force(tool_, f);
  // The external torque estimate of an ideal observer: the wrench the person and the pushes
  // apply, mapped to the joints (the real robot estimates it from its joint torque sensors).
  robot::frame_jacobian(model_, data_, model_.tool_frame(), J_);
  F_ext_.setZero();
  F_ext_.head<3>() = f;
  tau_ext_ = J_.topRows<3>().transpose() * f;

  const Vector7 tau_prev = tau_J_;
  tau_J_ = tau;
  dtau_J_ = (tau_J_ - tau_prev) / kDt;
  if (plant_.write_torque(plant_.time(), tau) != robot::RobotInterfaceStatus::kOk) {
    throw std::runtime_error("franka-sim: plant fault: " + std::string(plant_.last_message()));
  }
  plant_.read_state(measured_);
  check_reflexes();

  LogRow row;
  row.t = static_cast<double>(message_id_) * kDt;
  row.id = message_id_;
  row.mode = static_cast<int>(robot_mode_);
  row.command = command != nullptr;
  row.q = measured_.q;
  row.dq = measured_.dq;
  row.tau_J_d = tau_J_d_;
  row.tau = tau;
  row.f = f;
  row.p_tool = plant_.point_position(tool_);
  log_.push_back(row);
}

void Simulator::check_reflexes() {
  if (robot_mode_ != ri::RobotMode::kMove) return;
  const robot::JointLimits& L = model_.limits();
  for (int i = 0; i < 7; ++i) {
    const auto k = static_cast<std::size_t>(i);
    // Beyond the range; a joint that starts a motion beyond it (after a recovery) may move back
    // in, and trips only when it goes 1 mrad further out than it started.
    const double excess = std::max(L.q_min(i) - measured_.q(i), measured_.q(i) - L.q_max(i));
    if (excess > 0.0 && excess > start_excess_(i) + (start_excess_(i) > 0.0 ? 1e-3 : 0.0)) {
      return reflex(ri::Error::kJointPositionLimitsViolation);
    }
    if (std::abs(measured_.dq(i)) > kDqMax[k]) return reflex(ri::Error::kJointVelocityViolation);
  }
  bool joint = false, cartesian = false;
  for (std::size_t i = 0; i < 7; ++i) {
    if (std::abs(tau_ext_(static_cast<Eigen::Index>(i))) > thresholds_.upper_torque[i]) {
      joint_collision_[i] = joint = true;
    }
  }
  for (std::size_t i = 0; i < 6; ++i) {
    if (std::abs(F_ext_(static_cast<Eigen::Index>(i))) > thresholds_.upper_force[i]) {
      cartesian_collision_[i] = cartesian = true;
    }
  }
  if (joint && cartesian) {
    // Both at once: the robot reports both errors.
    const auto c = static_cast<std::size_t>(ri::Error::kCartesianReflex);
    errors_[c] = reflex_reason_[c] = true;
  }
  if (joint) return reflex(ri::Error::kJointReflex);
  if (cartesian) return reflex(ri::Error::kCartesianReflex);
}

FciSimReport Simulator::serve() {
  listen_and_accept();
  auto next = Clock::now();
  long torque_ticks = 0;  // since the first command of the first torque-control motion
  long delay_left_ms = 0;
  for (;;) {
    if (!read_tcp()) {
      report_.end = "the client closed the connection";
      break;
    }
    ++message_id_;
    const bool delaying = delay_left_ms > 0;
    const bool corrupt =
        scenario_started_ && settings_.faults.nan_at > 0 && torque_ticks == settings_.faults.nan_at;
    if (connected_ && !delaying) send_state(corrupt);
    if (delaying) --delay_left_ms;

    const auto deadline = next + std::chrono::microseconds(1000);
    ri::RobotCommand command{};
    bool got = false;
    const bool moving = robot_mode_ == ri::RobotMode::kMove;
    if (connected_ && !delaying) {
      const bool wait_long = settings_.lockstep && moving && first_command_seen_;
      got = receive_command(wait_long ? Clock::now() + std::chrono::microseconds(static_cast<long>(
                                                           settings_.lockstep_timeout_s * 1e6))
                                      : deadline,
                            command);
    }
    if (got && moving && scenario_started_) {
      const long k = torque_ticks;
      const FciSimFaults& f = settings_.faults;
      if (f.drop_count > 0 && k >= f.drop_at && k < f.drop_at + f.drop_count) got = false;
      if (f.delay_ms > 0 && k == f.delay_at) delay_left_ms = f.delay_ms;
    }
    if (moving && got) first_command_seen_ = true;
    if (moving && got && controller_mode_ == ri::ControllerMode::kExternalController &&
        !scenario_started_) {
      scenario_started_ = true;
    }
    if (scenario_started_) ++torque_ticks;
    if (moving && first_command_seen_) {
      success_count_ -= success_window_[static_cast<std::size_t>(success_index_)] ? 1 : 0;
      success_window_[static_cast<std::size_t>(success_index_)] = got;
      success_count_ += got ? 1 : 0;
      success_index_ = (success_index_ + 1) % 100;
      if (got) {
        ++report_.commands;
        missed_in_row_ = 0;
      } else {
        ++report_.missed;
        ++missed_in_row_;
        report_.max_missed_in_row = std::max(report_.max_missed_in_row, missed_in_row_);
      }
    }
    if (moving && first_command_seen_ && missed_in_row_ >= settings_.max_missed_commands) {
      control_step(nullptr);
      reflex(ri::Error::kCommunicationConstraintsViolation);
    } else {
      control_step(got ? &command : nullptr);
    }
    std::this_thread::sleep_until(deadline);
    next = deadline;
    if (Clock::now() - next > std::chrono::milliseconds(5)) next = Clock::now();
  }
  write_outputs(report_);
  return report_;
}

void Simulator::write_outputs(const FciSimReport& report) const {
  if (settings_.out_dir.empty()) return;
  std::filesystem::create_directories(settings_.out_dir);
  const std::filesystem::path log_file = settings_.out_dir / "log.csv";
  std::ofstream log(log_file);
  if (!log) throw std::runtime_error("franka-sim: cannot write " + log_file.string());
  log << "t,message_id,robot_mode,command";
  for (const char* name : {"q", "dq", "tau_J_d", "tau"})
    for (int i = 1; i <= 7; ++i) log << ',' << name << i;
  log << ",f_x,f_y,f_z,tool_x,tool_y,tool_z\n";
  log.precision(9);
  for (const LogRow& r : log_) {
    log << r.t << ',' << r.id << ',' << r.mode << ',' << (r.command ? 1 : 0);
    for (const Vector7* v : {&r.q, &r.dq, &r.tau_J_d, &r.tau})
      for (int i = 0; i < 7; ++i) log << ',' << (*v)(i);
    for (int i = 0; i < 3; ++i) log << ',' << r.f(i);
    for (int i = 0; i < 3; ++i) log << ',' << r.p_tool(i);
    log << '\n';
  }
  nlohmann::ordered_json m;
  m["scenario"] = scenario_.name;
  m["ticks"] = report.ticks;
  m["commands"] = report.commands;
  m["missed_commands"] = report.missed;
  m["max_missed_in_row"] = report.max_missed_in_row;
  m["motions"] = report.motions;
  m["reflexes"] = report.reflexes;
  m["automatic_error_recoveries"] = report.recoveries;
  nlohmann::ordered_json loads = nlohmann::ordered_json::array();
  for (const FciSimReport::Load& l : report.loads) {
    loads.push_back({{"t", l.t}, {"mass", l.mass}, {"com", l.com}});
  }
  m["loads"] = loads;
  m["scenario_time_s"] = static_cast<double>(scenario_tick_) * kDt;
  if (!log_.empty()) {
    m["tool_start"] = {log_.front().p_tool.x(), log_.front().p_tool.y(), log_.front().p_tool.z()};
    m["tool_end"] = {log_.back().p_tool.x(), log_.back().p_tool.y(), log_.back().p_tool.z()};
    double z_max = -1e9;
    for (const LogRow& r : log_) z_max = std::max(z_max, r.p_tool.z());
    m["tool_z_max"] = z_max;
    m["q_end"] = std::vector<double>(log_.back().q.data(), log_.back().q.data() + 7);
  }
  m["end"] = report.end;
  std::ofstream(settings_.out_dir / "metrics.json") << m.dump(2) << '\n';
}

}  // namespace

FciSimReport run_fci_sim(const scenario::Scenario& scenario, const FciSimSettings& settings) {
  Simulator simulator(scenario, settings);
  return simulator.serve();
}

}  // namespace ahqp::franka
