// The plant of plant.hpp on Pinocchio's header-only algorithms, over a pinocchio::Model built
// from the Python model's arrays (puma_control/simulation/native.py: joint kinds and axes,
// placements, inertias, armature, gravity), so nothing crosses the Boost.Python boundary of
// the installed `pin`. Only trees of revolute and prismatic joints (nq == nv) are built;
// anything else is refused and the simulator keeps its Python path. The arithmetic follows
// puma_control/simulation/integrators.py and the Python law in their order (compiled with
// -ffp-contract=off: no fused multiply-add), so the numbers are the same.

#include "plant.hpp"

#include <pybind11/stl.h>

#include "arm_model.hpp"

#include <cmath>
#include <limits>
#include <stdexcept>

#include "pinocchio/algorithm/aba.hpp"
#include "pinocchio/algorithm/compute-all-terms.hpp"
#include "pinocchio/algorithm/crba.hpp"
#include "pinocchio/algorithm/frames.hpp"
#include "pinocchio/algorithm/jacobian.hpp"
#include "pinocchio/algorithm/kinematics.hpp"
#include "pinocchio/algorithm/rnea.hpp"

namespace puma_native {

namespace {

JointModel make_joint(const std::string& kind, const Eigen::Vector3d& axis) {
  if (kind == "JointModelRX") return Joints::JointModelRX();
  if (kind == "JointModelRY") return Joints::JointModelRY();
  if (kind == "JointModelRZ") return Joints::JointModelRZ();
  if (kind == "JointModelRevoluteUnaligned") return Joints::JointModelRevoluteUnaligned(axis);
  if (kind == "JointModelPX") return Joints::JointModelPX();
  if (kind == "JointModelPY") return Joints::JointModelPY();
  if (kind == "JointModelPZ") return Joints::JointModelPZ();
  if (kind == "JointModelPrismaticUnaligned") return Joints::JointModelPrismaticUnaligned(axis);
  throw std::invalid_argument("the native plant step has no joint of kind " + kind);
}


}  // namespace

const double* checked(const Array& array, py::ssize_t size, const char* name) {
  if (array.size() != size) {
    throw std::invalid_argument(std::string(name) + " has " + std::to_string(array.size()) + " numbers, expected " +
                                std::to_string(size));
  }
  return array.data();
}

Plant::Plant(const std::vector<int>& parents, const std::vector<std::string>& kinds, const Array& axes,
             const Array& rotations, const Array& translations, const Array& masses, const Array& levers,
             const Array& inertias, const Array& armature, const Array& gravity)
    : pin_(std::make_unique<Pinocchio>()) {
  Model& model = pin_->model;
  const py::ssize_t n = static_cast<py::ssize_t>(kinds.size());
  if (n == 0 || static_cast<py::ssize_t>(parents.size()) != n) {
    throw std::invalid_argument("parents and kinds must have one entry per joint (at least one)");
  }
  const double* axis = checked(axes, 3 * n, "axes");
  const double* rotation = checked(rotations, 9 * n, "rotations");
  const double* translation = checked(translations, 3 * n, "translations");
  const double* mass = checked(masses, n, "masses");
  const double* lever = checked(levers, 3 * n, "levers");
  const double* inertia = checked(inertias, 9 * n, "inertias");
  for (py::ssize_t i = 0; i < n; ++i) {
    if (parents[i] < 0 || parents[i] > i) throw std::invalid_argument("parents must list earlier joints (0: world)");
    Eigen::Matrix3d r = Eigen::Map<const Eigen::Matrix<double, 3, 3, Eigen::RowMajor>>(rotation + 9 * i);
    pinocchio::SE3 placement(r, Eigen::Map<const Eigen::Vector3d>(translation + 3 * i));
    const auto id = model.addJoint(static_cast<pinocchio::JointIndex>(parents[i]),
                                   make_joint(kinds[i], Eigen::Map<const Eigen::Vector3d>(axis + 3 * i)), placement,
                                   "joint" + std::to_string(i + 1));
    Eigen::Matrix3d about_com = Eigen::Map<const Eigen::Matrix<double, 3, 3, Eigen::RowMajor>>(inertia + 9 * i);
    model.inertias[id] = pinocchio::Inertia(mass[i], Eigen::Map<const Eigen::Vector3d>(lever + 3 * i),
                                            pinocchio::Symmetric3(about_com));
  }
  if (model.nq != model.nv) throw std::invalid_argument("the native plant step needs nq == nv");
  model.armature = ConstVectorMap(checked(armature, model.nv, "armature"), model.nv);
  model.gravity.linear(Eigen::Map<const Eigen::Vector3d>(checked(gravity, 3, "gravity")));
  model.gravity.angular().setZero();
  pin_->data = std::make_unique<Data>(model);
  const int nv = model.nv;
  for (Vector* buffer : {&a1_, &a2_, &a3_, &a4_, &v2_, &v3_, &v4_, &stage_}) buffer->resize(nv);
  lower_ = Vector::Constant(nv, -std::numeric_limits<double>::infinity());
  upper_ = Vector::Constant(nv, std::numeric_limits<double>::infinity());
}

Plant::~Plant() = default;

int Plant::nv() const { return pin_->model.nv; }

int Plant::njoints() const { return pin_->model.njoints; }

const Vector& Plant::aba(const ConstRef& q, const ConstRef& v, const ConstRef& tau) {
  return pinocchio::aba(pin_->model, *pin_->data, q, v, tau);
}

const Vector& Plant::rnea(const ConstRef& q, const ConstRef& v, const ConstRef& a) {
  return pinocchio::rnea(pin_->model, *pin_->data, q, v, a);
}

const Matrix& Plant::mass_matrix(const ConstRef& q) {
  pin_->mass = pinocchio::crba(pin_->model, *pin_->data, q);
  pin_->mass.triangularView<Eigen::StrictlyLower>() = pin_->mass.transpose();  // crba fills the upper triangle
  return pin_->mass;
}

void Plant::frame_pose_and_jacobian(const ConstRef& q, const FrameOnJoint& frame, Eigen::Matrix3d& rotation,
                                    Eigen::Vector3d& position, Matrix6X& jacobian) {
  const Model& model = pin_->model;
  Data& data = *pin_->data;
  const pinocchio::SE3 placement(frame.rotation, frame.translation);
  const auto id = static_cast<pinocchio::JointIndex>(frame.joint);
  pinocchio::computeJointJacobians(model, data, q);
  const pinocchio::SE3 pose = data.oMi[id] * placement;
  rotation = pose.rotation();
  position = pose.translation();
  jacobian.setZero(6, model.nv);
  pinocchio::getFrameJacobian(model, data, id, placement, pinocchio::LOCAL_WORLD_ALIGNED, jacobian);
}

void Plant::frame_terms(const ConstRef& q, const ConstRef& v, const FrameOnJoint& frame, FrameTerms& out) {
  const Model& model = pin_->model;
  Data& data = *pin_->data;
  const pinocchio::SE3 placement(frame.rotation, frame.translation);
  const auto id = static_cast<pinocchio::JointIndex>(frame.joint);
  pinocchio::computeAllTerms(model, data, q, v);  // kinematics at zero joint acceleration
  const pinocchio::SE3 pose = data.oMi[id] * placement;
  out.rotation = pose.rotation();
  out.position = pose.translation();
  out.jacobian.setZero(6, model.nv);
  pinocchio::getFrameJacobian(model, data, id, placement, pinocchio::LOCAL_WORLD_ALIGNED, out.jacobian);
  out.jacobian_dot_v =
      pinocchio::getFrameClassicalAcceleration(model, data, id, placement, pinocchio::LOCAL_WORLD_ALIGNED).toVector();
  out.mass_matrix = data.M;
  out.mass_matrix.triangularView<Eigen::StrictlyLower>() = out.mass_matrix.transpose();
  out.nonlinear_effects = data.nle;
  out.gravity = data.g;
}

void Plant::configure(const std::string& integrator, double dt, double max_speed, const Array& lower,
                      const Array& upper) {
  if (integrator == "rk4") {
    rk4_ = true;
  } else if (integrator == "semi_implicit_euler") {
    rk4_ = false;
  } else {
    throw std::invalid_argument("the native plant step has no integrator " + integrator);
  }
  dt_ = dt;
  max_speed_ = max_speed;
  lower_ = map(lower, "lower");
  upper_ = map(upper, "upper");
}

void Plant::integrate(const ConstRef& q, const ConstRef& v, const ConstRef& torque, Eigen::Ref<Vector> q_next,
                      Eigen::Ref<Vector> v_next) {
  const Model& model = pin_->model;
  Data& data = *pin_->data;
  const double dt = dt_;
  if (rk4_) {
    const double half = 0.5 * dt, sixth = dt / 6.0;
    a1_ = pinocchio::aba(model, data, q, v, torque);
    v2_ = v + half * a1_;
    stage_ = q + half * v;
    a2_ = pinocchio::aba(model, data, stage_, v2_, torque);
    v3_ = v + half * a2_;
    stage_ = q + half * v2_;
    a3_ = pinocchio::aba(model, data, stage_, v3_, torque);
    v4_ = v + dt * a3_;
    stage_ = q + dt * v3_;
    a4_ = pinocchio::aba(model, data, stage_, v4_, torque);
    q_next = q + sixth * ((v + 2.0 * (v2_ + v3_)) + v4_);
    v_next = v + sixth * ((a1_ + 2.0 * (a2_ + a3_)) + a4_);
  } else {
    a1_ = pinocchio::aba(model, data, q, v, torque);
    v_next = v + dt * a1_;
    q_next = q + dt * v_next;
  }
}

int Plant::status(const ConstRef& q, const ConstRef& v) const {
  int status = 0;
  for (int i = 0; i < q.size(); ++i) {
    if (!std::isfinite(q[i]) || !(std::abs(v[i]) <= max_speed_)) return 1;
    if (q[i] > upper_[i] || q[i] < lower_[i]) status = 2;
  }
  return status;
}

Array Plant::aba_py(const Array& q, const Array& v, const Array& tau) {
  return copy(aba(map(q, "q"), map(v, "v"), map(tau, "tau")));
}

Array Plant::rnea_py(const Array& q, const Array& v, const Array& a) {
  return copy(rnea(map(q, "q"), map(v, "v"), map(a, "a")));
}

int Plant::step(Array& qs, Array& vs, py::ssize_t k, const Array& tau) {
  const int n = nv();
  if (qs.ndim() != 2 || vs.ndim() != 2 || qs.shape(1) != n || vs.shape(1) != n || k < 0 || k + 1 >= qs.shape(0) ||
      k + 1 >= vs.shape(0)) {
    throw std::invalid_argument("qs and vs must be (rows, nv) arrays with rows k and k + 1");
  }
  VectorMap q_next(qs.mutable_data(k + 1, 0), n), v_next(vs.mutable_data(k + 1, 0), n);
  integrate(ConstVectorMap(qs.data(k, 0), n), ConstVectorMap(vs.data(k, 0), n), map(tau, "tau"), q_next, v_next);
  return status(q_next, v_next);
}

void Plant::frame_positions_and_velocities(const Array& qs, const Array& vs, py::ssize_t rows, py::ssize_t joint,
                                           const Array& rotation, const Array& translation, Array& positions,
                                           Array& velocities) {
  const Model& model = pin_->model;
  Data& data = *pin_->data;
  const int n = model.nv;
  if (qs.ndim() != 2 || vs.ndim() != 2 || qs.shape(1) != n || vs.shape(1) != n || qs.shape(0) < rows ||
      vs.shape(0) < rows || positions.ndim() != 2 || velocities.ndim() != 2 || positions.shape(1) != 3 ||
      velocities.shape(1) != 3 || positions.shape(0) < rows || velocities.shape(0) < rows) {
    throw std::invalid_argument("frame_positions_and_velocities: inconsistent shapes");
  }
  const FrameOnJoint frame = frame_on_joint(joint, rotation, translation);
  const pinocchio::SE3 placement(frame.rotation, frame.translation);
  const auto id = static_cast<pinocchio::JointIndex>(frame.joint);
  for (py::ssize_t k = 0; k < rows; ++k) {
    pinocchio::forwardKinematics(model, data, ConstVectorMap(qs.data(k, 0), n), ConstVectorMap(vs.data(k, 0), n));
    Eigen::Map<Eigen::Vector3d>(positions.mutable_data(k, 0)) = (data.oMi[id] * placement).translation();
    Eigen::Map<Eigen::Vector3d>(velocities.mutable_data(k, 0)) =
        pinocchio::getFrameVelocity(model, data, id, placement, pinocchio::LOCAL_WORLD_ALIGNED).linear();
  }
}

py::tuple Plant::frame_terms_py(const Array& q, const Array& v, py::ssize_t joint, const Array& rotation,
                                const Array& translation) {
  FrameTerms terms;
  frame_terms(map(q, "q"), map(v, "v"), frame_on_joint(joint, rotation, translation), terms);
  const Eigen::Matrix<double, 3, 3, Eigen::RowMajor> r = terms.rotation;
  const Eigen::Matrix<double, 6, Eigen::Dynamic, Eigen::RowMajor> jacobian = terms.jacobian;
  const Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor> mass = terms.mass_matrix;
  return py::make_tuple(Array({3, 3}, r.data()), Array(3, terms.position.data()),
                        Array({py::ssize_t(6), py::ssize_t(nv())}, jacobian.data()),
                        Array(6, terms.jacobian_dot_v.data()),
                        Array({py::ssize_t(nv()), py::ssize_t(nv())}, mass.data()), copy(terms.nonlinear_effects),
                        copy(terms.gravity));
}

ConstVectorMap Plant::map(const Array& array, const char* name) const {
  return ConstVectorMap(checked(array, nv(), name), nv());
}

FrameOnJoint Plant::frame_on_joint(py::ssize_t joint, const Array& rotation, const Array& translation) const {
  if (joint < 0 || joint >= njoints()) throw std::invalid_argument("the frame's joint is not a joint of the plant");
  FrameOnJoint frame;
  frame.joint = static_cast<int>(joint);
  frame.rotation = Eigen::Map<const Eigen::Matrix<double, 3, 3, Eigen::RowMajor>>(checked(rotation, 9, "rotation"));
  frame.translation = Eigen::Map<const Eigen::Vector3d>(checked(translation, 3, "translation"));
  return frame;
}

Array copy(const Vector& vector) {
  Array out(vector.size());
  VectorMap(out.mutable_data(), vector.size()) = vector;
  return out;
}

void bind_plant(py::module_& module) {
  py::class_<Plant>(module, "Plant")
      .def(py::init<const std::vector<int>&, const std::vector<std::string>&, const Array&, const Array&,
                    const Array&, const Array&, const Array&, const Array&, const Array&, const Array&>(),
           py::arg("parents"), py::arg("kinds"), py::arg("axes"), py::arg("rotations"), py::arg("translations"),
           py::arg("masses"), py::arg("levers"), py::arg("inertias"), py::arg("armature"), py::arg("gravity"))
      .def_property_readonly("nv", &Plant::nv)
      .def("aba", &Plant::aba_py, py::arg("q"), py::arg("v"), py::arg("tau"))
      .def("rnea", &Plant::rnea_py, py::arg("q"), py::arg("v"), py::arg("a"))
      .def("frame_terms", &Plant::frame_terms_py, py::arg("q"), py::arg("v"), py::arg("joint"), py::arg("rotation"),
           py::arg("translation"))
      .def("configure", &Plant::configure, py::arg("integrator"), py::arg("dt"), py::arg("max_speed"),
           py::arg("lower"), py::arg("upper"))
      .def("frame_positions_and_velocities", &Plant::frame_positions_and_velocities, py::arg("qs"), py::arg("vs"),
           py::arg("rows"), py::arg("joint"), py::arg("rotation"), py::arg("translation"),
           py::arg("positions").noconvert(), py::arg("velocities").noconvert())
      .def("step", &Plant::step, py::arg("qs").noconvert(), py::arg("vs").noconvert(), py::arg("k"), py::arg("tau"));
}

}  // namespace puma_native
