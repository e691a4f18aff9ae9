// The step with an environment of environment.hpp: Simulator._derivative's stages
// (puma_control/simulation/simulator.py) under integrators.py's rk4_step and
// semi_implicit_euler_step, on y = [q, v, state], in their arithmetic order:
//
//     stage:   J, x at (q, v);  f_ext, state rate = environment(t, x, state);
//              q'' = ABA(q, v, tau + J^T f_ext)
//     rk4:     y + (dt / 6) ((k1 + 2 (k2 + k3)) + k4), stages at t, t + dt/2, t + dt/2, t + dt
//     euler:   v+ = v + dt q'',  state+ = state + dt rate,  q+ = q + dt v+

#include <cstring>

#include "environment.hpp"

namespace puma_native {

EnvironmentStep::EnvironmentStep(Plant& plant, const Environment& environment, const FrameOnJoint& frame)
    : plant_(plant), environment_(environment), frame_(frame) {
  const int n = plant.nv(), size = environment.state_size();
  for (Vector* buffer : {&rate_, &r2_, &r3_, &r4_, &s_stage_}) buffer->resize(size);
  for (Vector* buffer : {&a1_, &a2_, &a3_, &a4_, &v2_, &v3_, &v4_, &q_stage_, &generalized_}) buffer->resize(n);
  jacobian_.setZero(6, n);
  stage_jacobian_.setZero(6, n);
}

void EnvironmentStep::interaction(double t, const ConstRef& q, const ConstRef& v, const double* state,
                                  EndEffector& ee, Matrix6X& jacobian, Vector6& wrench, Vector6& contact,
                                  double* rate) {
  plant_.frame_pose_and_jacobian(q, frame_, ee.rotation, ee.position, jacobian);
  Vector6 twist;  // J v, each component summed in joint order
  for (int row = 0; row < 6; ++row) {
    double sum = 0.0;
    for (int i = 0; i < v.size(); ++i) sum += jacobian(row, i) * v[i];
    twist[row] = sum;
  }
  ee.velocity = twist.head<3>();
  ee.angular_velocity = twist.tail<3>();
  environment_.evaluate(t, ee, state, wrench, contact, rate);
}

void EnvironmentStep::observe(double t, const ConstRef& q, const ConstRef& v, const double* state) {
  interaction(t, q, v, state, ee_, jacobian_, wrench_, contact_, rate_.data());
}

void EnvironmentStep::accelerations(const ConstRef& q, const ConstRef& v, const ConstRef& tau,
                                    const Matrix6X& jacobian, const Vector6& wrench, Vector& a) {
  for (int i = 0; i < q.size(); ++i) {  // tau + J^T f_ext, each product summed over the wrench's rows
    double sum = 0.0;
    for (int row = 0; row < 6; ++row) sum += jacobian(row, i) * wrench[row];
    generalized_[i] = tau[i] + sum;
  }
  a = plant_.aba(q, v, generalized_);
}

void EnvironmentStep::stage(double t, const ConstRef& q, const ConstRef& v, const Vector& state, const ConstRef& tau,
                            Vector& a, Vector& rate) {
  interaction(t, q, v, state.data(), stage_ee_, stage_jacobian_, stage_wrench_, stage_contact_, rate.data());
  accelerations(q, v, tau, stage_jacobian_, stage_wrench_, a);
}

void EnvironmentStep::integrate(double t, const ConstRef& q, const ConstRef& v, const double* state,
                                const ConstRef& tau, Eigen::Ref<Vector> q_next, Eigen::Ref<Vector> v_next,
                                double* state_next) {
  const int size = environment_.state_size();
  const ConstVectorMap s(state, size);
  VectorMap s_next(state_next, size);
  const double dt = plant_.dt();
  accelerations(q, v, tau, jacobian_, wrench_, a1_);  // the first stage: the observed interaction
  if (!plant_.rk4()) {
    v_next = v + dt * a1_;
    s_next = s + dt * rate_;
    q_next = q + dt * v_next;
    return;
  }
  const double half = 0.5 * dt, sixth = dt / 6.0;
  v2_ = v + half * a1_;
  q_stage_ = q + half * v;
  s_stage_ = s + half * rate_;
  stage(t + half, q_stage_, v2_, s_stage_, tau, a2_, r2_);
  v3_ = v + half * a2_;
  q_stage_ = q + half * v2_;
  s_stage_ = s + half * r2_;
  stage(t + half, q_stage_, v3_, s_stage_, tau, a3_, r3_);
  v4_ = v + dt * a3_;
  q_stage_ = q + dt * v3_;
  s_stage_ = s + dt * r3_;
  stage(t + dt, q_stage_, v4_, s_stage_, tau, a4_, r4_);
  q_next = q + sixth * ((v + 2.0 * (v2_ + v3_)) + v4_);
  v_next = v + sixth * ((a1_ + 2.0 * (a2_ + a3_)) + a4_);
  s_next = s + sixth * ((rate_ + 2.0 * (r2_ + r3_)) + r4_);
}

}  // namespace puma_native
