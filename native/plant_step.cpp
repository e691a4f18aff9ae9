// puma_control._native: the simulator's plant step (RK4 or semi-implicit Euler, torque held),
// the computed-torque law and the end-effector log, on Pinocchio's header-only algorithms, over
// a pinocchio::Model built from the Python model's arrays (puma_control/simulation/native.py:
// joint kinds and axes, placements, inertias, armature, gravity), so nothing crosses the
// Boost.Python boundary of the installed `pin`. Only trees of revolute and prismatic joints
// (nq == nv) are built; anything else is refused and the simulator keeps its Python path.
// The arithmetic follows puma_control/simulation/integrators.py and the Python law in their
// order (compiled with -ffp-contract=off: no fused multiply-add), so the numbers are the same.

#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <cmath>
#include <limits>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include "pinocchio/algorithm/aba.hpp"
#include "pinocchio/algorithm/frames.hpp"
#include "pinocchio/algorithm/kinematics.hpp"
#include "pinocchio/algorithm/rnea.hpp"
#include "pinocchio/multibody.hpp"

namespace py = pybind11;
using Array = py::array_t<double, py::array::c_style>;
using Vector = Eigen::VectorXd;
using VectorMap = Eigen::Map<Vector>;
using ConstVectorMap = Eigen::Map<const Vector>;

namespace {

// The joints of an arm of 1-DOF joints with nq == nv, and only those: every Pinocchio
// algorithm is a visitor over the joint variant, so a short list keeps the compile short.
template <typename Scalar, int Options>
struct ArmJointCollectionTpl {
  typedef pinocchio::JointModelRevoluteTpl<Scalar, Options, 0> JointModelRX;
  typedef pinocchio::JointModelRevoluteTpl<Scalar, Options, 1> JointModelRY;
  typedef pinocchio::JointModelRevoluteTpl<Scalar, Options, 2> JointModelRZ;
  typedef pinocchio::JointModelRevoluteUnalignedTpl<Scalar, Options> JointModelRevoluteUnaligned;
  typedef pinocchio::JointModelPrismaticTpl<Scalar, Options, 0> JointModelPX;
  typedef pinocchio::JointModelPrismaticTpl<Scalar, Options, 1> JointModelPY;
  typedef pinocchio::JointModelPrismaticTpl<Scalar, Options, 2> JointModelPZ;
  typedef pinocchio::JointModelPrismaticUnalignedTpl<Scalar, Options> JointModelPrismaticUnaligned;
  typedef boost::variant<JointModelRX, JointModelRY, JointModelRZ, JointModelRevoluteUnaligned, JointModelPX,
                         JointModelPY, JointModelPZ, JointModelPrismaticUnaligned>
      JointModelVariant;

