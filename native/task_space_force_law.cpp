// ForceLaw (task_space_laws.hpp): what the parallel and hybrid laws share, the desired-force
// table, the update clock, the held force error and the logged values.

#include <stdexcept>
#include <string>

#include "task_space_laws.hpp"

namespace puma_native {

ForceLaw::ForceLaw(Plant& plant, py::ssize_t frame_joint, const Array& frame_rotation, const Array& frame_translation,
                   double singular_threshold, double singular_damping, const Array& p_d, const Array& v_d,
                   const Array& a_d, const Array& f_d)
    : TaskSpaceLaw(plant, frame_joint, frame_rotation, frame_translation, singular_threshold, singular_damping, p_d,
                   v_d, a_d),
      f_d_(row_table(f_d, "f_d")) {
  if (f_d_.rows() != p_d_.rows()) throw std::invalid_argument("f_d must have one row per control instant");
}

void ForceLaw::reset_force_law(double t0, const Eigen::Vector3d& force) {
  finite_force(force);
  t_last_ = t0;
  held_error_.setZero();
  for (Eigen::Vector3d* logged : {&p_desired_, &p_error_, &f_desired_, &f_measured_, &f_error_}) {
    logged->setConstant(not_a_number);
  }
}

double ForceLaw::begin_update(py::ssize_t m, double t, const Eigen::Vector3d& measured) const {
  check_instant(m);
  finite_force(measured);
  const double dt = t - t_last_;
  if (dt < 0.0) throw std::invalid_argument("update at t = " + std::to_string(t) + " s is before the previous one");
  return dt;
}

void ForceLaw::log_force_law(const Eigen::Vector3d& p_desired, const Eigen::Vector3d& p_error,
                             const Eigen::Vector3d& f_desired, const Eigen::Vector3d& f_measured,
                             const Eigen::Vector3d& f_error) {
  p_desired_ = p_desired, p_error_ = p_error;
  f_desired_ = f_desired, f_measured_ = f_measured, f_error_ = f_error;
}

void ForceLaw::write_force_state(py::dict& out) const {
  out["t_last"] = t_last_;
  out["held_error"] = array3(held_error_);
  out["p_desired"] = array3(p_desired_);
  out["p_error"] = array3(p_error_);
  out["force_desired"] = array3(f_desired_);
  out["force_measured"] = array3(f_measured_);
  out["force_error"] = array3(f_error_);
  out["singular"] = singular_;
  out["min_singular_value"] = sigma_min_;
}

}  // namespace puma_native
