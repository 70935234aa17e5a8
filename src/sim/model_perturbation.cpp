#include "model_perturbation.hpp"

#include <ahqp/sim/plant_status.hpp>

#include <Eigen/Eigenvalues>

#include <random>
#include <string>

namespace ahqp::sim::detail {

namespace {

Eigen::Matrix3d rotation_of(const mjtNum* quat) {
  return Eigen::Quaterniond(quat[0], quat[1], quat[2], quat[3]).normalized().toRotationMatrix();
}

// Inertia about a point displaced by r from the COM (parallel-axis theorem).
Eigen::Matrix3d shifted(double mass, const Eigen::Vector3d& r) {
  return mass * (r.squaredNorm() * Eigen::Matrix3d::Identity() - r * r.transpose());
}

}  // namespace

BodyInertial read_inertial(const mjModel* m, int body) {
  BodyInertial out;
  out.mass = m->body_mass[body];
  out.com = Eigen::Map<const Eigen::Vector3d>(m->body_ipos + 3 * body);
  const Eigen::Matrix3d R = rotation_of(m->body_iquat + 4 * body);
  const Eigen::Vector3d principal(m->body_inertia + 3 * body);
  out.inertia = R * principal.asDiagonal() * R.transpose();
  return out;
}

void write_inertial(mjModel* m, int body, const BodyInertial& inertial) {
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(inertial.inertia);
  Eigen::Matrix3d axes = eig.eigenvectors();
  if (axes.determinant() < 0.0) axes.col(2) = -axes.col(2);
  const Eigen::Quaterniond q(axes);
  m->body_mass[body] = inertial.mass;
  for (int k = 0; k < 3; ++k) {
    m->body_ipos[3 * body + k] = inertial.com[k];
    m->body_inertia[3 * body + k] = eig.eigenvalues()[k];
  }
  m->body_iquat[4 * body + 0] = q.w();
  m->body_iquat[4 * body + 1] = q.x();
  m->body_iquat[4 * body + 2] = q.y();
  m->body_iquat[4 * body + 3] = q.z();
}

BodyInertial add_payload(const mjModel* m, const BodyInertial& body, int site,
                         const robot::Payload& payload) {
  if (payload.mass <= 0.0) return body;
  const Eigen::Matrix3d R_BS = rotation_of(m->site_quat + 4 * site);
  const Eigen::Vector3d p_BS(m->site_pos + 3 * site);
  const Eigen::Vector3d payload_com = p_BS + R_BS * payload.com;
  const Eigen::Matrix3d payload_inertia = R_BS * payload.inertia * R_BS.transpose();

  BodyInertial out;
  out.mass = body.mass + payload.mass;
  out.com = (body.mass * body.com + payload.mass * payload_com) / out.mass;
  out.inertia = body.inertia + shifted(body.mass, body.com - out.com) + payload_inertia +
                shifted(payload.mass, payload_com - out.com);
  return out;
}

void perturb_links(mjModel* m, const PlantPerturbation& perturbation,
                   const std::vector<int>& arm_bodies, const std::vector<int>& arm_dofs) {
  const std::size_t n = arm_bodies.size();
  if (!perturbation.link_mass_scale.empty() && perturbation.link_mass_scale.size() != n) {
    throw PlantSetupError("PlantSettings.perturbation.link_mass_scale: " +
                          std::to_string(perturbation.link_mass_scale.size()) +
                          " entries, expected one per arm joint (" + std::to_string(n) + ")");
  }
  if (!perturbation.frictionloss.empty() && perturbation.frictionloss.size() != n) {
    throw PlantSetupError("PlantSettings.perturbation.frictionloss: " +
                          std::to_string(perturbation.frictionloss.size()) +
                          " entries, expected one per arm joint (" + std::to_string(n) + ")");
  }
  std::mt19937_64 rng(perturbation.link_mass_seed);
  const double f = perturbation.link_mass_random_fraction;
  std::uniform_real_distribution<double> uniform(1.0 - f, 1.0 + f);
  for (std::size_t i = 0; i < n; ++i) {
    double scale = perturbation.link_mass_scale.empty() ? 1.0 : perturbation.link_mass_scale[i];
    if (f > 0.0) scale *= uniform(rng);
    const int b = arm_bodies[i];
    m->body_mass[b] *= scale;
    for (int k = 0; k < 3; ++k) m->body_inertia[3 * b + k] *= scale;
    if (!perturbation.frictionloss.empty()) {
      m->dof_frictionloss[arm_dofs[i]] = perturbation.frictionloss[i];
    }
  }
}

}  // namespace ahqp::sim::detail