  typedef pinocchio::JointDataRevoluteTpl<Scalar, Options, 0> JointDataRX;
  typedef pinocchio::JointDataRevoluteTpl<Scalar, Options, 1> JointDataRY;
  typedef pinocchio::JointDataRevoluteTpl<Scalar, Options, 2> JointDataRZ;
  typedef pinocchio::JointDataRevoluteUnalignedTpl<Scalar, Options> JointDataRevoluteUnaligned;
  typedef pinocchio::JointDataPrismaticTpl<Scalar, Options, 0> JointDataPX;
  typedef pinocchio::JointDataPrismaticTpl<Scalar, Options, 1> JointDataPY;
  typedef pinocchio::JointDataPrismaticTpl<Scalar, Options, 2> JointDataPZ;
  typedef pinocchio::JointDataPrismaticUnalignedTpl<Scalar, Options> JointDataPrismaticUnaligned;
  typedef boost::variant<JointDataRX, JointDataRY, JointDataRZ, JointDataRevoluteUnaligned, JointDataPX, JointDataPY,
                         JointDataPZ, JointDataPrismaticUnaligned>
      JointDataVariant;
};

typedef pinocchio::ModelTpl<double, 0, ArmJointCollectionTpl> Model;
typedef pinocchio::DataTpl<double, 0, ArmJointCollectionTpl> Data;
typedef pinocchio::JointModelTpl<double, 0, ArmJointCollectionTpl> JointModel;
typedef ArmJointCollectionTpl<double, 0> Joints;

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

const double* checked(const Array& array, py::ssize_t size, const char* name) {
  if (array.size() != size) {
    throw std::invalid_argument(std::string(name) + " has " + std::to_string(array.size()) + " numbers, expected " +
                                std::to_string(size));
  }
  return array.data();
}

class Plant {
 public:
  // parents[i], kinds[i], axes (n, 3), rotations (n, 3, 3), translations (n, 3): joint i + 1
  // and its placement in its parent joint's frame; masses (n), levers (n, 3) [m] and
  // rotational inertias about the COM (n, 3, 3) [kg m^2] of the body on joint i + 1;
  // armature (n) [kg m^2]; gravity (3) [m/s^2].
  Plant(const std::vector<int>& parents, const std::vector<std::string>& kinds, const Array& axes,
        const Array& rotations, const Array& translations, const Array& masses, const Array& levers,
        const Array& inertias, const Array& armature, const Array& gravity) {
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
      const auto id = model_.addJoint(static_cast<pinocchio::JointIndex>(parents[i]),
                                      make_joint(kinds[i], Eigen::Map<const Eigen::Vector3d>(axis + 3 * i)),
                                      placement, "joint" + std::to_string(i + 1));
      Eigen::Matrix3d about_com = Eigen::Map<const Eigen::Matrix<double, 3, 3, Eigen::RowMajor>>(inertia + 9 * i);
      model_.inertias[id] = pinocchio::Inertia(mass[i], Eigen::Map<const Eigen::Vector3d>(lever + 3 * i),
                                               pinocchio::Symmetric3(about_com));
    }
    if (model_.nq != model_.nv) throw std::invalid_argument("the native plant step needs nq == nv");
    model_.armature = ConstVectorMap(checked(armature, model_.nv, "armature"), model_.nv);
    model_.gravity.linear(Eigen::Map<const Eigen::Vector3d>(checked(gravity, 3, "gravity")));
    model_.gravity.angular().setZero();
    data_ = std::make_unique<Data>(model_);
    const int nv = model_.nv;
    for (Vector* buffer : {&a1_, &a2_, &a3_, &a4_, &v2_, &v3_, &v4_, &stage_}) buffer->resize(nv);
    lower_ = Vector::Constant(nv, -std::numeric_limits<double>::infinity());
    upper_ = Vector::Constant(nv, std::numeric_limits<double>::infinity());
  }

  int nv() const { return model_.nv; }

  Array aba(const Array& q, const Array& v, const Array& tau) {
    pinocchio::aba(model_, *data_, map(q, "q"), map(v, "v"), map(tau, "tau"));
    return copy(data_->ddq);
  }

  Array rnea(const Array& q, const Array& v, const Array& a) {
    pinocchio::rnea(model_, *data_, map(q, "q"), map(v, "v"), map(a, "a"));
    return copy(data_->tau);
  }

