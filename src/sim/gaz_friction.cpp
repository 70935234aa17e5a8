#include <ahqp/sim/gaz_friction.hpp>

#include <cmath>

namespace ahqp::sim {

GazFriction GazFriction::panda() {
  // Gaz et al., IEEE RA-L 2019, identified friction parameters (panda-parameters.md, table 8).
  GazFriction f;
  f.phi1 << 0.54615, 0.87224, 0.64068, 1.2794, 0.83904, 0.30301, 0.56489;
  f.phi2 << 5.1181, 9.0657, 10.136, 5.5903, 8.3469, 17.133, 10.336;
  f.phi3 << 0.039533, 0.025882, -0.04607, 0.036194, 0.026226, -0.021047, 0.0035526;
  return f;
}

double GazFriction::torque(int i, double dq) const {
  const double a = phi1[i], b = phi2[i], c = phi3[i];
  return a / (1.0 + std::exp(-b * (dq + c))) - a / (1.0 + std::exp(-b * c));
}

}  // namespace ahqp::sim
