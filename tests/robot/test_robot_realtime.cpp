// The per-tick functions never allocate: Eigen's malloc check is off, a global operator-new hook
// counts every C++ allocation around the calls, and (glibc) a malloc/calloc/realloc wrapper counts
// the C allocations, so MuJoCo's C code is covered too.
#include "panda_reference.hpp"

#include <ahqp/robot/robot_model.hpp>

#include <gtest/gtest.h>

#include <atomic>
#include <cstdlib>
#include <new>

namespace {
std::atomic<long> g_allocations{0};
std::atomic<long> g_c_allocations{0};
}  // namespace

// glibc's real allocator entry points; the wrappers below count and forward.
extern "C" {
void* __libc_malloc(std::size_t size);
void* __libc_calloc(std::size_t count, std::size_t size);
void* __libc_realloc(void* p, std::size_t size);
void* __libc_memalign(std::size_t alignment, std::size_t size);

void* malloc(std::size_t size) {
  g_c_allocations.fetch_add(1, std::memory_order_relaxed);
  return __libc_malloc(size);
}
void* calloc(std::size_t count, std::size_t size) {
  g_c_allocations.fetch_add(1, std::memory_order_relaxed);
  return __libc_calloc(count, size);
}
void* realloc(void* p, std::size_t size) {
  g_c_allocations.fetch_add(1, std::memory_order_relaxed);
  return __libc_realloc(p, size);
}
void* aligned_alloc(std::size_t alignment, std::size_t size) {
  g_c_allocations.fetch_add(1, std::memory_order_relaxed);
  return __libc_memalign(alignment, size);
}
}

void* operator new(std::size_t size) {
  g_allocations.fetch_add(1, std::memory_order_relaxed);
  if (void* p = std::malloc(size == 0 ? 1 : size)) return p;
  throw std::bad_alloc();
}
void* operator new[](std::size_t size) {
  return operator new(size);
}
void* operator new(std::size_t size, std::align_val_t align) {
  g_allocations.fetch_add(1, std::memory_order_relaxed);
  const std::size_t a = static_cast<std::size_t>(align);
  if (void* p = std::aligned_alloc(a, (size + a - 1) / a * a)) return p;
  throw std::bad_alloc();
}
void* operator new[](std::size_t size, std::align_val_t align) {
  return operator new(size, align);
}
void operator delete(void* p) noexcept {
  std::free(p);
}
void operator delete[](void* p) noexcept {
  std::free(p);
}
void operator delete(void* p, std::size_t) noexcept {
  std::free(p);
}
void operator delete[](void* p, std::size_t) noexcept {
  std::free(p);
}
void operator delete(void* p, std::align_val_t) noexcept {
  std::free(p);
}
void operator delete[](void* p, std::align_val_t) noexcept {
  std::free(p);
}
void operator delete(void* p, std::size_t, std::align_val_t) noexcept {
  std::free(p);
}
void operator delete[](void* p, std::size_t, std::align_val_t) noexcept {
  std::free(p);
}

namespace ref = panda_reference;
using ahqp::robot::Payload;
using ahqp::robot::PayloadError;
using ahqp::robot::RobotData;
using ahqp::robot::RobotModel;

namespace {

TEST(RobotRealtime, TickFunctionsDoNotAllocate) {
  const RobotModel model = RobotModel::load(ref::kPandaFile);
  RobotData data(model);
  const int n = model.num_joints();
  Eigen::VectorXd q = ref::ready_pose(), dq = Eigen::VectorXd::Constant(n, 0.3);
  Eigen::VectorXd ddq = Eigen::VectorXd::Constant(n, 1.0), tau(n);
  Eigen::MatrixXd J(6, n), J_point(6, n);
  Payload payload;
  payload.mass = 1.2;
  payload.com = Eigen::Vector3d(0.0, 0.01, 0.05);
  payload.inertia = Eigen::Vector3d(0.003, 0.003, 0.002).asDiagonal();
  const int tool = model.tool_frame(), link4 = model.frame_id("link4");
  double checksum = 0.0;

  const long before = g_allocations.load(), c_before = g_c_allocations.load();
  Eigen::internal::set_is_malloc_allowed(false);
  for (int tick = 0; tick < 100; ++tick) {
    q(0) = 0.001 * tick;
    payload.mass = 1.0 + 0.01 * tick;
    EXPECT_EQ(data.set_payload(payload), PayloadError::none);
    update(model, data, q, dq);
    const Eigen::Isometry3d X_WT = frame_pose(model, data, tool);
    frame_jacobian(model, data, tool, J);
    point_jacobian(model, data, link4, X_WT.translation(), J_point);
    inverse_dynamics(model, data, ddq, tau);
    checksum += tau.sum() + gravity(data).sum() + bias(data).sum() + mass_matrix(data)(0, 0) +
                J(0, 0) + J_point(1, 1);
  }
  Eigen::internal::set_is_malloc_allowed(true);
  const long after = g_allocations.load(), c_after = g_c_allocations.load();

  EXPECT_EQ(after - before, 0);
  EXPECT_EQ(c_after - c_before, 0);
  EXPECT_TRUE(std::isfinite(checksum));
  // The hooks see allocations at all (so the zeros above are meaningful): a new RobotData
  // allocates through operator new (Eigen, the impl) and through malloc (MuJoCo's mjData).
  const long probe = g_allocations.load(), c_probe = g_c_allocations.load();
  { const RobotData another(model); }
  EXPECT_GT(g_allocations.load(), probe);
  EXPECT_GT(g_c_allocations.load(), c_probe);
}

}  // namespace
