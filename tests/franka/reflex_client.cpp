// A libfranka client that provokes one of the robot's reflexes on purpose, then recovers: the
// judge of `ahqp franka-sim`'s reflexes (tests/franka/CMakeLists.txt). It prints what libfranka
// reports (the franka::ControlException's text, the state's current and last-motion errors, the
// collision flags), calls automaticErrorRecovery(), prints the errors again and runs a short
// zero-torque motion to show that the robot accepts motions again.
//
// usage: ahqp_franka_reflex_client HOST MODE [VALUE]
//   torque-step STEP   a torque step of STEP N·m on joint 7 after 0.1 s, without libfranka's
//                      rate limiter (STEP / 1 ms against the robot's 1000 N·m/s)
//   position-limit     a soft joint-space spring pulls joint 7 beyond its upper limit (2.8973 rad)
//   velocity-limit     4 N·m accelerates joint 7 past its velocity limit (2.61 rad/s)
//   load MASS          setLoad(MASS, 0.1 m along z) and 0.3 s of zero torque: prints the tool's
//                      rise (the robot adds the announced load's gravity); exit 0, no recovery
//   hold FORCE TORQUE  zero torque (gravity is the robot's) with the upper collision thresholds
//                      FORCE (N, N·m) and TORQUE (N·m), for a scenario's push to trip
// Exit status: 0 when the reflex came, was reported and the robot recovered; 1 otherwise.
#include <franka/exception.h>
#include <franka/robot.h>

#include <array>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <iostream>
#include <string>

namespace {

using Array7 = std::array<double, 7>;

void set_thresholds(franka::Robot& robot, double torque, double force) {
  Array7 t;
  t.fill(torque);
  std::array<double, 6> f;
  f.fill(force);
  Array7 t_lower;
  t_lower.fill(0.5 * torque);
  std::array<double, 6> f_lower;
  f_lower.fill(0.5 * force);
  robot.setCollisionBehavior(t_lower, t, t_lower, t, f_lower, f, f_lower, f);
}

void print_state(const char* when, const franka::RobotState& s) {
  std::cout << when << ": robot_mode " << s.robot_mode << ", current_errors "
            << static_cast<std::string>(s.current_errors) << ", last_motion_errors "
            << static_cast<std::string>(s.last_motion_errors) << ", joint_collision [";
  for (std::size_t i = 0; i < 7; ++i) std::cout << (i ? "," : "") << s.joint_collision[i];
  std::cout << "], cartesian_collision [";
  for (std::size_t i = 0; i < 6; ++i) std::cout << (i ? "," : "") << s.cartesian_collision[i];
  std::cout << "], q7 " << s.q[6] << ", dq7 " << s.dq[6] << std::endl;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 3) {
    std::cerr << "usage: " << argv[0] << " HOST MODE [VALUE ...]" << std::endl;
    return 2;
  }
  const std::string mode = argv[2];
  const double value = argc > 3 ? std::atof(argv[3]) : 0.0;
  try {
    franka::Robot robot(argv[1], franka::RealtimeConfig::kIgnore);
    if (mode == "hold") {
      set_thresholds(robot, argc > 4 ? std::atof(argv[4]) : 100.0, value);
    } else {
      set_thresholds(robot, 100.0, 100.0);  // no collision reflex in the way
    }
    const franka::RobotState start = robot.readOnce();
    print_state("before", start);
    double time = 0.0;
    bool reflex = false;
    try {
      if (mode == "torque-step") {
        robot.control(
            [&](const franka::RobotState&, franka::Duration period) -> franka::Torques {
              time += period.toSec();
              Array7 tau{};
              if (time >= 0.1) tau[6] = value;
              if (time >= 1.0) return franka::MotionFinished(franka::Torques(tau));
              return tau;
            },
            false, franka::kMaxCutoffFrequency);
      } else if (mode == "position-limit") {
        // tau7 = k (3.1 - q7) - d dq7: a slow approach (about 0.4 rad/s) to a point beyond the
        // limit, through libfranka's own rate limiter.
        robot.control([&](const franka::RobotState& s, franka::Duration period) -> franka::Torques {
          time += period.toSec();
          Array7 tau{};
          tau[6] = 2.0 * (3.1 - s.q[6]) - 2.0 * s.dq[6];
          if (time >= 20.0) return franka::MotionFinished(franka::Torques(tau));
          return tau;
        });
      } else if (mode == "velocity-limit") {
        robot.control([&](const franka::RobotState&, franka::Duration period) -> franka::Torques {
          time += period.toSec();
          Array7 tau{};
          tau[6] = 4.0;
          if (time >= 5.0) return franka::MotionFinished(franka::Torques(tau));
          return tau;
        });
      } else if (mode == "load") {
        // setLoad(VALUE kg, 0.1 m along the flange's z) on an arm that carries nothing: the robot
        // adds the gravity of a load that is not there, so the free arm (zero torque) rises.
        robot.setLoad(value, {0.0, 0.0, 0.1}, {0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0});
        const franka::RobotState s0 = robot.readOnce();
        std::cout << "m_load " << s0.m_load << ", F_x_Cload z " << s0.F_x_Cload[2] << std::endl;
        robot.control([&](const franka::RobotState& s, franka::Duration period) -> franka::Torques {
          time += period.toSec();
          const Array7 tau{};
          if (time >= 0.3) {
            std::cout << "tool z moved " << 1e3 * (s.O_T_EE[14] - s0.O_T_EE[14]) << " mm in "
                      << time << " s" << std::endl;
            return franka::MotionFinished(franka::Torques(tau));
          }
          return tau;
        });
        return 0;
      } else if (mode == "hold") {
        robot.control([&](const franka::RobotState&, franka::Duration period) -> franka::Torques {
          time += period.toSec();
          const Array7 tau{};
          if (time >= 3.0) return franka::MotionFinished(franka::Torques(tau));
          return tau;
        });
      } else {
        std::cerr << "unknown mode " << mode << std::endl;
        return 2;
      }
      std::cout << "motion finished without a reflex after " << time << " s" << std::endl;
    } catch (const franka::ControlException& e) {
      reflex = true;
      std::cout << "ControlException after " << time << " s: " << e.what() << std::endl;
      if (!e.log.empty()) print_state("last logged state", e.log.back().state);
    }
    print_state("after the motion", robot.readOnce());
    if (!reflex) return 1;
    robot.automaticErrorRecovery();
    print_state("after automaticErrorRecovery", robot.readOnce());
    // The robot takes motions again: half a second of zero torque (after the joint limit, a
    // spring back inside the range), with the collision thresholds out of the way.
    set_thresholds(robot, 100.0, 100.0);
    double t = 0.0;
    robot.control([&](const franka::RobotState& s, franka::Duration period) -> franka::Torques {
      t += period.toSec();
      Array7 tau{};
      if (mode == "position-limit") tau[6] = 2.0 * (2.7 - s.q[6]) - 2.0 * s.dq[6];
      if (t >= 0.5) return franka::MotionFinished(franka::Torques(tau));
      return tau;
    });
    std::cout << "motion after recovery finished" << std::endl;
    return 0;
  } catch (const franka::Exception& e) {
    std::cout << "franka::Exception: " << e.what() << std::endl;
    return 1;
  }
}
