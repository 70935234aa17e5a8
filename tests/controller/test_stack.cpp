// The stack: assembly into levels, edits, transitions, and strict priority (a lower task never
// changes a higher level's residual).
#include "panda_fixture.hpp"

#include <ahqp/controller/stack.hpp>
#include <ahqp/solver/hlsp_solver.hpp>
#include <ahqp/tasks/posture_task.hpp>
#include <ahqp/tasks/regularisation_task.hpp>
#include <ahqp/tasks/target_task.hpp>

#include <gtest/gtest.h>

#include <functional>
#include <vector>

namespace ahqp::controller {
namespace {

using testing::panda;

TEST(Stack, AssemblesEachLevelFromItsTasksInOrder) {
  const tasks::VariableLayout layout{tasks::Layout::kAugmented, 7, 6};
  Stack stack(layout, 0.0);
  const int a = stack.add_level("a");
  const int b = stack.add_level("b");
  EXPECT_EQ(stack.add_level("a"), -1);
  const int reg = stack.add_task(std::make_shared<tasks::RegularisationTask>(2.0), a);
  const int posture =
      stack.add_task(std::make_shared<tasks::PostureTask>(Eigen::VectorXd::Ones(7), 1.0), a);
  const int other = stack.add_task(
      std::make_shared<tasks::RegularisationTask>(3.0, tasks::RegularisedPart::kJointVelocity,
                                                  tasks::RegularisationMode::kMagnitude, "reg_b"),
      b);
  solver::HlspProblem problem(stack.capacity());
  EXPECT_EQ(stack.add_level("c"), -1);  // finalised
  tasks::TickContext context(layout);
  const robot::JointLimits limits = panda().limits();
  context.limits = &limits;
  ASSERT_EQ(stack.assemble(context, false, problem), solver::HlspError::kNone);
  // Level a: 13 regularisation rows then 7 posture rows; level b: 7 rows.
  ASSERT_EQ(problem.level(a).num_equalities(), 20);
  EXPECT_EQ(problem.level(a).A().topRows(13), 2.0 * Eigen::MatrixXd::Identity(13, 13));
  EXPECT_EQ(problem.level(a).A().block(13, 0, 7, 7), context.dt * Eigen::MatrixXd::Identity(7, 7));
  EXPECT_EQ(problem.level(b).num_equalities(), 7);
  // Removing the first task of a level shifts the next one up; within a level the rows follow
  // the order in which the tasks were added.
  EXPECT_EQ(stack.remove(reg), StackError::kNone);
  EXPECT_EQ(stack.move(posture, b), StackError::kNone);
  stack.advance(context);  // fade time 0: takes effect at once
  ASSERT_EQ(stack.assemble(context, false, problem), solver::HlspError::kNone);
  EXPECT_EQ(problem.level(a).num_equalities(), 0);
  EXPECT_EQ(problem.level(b).num_equalities(), 14);
  EXPECT_EQ(problem.level(b).A().topRows(7).leftCols(7),
            context.dt * Eigen::MatrixXd::Identity(7, 7));
  EXPECT_EQ(problem.level(b).A().bottomRows(7).leftCols(7), 3.0 * Eigen::MatrixXd::Identity(7, 7));
  EXPECT_EQ(stack.move(other, 5), StackError::kUnknownLevel);
  EXPECT_EQ(stack.activate(42), StackError::kUnknownTask);
}

// During a transition the requested problem's levels above the change are the in-use problem's:
// copied, they equal what writing them again gives.
TEST(Stack, RequestedProblemSharesTheLevelsAboveTheFirstChange) {
  const tasks::VariableLayout layout{tasks::Layout::kAugmented, 7, 6};
  Stack stack(layout, 0.1);
  const int a = stack.add_level("a");
  const int b = stack.add_level("b");
  const int c = stack.add_level("c");
  const int reg = stack.add_task(std::make_shared<tasks::RegularisationTask>(2.0), a);
  const int posture =
      stack.add_task(std::make_shared<tasks::PostureTask>(Eigen::VectorXd::Ones(7), 1.0), b);
  stack.add_task(
      std::make_shared<tasks::RegularisationTask>(3.0, tasks::RegularisedPart::kJointVelocity,
                                                  tasks::RegularisationMode::kMagnitude, "reg_c"),
      c);
  solver::HlspProblem in_use(stack.capacity()), written(stack.capacity()), copied(stack.capacity());
  tasks::TickContext context(layout);
  const robot::JointLimits limits = panda().limits();
  context.limits = &limits;
  context.q = Eigen::VectorXd::LinSpaced(7, -0.5, 0.5);
  EXPECT_EQ(stack.first_changed_level(), 3);  // no transition
  stack.move(posture, c);
  stack.advance(context);
  ASSERT_TRUE(stack.in_transition());
  EXPECT_EQ(stack.first_changed_level(), b);
  ASSERT_EQ(stack.assemble(context, false, in_use), solver::HlspError::kNone);
  ASSERT_EQ(stack.assemble(context, true, written), solver::HlspError::kNone);
  ASSERT_EQ(stack.assemble(context, true, copied, &in_use), solver::HlspError::kNone);
  for (int k = 0; k < 3; ++k) {
    ASSERT_EQ(copied.level(k).num_equalities(), written.level(k).num_equalities()) << k;
    EXPECT_EQ(copied.level(k).A(), written.level(k).A()) << k;
    EXPECT_EQ(copied.level(k).b(), written.level(k).b()) << k;
  }
  EXPECT_EQ(copied.level(a).A(), in_use.level(a).A());
  EXPECT_EQ(copied.level(b).num_equalities(), 0);  // the posture rows left b ...
  EXPECT_EQ(in_use.level(b).num_equalities(), 7);  // ... in the requested placement only
  stack.finish_transition();
  stack.remove(reg);  // a change in the first level: nothing is shared
  stack.advance(context);
  EXPECT_EQ(stack.first_changed_level(), a);
}

// Every used row, bound and damping of every level equal.
bool same_rows(const solver::HlspProblem& a, const solver::HlspProblem& b) {
  if (a.num_levels() != b.num_levels()) return false;
  for (int k = 0; k < a.num_levels(); ++k) {
    const solver::HlspLevel& x = a.level(k);
    const solver::HlspLevel& y = b.level(k);
    if (x.num_equalities() != y.num_equalities() || x.num_inequalities() != y.num_inequalities() ||
        x.num_bounds() != y.num_bounds() || x.damping != y.damping || x.A() != y.A() ||
        x.b() != y.b() || x.C() != y.C() || x.lower() != y.lower() || x.upper() != y.upper() ||
        x.bound_index() != y.bound_index() || x.bound_coefficient() != y.bound_coefficient() ||
        x.bound_lower() != y.bound_lower() || x.bound_upper() != y.bound_upper()) {
      return false;
    }
  }
  return true;
}

// The same on the shipped Panda stack, whose hard and torque levels hold bound and general
// inequality rows, at a state the controller reached, for each kind of edit.
TEST(Stack, CopiedLevelsEqualTheWrittenOnesForEveryKindOfEdit) {
  DefaultStackIds ids;
  Controller controller(panda(), make_default_stack(panda(), DefaultStackOptions{}, &ids),
                        testing::kinematic_settings());
  testing::KinematicLoop loop(controller);
  auto& target = static_cast<tasks::TargetTask&>(controller.stack().task(ids.target));
  target.set_target(testing::home_orientation_at({0.6, 0.15, 0.3}));
  for (int k = 0; k < 300; ++k) loop.step();
  Stack& stack = controller.stack();
  const tasks::TickContext& context = controller.data().context;
  const solver::HlspCapacity capacity = controller.problem().capacity();
  solver::HlspProblem in_use(capacity), written(capacity), copied(capacity);
  const int hard = stack.find_level("hard");
  const int clik = stack.find_level("clik");
  const int target_level = stack.find_level("target");
  const int posture_level = stack.find_level("posture");
  struct Edit {
    const char* what;
    std::function<void()> apply;
    int first_changed;
  };
  const std::vector<Edit> edits = {
      {"swap target for yield", [&] { stack.swap(ids.target, ids.yield); }, target_level},
      {"swap back", [&] { stack.swap(ids.yield, ids.target); }, target_level},
      {"remove posture", [&] { stack.remove(ids.posture); }, posture_level},
      {"insert posture", [&] { stack.insert(ids.posture, posture_level); }, posture_level},
      {"move posture up to clik", [&] { stack.move(ids.posture, clik); }, clik},
      {"move it back down", [&] { stack.move(ids.posture, posture_level); }, clik},
      {"deactivate the joint limits", [&] { stack.deactivate(ids.joint_limits); }, hard},
      {"activate them", [&] { stack.activate(ids.joint_limits); }, hard},
  };
  for (const Edit& edit : edits) {
    edit.apply();
    stack.advance(context);
    ASSERT_TRUE(stack.in_transition()) << edit.what;
    EXPECT_EQ(stack.first_changed_level(), edit.first_changed) << edit.what;
    ASSERT_EQ(stack.assemble(context, false, in_use), solver::HlspError::kNone);
    if (stack.placement(ids.joint_limits).writes()) {
      EXPECT_GT(in_use.level(hard).num_bounds(), 0);
    }
    EXPECT_GT(in_use.level(stack.find_level("torque")).num_inequalities(), 0);
    ASSERT_EQ(stack.assemble(context, true, written), solver::HlspError::kNone);
    ASSERT_EQ(stack.assemble(context, true, copied, &in_use), solver::HlspError::kNone);
    EXPECT_TRUE(same_rows(copied, written)) << edit.what;
    EXPECT_FALSE(same_rows(in_use, written)) << edit.what;  // the edit changes something
    stack.finish_transition();
  }
}

TEST(Stack, TransitionBlendsWithASmoothstepOverTheFadeTime) {
  const tasks::VariableLayout layout{tasks::Layout::kAugmented, 7, 6};
  Stack stack(layout, 0.1);
  const int a = stack.add_level("a");
  const int task = stack.add_task(std::make_shared<tasks::RegularisationTask>(), a);
  stack.capacity();
  tasks::TickContext context(layout);
  stack.deactivate(task);
  double previous = 0.0;
  int ticks = 0;
  stack.advance(context);
  EXPECT_TRUE(stack.in_transition());
  while (stack.in_transition()) {
    const double s = stack.blend();
    EXPECT_GE(s, previous);
    // smoothstep's slope is at most 1.5 per fade time.
    EXPECT_LE(s - previous, 1.5 * context.dt / 0.1 + 1e-12);
    previous = s;
    stack.advance(context);
    ++ticks;
  }
  EXPECT_NEAR(ticks, 100, 1);
  EXPECT_FALSE(stack.placement(task).writes());
}

TEST(Stack, RemovingOrAddingALowerTaskLeavesHigherResidualsUnchanged) {
  // Drive toward a target outside the Cartesian box so that the target level keeps a residual.
  DefaultStackOptions options;
  options.fade_time = 0.0;
  options.target.smoothing_time = 0.0;  // the extra advance() calls below must not move it
  DefaultStackIds ids;
  Controller controller(panda(), make_default_stack(panda(), options, &ids),
                        testing::kinematic_settings());
  testing::KinematicLoop loop(controller);
  auto& target = static_cast<tasks::TargetTask&>(controller.stack().task(ids.target));
  target.set_target(testing::home_orientation_at({0.95, 0.2, 0.3}));
  Stack& stack = controller.stack();
  solver::HlspProblem problem(stack.capacity());
  solver::HlspSolver solver(stack.capacity());
  // The levels above the posture: hard, torque, clik, target.
  const int target_level = stack.find_level("target");
  ASSERT_EQ(target_level, 3);
  for (int k = 0; k < 1500; ++k) {
    ASSERT_FALSE(is_fault(loop.step()));
    if (k % 100 != 99) continue;
    const tasks::TickContext& context = controller.data().context;
    double with[4], without[4];
    stack.insert(ids.posture, stack.find_level("posture"));
    stack.finish_transition();
    stack.advance(context);
    ASSERT_EQ(stack.assemble(context, false, problem), solver::HlspError::kNone);
    const solver::HlspResult& r1 = solver.solve(problem);
    for (int level = 0; level <= target_level; ++level) with[level] = r1.levels[level].violation;
    stack.remove(ids.posture);
    stack.advance(context);
    ASSERT_EQ(stack.assemble(context, false, problem), solver::HlspError::kNone);
    const solver::HlspResult& r2 = solver.solve(problem);
    for (int level = 0; level <= target_level; ++level) {
      without[level] = r2.levels[level].violation;
    }
    for (int level = 0; level <= target_level; ++level) {
      EXPECT_NEAR(with[level], without[level], 1e-9) << "level " << level << " tick " << k;
    }
    // The target level is really in conflict with the box (its residual is not zero).
    if (k > 1000) {
      EXPECT_GT(with[target_level], 1e-6);
    }
    stack.insert(ids.posture, stack.find_level("posture"));
    stack.advance(context);
  }
}

}  // namespace
}  // namespace ahqp::controller