  // What step() does: "rk4" or "semi_implicit_euler", the step dt [s], the speed [rad/s]
  // above which a state counts as diverged, and the position limits (nv each; +-inf where a
  // joint has none).
  void configure(const std::string& integrator, double dt, double max_speed, const Array& lower, const Array& upper) {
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

  // One step from row k of qs and vs (shape (rows, nv)) into row k + 1 under the held tau.
  // Returns 0, 1 if the new state is not finite or a joint is faster than max_speed, 2 if it
  // is finite but a joint is outside its limits.
  int step(Array& qs, Array& vs, py::ssize_t k, const Array& tau) {
    const int n = model_.nv;
    if (qs.ndim() != 2 || vs.ndim() != 2 || qs.shape(1) != n || vs.shape(1) != n || k < 0 ||
        k + 1 >= qs.shape(0) || k + 1 >= vs.shape(0)) {
      throw std::invalid_argument("qs and vs must be (rows, nv) arrays with rows k and k + 1");
    }
    ConstVectorMap q(qs.data(k, 0), n), v(vs.data(k, 0), n);
    VectorMap q_next(qs.mutable_data(k + 1, 0), n), v_next(vs.mutable_data(k + 1, 0), n);
    const ConstVectorMap torque = map(tau, "tau");
    const double dt = dt_;
    if (rk4_) {
      const double half = 0.5 * dt, sixth = dt / 6.0;
      a1_ = pinocchio::aba(model_, *data_, q, v, torque);
      v2_ = v + half * a1_;
      stage_ = q + half * v;
      a2_ = pinocchio::aba(model_, *data_, stage_, v2_, torque);
      v3_ = v + half * a2_;
      stage_ = q + half * v2_;
      a3_ = pinocchio::aba(model_, *data_, stage_, v3_, torque);
      v4_ = v + dt * a3_;
      stage_ = q + dt * v3_;
      a4_ = pinocchio::aba(model_, *data_, stage_, v4_, torque);
      q_next = q + sixth * ((v + 2.0 * (v2_ + v3_)) + v4_);
      v_next = v + sixth * ((a1_ + 2.0 * (a2_ + a3_)) + a4_);
    } else {
      a1_ = pinocchio::aba(model_, *data_, q, v, torque);
      v_next = v + dt * a1_;
      q_next = q + dt * v_next;
    }
    int status = 0;
    for (int i = 0; i < n; ++i) {
      if (!std::isfinite(q_next[i]) || !(std::abs(v_next[i]) <= max_speed_)) return 1;
      if (q_next[i] > upper_[i] || q_next[i] < lower_[i]) status = 2;
    }
    return status;
  }

  // Computed torque tau = RNEA_law(q, v, a_d - kd (v - v_d) - kp (q - q_d)) at every control
  // row (k a multiple of control_steps; the reference at row k is row k / control_steps of
  // q_d, v_d, a_d), held over the steps in between, on this plant. Processes rows k_begin to
  // k_end (the control at each, then the step to the next unless it is last_row) and returns
  // (next row, status of step()); tau (nv) holds the torque in force, in and out.
  py::tuple run_computed_torque(Plant& law, Array& qs, Array& vs, Array& taus, Array& tau, const Array& q_d,
                                const Array& v_d, const Array& a_d, const Array& kp, const Array& kd,
                                py::ssize_t control_steps, py::ssize_t k_begin, py::ssize_t k_end,
                                py::ssize_t last_row) {
    const int n = model_.nv;
    if (law.nv() != n || taus.ndim() != 2 || taus.shape(1) != n || taus.shape(0) <= last_row || control_steps < 1 ||
        q_d.ndim() != 2 || q_d.shape(1) != n || v_d.ndim() != 2 || a_d.ndim() != 2 || v_d.shape(0) != q_d.shape(0) ||
        a_d.shape(0) != q_d.shape(0) || (last_row / control_steps) >= q_d.shape(0) || qs.shape(0) <= last_row ||
        k_begin < 0 || k_end > last_row || k_begin > k_end) {
      throw std::invalid_argument("run_computed_torque: inconsistent shapes or rows");
    }
    const ConstVectorMap gain_p = map(kp, "kp"), gain_d = map(kd, "kd");
    VectorMap held(tau.mutable_data(), n);
    checked(tau, n, "tau");
    for (py::ssize_t k = k_begin; k <= k_end; ++k) {
      if (k % control_steps == 0) {
        const py::ssize_t m = k / control_steps;
        ConstVectorMap q(qs.data(k, 0), n), v(vs.data(k, 0), n);
        ConstVectorMap qd(q_d.data(m, 0), n), vd(v_d.data(m, 0), n), ad(a_d.data(m, 0), n);
        law.stage_ = (ad - gain_d.cwiseProduct(v - vd)) - gain_p.cwiseProduct(q - qd);
        held = pinocchio::rnea(law.model_, *law.data_, q, v, law.stage_);
        VectorMap(taus.mutable_data(k, 0), n) = held;
      }
      if (k == last_row) return py::make_tuple(k + 1, 0);
      const int status = step(qs, vs, k, tau);
      if (status != 0) return py::make_tuple(k + 1, status);
    }
    return py::make_tuple(k_end + 1, 0);
  }

  // Origin [m] and linear velocity [m/s], world axes, of a frame fixed to joint `joint` at
  // `placement` (rotation (3, 3), translation (3)), at rows 0 to rows - 1 of qs and vs, into
  // positions and velocities (shape (>= rows, 3)): what the recorder logs after a run.
  void frame_positions_and_velocities(const Array& qs, const Array& vs, py::ssize_t rows, py::ssize_t joint,
                                      const Array& rotation, const Array& translation, Array& positions,
                                      Array& velocities) {
    const int n = model_.nv;
    if (qs.ndim() != 2 || vs.ndim() != 2 || qs.shape(1) != n || vs.shape(1) != n || qs.shape(0) < rows ||
        vs.shape(0) < rows || positions.ndim() != 2 || velocities.ndim() != 2 || positions.shape(1) != 3 ||
        velocities.shape(1) != 3 || positions.shape(0) < rows || velocities.shape(0) < rows || joint < 0 ||
        joint >= static_cast<py::ssize_t>(model_.njoints)) {
      throw std::invalid_argument("frame_positions_and_velocities: inconsistent shapes or joint");
    }
    const Eigen::Matrix3d r = Eigen::Map<const Eigen::Matrix<double, 3, 3, Eigen::RowMajor>>(checked(rotation, 9, "rotation"));
    const pinocchio::SE3 placement(r, Eigen::Map<const Eigen::Vector3d>(checked(translation, 3, "translation")));
    const auto id = static_cast<pinocchio::JointIndex>(joint);
    for (py::ssize_t k = 0; k < rows; ++k) {
      pinocchio::forwardKinematics(model_, *data_, ConstVectorMap(qs.data(k, 0), n), ConstVectorMap(vs.data(k, 0), n));
      Eigen::Map<Eigen::Vector3d>(positions.mutable_data(k, 0)) = (data_->oMi[id] * placement).translation();
      Eigen::Map<Eigen::Vector3d>(velocities.mutable_data(k, 0)) =
          pinocchio::getFrameVelocity(model_, *data_, id, placement, pinocchio::LOCAL_WORLD_ALIGNED).linear();
    }
  }

 private:
  ConstVectorMap map(const Array& array, const char* name) const {
    return ConstVectorMap(checked(array, model_.nv, name), model_.nv);
  }

  static Array copy(const Vector& vector) {
    Array out(vector.size());
    VectorMap(out.mutable_data(), vector.size()) = vector;
    return out;
  }

  Model model_;
  std::unique_ptr<Data> data_;
  Vector a1_, a2_, a3_, a4_, v2_, v3_, v4_, stage_;
  bool rk4_ = true;
  double dt_ = 1e-3, max_speed_ = 1e3;
  Vector lower_, upper_;
};

}  // namespace

