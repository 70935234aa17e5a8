// The target task (12) with a convergence gain: x_d is driven toward a target pose x_t.
#pragma once

#include <ahqp/tasks/task.hpp>

#include <limits>

namespace ahqp::tasks {

struct TargetTaskSettings {
  double K_t = 4.0;                ///< convergence gain (1/s); the literal (12) is K_t = 1/Δt
  double max_linear_speed = 0.5;   ///< m/s cap on the requested ẋ_d (inf: none)
  double max_angular_speed = 1.0;  ///< rad/s cap on the requested angular ẋ_d (inf: none)
  /// Time constant (s) of the first-order filter through which a changed target reaches the rows,
  /// so that set_target() never makes the requested ẋ_d jump; 0 applies a new target at once.
  double smoothing_time = 0.2;
  /// 1 (default): that filter is first order, so at a target change the filtered target's velocity
  /// steps and the requested ẋ_d's acceleration with it (box-filling: ẋ_d's second difference
  /// 0.6–2.3 mm/s, q̇_d's on the jerk limit at its target changes). 2: two first-order stages of
  /// smoothing_time / 2 each (critically damped, the same mean delay): the filtered target starts
  /// with zero velocity, and the requested ẋ_d changes without a step of its acceleration.
  int smoothing_stages = 1;
  /// m: largest lead of x_d over the tool x_a (linear part) that the task still increases.
  /// Blocked by a contact or a person, x_d then stops within max_lead of the tool instead of
  /// running on to the target, so the CLIK (10) does not wind q_d up at K_p ‖x_d − x_a‖ while the
  /// supervisor's dwell and fade pass. inf: no bound. How, see lead_time.
  double max_lead = std::numeric_limits<double>::infinity();
  /// s. 0 (default): beyond max_lead the component of the requested ẋ_d that would increase
  /// ‖x_d − x_a‖ is removed (the rest, and any motion back towards x_a, is kept) — on/off, so ẋ_d
  /// chatters on the jerk limit while the bound is met (a person holding the tool during a reach,
  /// issue 12.6). > 0: a bound continuous in the lead: with d = ‖x_d − x_a‖ and u its direction,
  /// u·ẋ_d is kept at most at u·ẋ_a + (max_lead² − d²) / (2 lead_time d) (and at least 0;
  /// ≈ (max_lead − d) / lead_time near max_lead), so the lead approaches max_lead with this time
  /// constant and is never increased beyond it. docs/controller.md, "Bounded lead of x_d".
  double lead_time = 0.0;
};

/// Augmented layout only (0 rows in the classical one):
///   [0  I Δt] χ = Δt · sat(K_t (x_t ⊖ x_d(t−Δt)))           (m rows)
/// where sat() caps the linear and angular parts at the maximum speeds, and x_t is the filtered
/// target; with a finite max_lead the linear part is then kept from increasing a lead of x_d over
/// x_a beyond max_lead. The orientation rows (m = 6) use the rotation vector of R_t R_dᵀ.
class TargetTask final : public Task {
 public:
  using Task::as_target;  // and its const form
  TargetTask* as_target() override { return this; }
  explicit TargetTask(const Eigen::Isometry3d& X_Wt = Eigen::Isometry3d::Identity(),
                      const TargetTaskSettings& settings = {}, std::string name = "target");

  RowCounts row_counts(const VariableLayout& layout) const override;
  void advance(const TickContext& context) override;
  void write(const TickContext& context, TaskRows& rows) const override;

  /// The commanded target; the rows follow it through the smoothing filter.
  void set_target(const Eigen::Isometry3d& X_Wt);
  /// Sets both the commanded and the filtered target (a jump: use at setup or when re-anchoring).
  void reset_target(const Eigen::Isometry3d& X_Wt);
  const Eigen::Isometry3d& target() const { return X_Wt_; }
  const Eigen::Isometry3d& filtered_target() const { return X_Wt_filtered_; }

  TargetTaskSettings& settings() { return settings_; }
  const TargetTaskSettings& settings() const { return settings_; }

 private:
  Eigen::Isometry3d X_Wt_;
  Eigen::Isometry3d X_Wt_filtered_;
  Eigen::Isometry3d X_Wt_stage_;  // the first stage's output (smoothing_stages = 2)
  TargetTaskSettings settings_;
};

}  // namespace ahqp::tasks
