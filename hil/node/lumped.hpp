// The true lumped disturbance of the paper's eq (7), as the ESO of eq (8) sees it, from the
// plant's truth and a reference:
//   xi = J_nominal dw_e/dt - Gamma,   w_e = w - w_r,   w_r = R(q_DB)^T w_d,   q_DB = q_WD^-1 q_WB,
//   dw_e/dt = dw/dt - R(q_DB)^T dw_d/dt + w_e x w_r          (dw/dt: the true dynamics)
// The same expression as plant::Plant::lumped_disturbance_Nm, for states that come out of a log
// or whose reference is not the plant's (the controller's, in a HIL run). Pure, RT-safe.
#pragma once

#include "control/quaternion.hpp"

namespace adrc::hil {

inline control::Vec3 lumped_disturbance_Nm(const control::Quat& q_WB, const control::Vec3& w_WB_B,
                                           const control::Vec3& dw_WB_B, const control::Quat& q_WD,
                                           const control::Vec3& w_d_D, const control::Vec3& dw_d_D,
                                           const control::Mat3& J_nominal,
                                           const control::Vec3& gamma_B_Nm) noexcept {
  const control::Quat q_DB =
      control::quat_multiply(control::quat_conjugate(q_WD.normalized()), q_WB);
  const control::Mat3 R_DB = control::rotation_matrix(q_DB);
  const control::Vec3 w_r = R_DB.transpose() * w_d_D;
  const control::Vec3 w_e = w_WB_B - w_r;
  const control::Vec3 dw_e = dw_WB_B - R_DB.transpose() * dw_d_D + w_e.cross(w_r);
  return J_nominal * dw_e - gamma_B_Nm;
}

}  // namespace adrc::hil