PYBIND11_MODULE(_native, module) {
  module.doc() = "The simulator's plant step on Pinocchio's algorithms, compiled (see puma_control.simulation.native)";
  py::class_<Plant>(module, "Plant")
      .def(py::init<const std::vector<int>&, const std::vector<std::string>&, const Array&, const Array&,
                    const Array&, const Array&, const Array&, const Array&, const Array&, const Array&>(),
           py::arg("parents"), py::arg("kinds"), py::arg("axes"), py::arg("rotations"), py::arg("translations"),
           py::arg("masses"), py::arg("levers"), py::arg("inertias"), py::arg("armature"), py::arg("gravity"))
      .def_property_readonly("nv", &Plant::nv)
      .def("aba", &Plant::aba, py::arg("q"), py::arg("v"), py::arg("tau"))
      .def("rnea", &Plant::rnea, py::arg("q"), py::arg("v"), py::arg("a"))
      .def("configure", &Plant::configure, py::arg("integrator"), py::arg("dt"), py::arg("max_speed"),
           py::arg("lower"), py::arg("upper"))
      .def("run_computed_torque", &Plant::run_computed_torque, py::arg("law"), py::arg("qs").noconvert(),
           py::arg("vs").noconvert(), py::arg("taus").noconvert(), py::arg("tau").noconvert(), py::arg("q_d"),
           py::arg("v_d"), py::arg("a_d"), py::arg("kp"), py::arg("kd"), py::arg("control_steps"), py::arg("k_begin"),
           py::arg("k_end"), py::arg("last_row"))
      .def("frame_positions_and_velocities", &Plant::frame_positions_and_velocities, py::arg("qs"), py::arg("vs"),
           py::arg("rows"), py::arg("joint"), py::arg("rotation"), py::arg("translation"),
           py::arg("positions").noconvert(), py::arg("velocities").noconvert())
      .def("step", &Plant::step, py::arg("qs").noconvert(), py::arg("vs").noconvert(), py::arg("k"), py::arg("tau"));
}
