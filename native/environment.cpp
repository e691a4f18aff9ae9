// The environment elements and profiles of environment.hpp, each in the arithmetic order of
// its Python class (puma_control/environment/{penalty,fixed_wall,wall_bodies,wrench}.py and
// puma_control/trajectories/{profiles,profile_steps}.py).

#include "environment.hpp"

#include <algorithm>
#include <stdexcept>
#include <string>

namespace puma_native {

namespace {

Vector vector_of(const Array& array) { return ConstVectorMap(array.data(), array.size()); }

double dot3(const Eigen::Vector3d& a, const Eigen::Vector3d& b) { return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]; }

// R x, each component summed in column order.
Eigen::Vector3d rotate(const Eigen::Matrix3d& r, const double* x) {
  Eigen::Vector3d out;
  for (int i = 0; i < 3; ++i) out[i] = r(i, 0) * x[0] + r(i, 1) * x[1] + r(i, 2) * x[2];
  return out;
}

// A plane with the unilateral penalty contact (PenaltyContact and its three walls).
class Wall : public Element {
 public:
  enum class Kind { kFixed, kPrescribed, kSpring };
  Wall(Kind kind, const Eigen::Vector3d& normal, double height, double stiffness, double damping, double mass,
       double ground_stiffness, double ground_damping, const Profile* force)
      : Element(true),
        kind_(kind),
        normal_(normal),
        height_(height),
        k_(stiffness),
        c_(damping),
        mass_(mass),
        kg_(ground_stiffness),
        bg_(ground_damping),
        force_(force != nullptr ? *force : Profile()) {}
  int state_size() const override { return kind_ == Kind::kFixed ? 0 : 2; }
  int log_width() const override { return kind_ == Kind::kFixed ? 4 : (kind_ == Kind::kSpring ? 5 : 6); }

  void evaluate(double t, const EndEffector& ee, const double* state, Vector6& wrench, double* rate) const override {
    double depth, depth_rate;
    const double force = contact(ee, state, depth, depth_rate);
    wrench.setZero();
    if (force != 0.0) wrench.head<3>() = force * normal_;
    if (kind_ == Kind::kFixed) return;
    const double s = state[0], s_dot = state[1];
    rate[0] = s_dot;
    if (kind_ == Kind::kPrescribed) {
      rate[1] = ((applied(t) - force) - bg_ * s_dot) / mass_;
    } else {
      rate[1] = ((-kg_ * s - bg_ * s_dot) - force) / mass_;
    }
  }

  void log(double t, const EndEffector& ee, const double* state, double* out) const override {
    double depth, depth_rate;
    const double force = contact(ee, state, depth, depth_rate);
    const bool fixed = kind_ == Kind::kFixed;
    int i = 0;
    out[i++] = fixed ? 0.0 : state[0];  // offset
    if (!fixed) out[i++] = state[1];     // velocity
    out[i++] = depth;
    out[i++] = force;
    out[i++] = depth > 0.0 ? 1.0 : 0.0;  // in_contact
    if (kind_ == Kind::kPrescribed) out[i++] = applied(t);
  }

 private:
  // The normal force magnitude [N] (PenaltyContact.evaluate and penalty_force).
  double contact(const EndEffector& ee, const double* state, double& depth, double& depth_rate) const {
    const double offset = kind_ == Kind::kFixed ? 0.0 : state[0];
    const double offset_rate = kind_ == Kind::kFixed ? 0.0 : state[1];
    depth = (height_ + offset) - dot3(ee.position, normal_);
    depth_rate = offset_rate - dot3(ee.velocity, normal_);
    if (depth <= 0.0) return 0.0;
    const double force = k_ * depth + c_ * depth_rate;
    return force > 0.0 ? force : 0.0;  // Python's max(0.0, force)
  }
  double applied(double t) const {
    double value;
    force_.value(t, &value);
    return value;
  }

  Kind kind_;
  Eigen::Vector3d normal_;
  double height_, k_, c_, mass_, kg_, bg_;
  Profile force_;
};

// AppliedWrench: a force (3) or wrench (6) of time, in world or end-effector axes.
class Wrench : public Element {
 public:
  Wrench(const Profile& profile, bool ee_axes, bool contact) : Element(contact), profile_(profile), ee_axes_(ee_axes) {}
  int state_size() const override { return 0; }
  int log_width() const override { return 6; }
  void evaluate(double t, const EndEffector& ee, const double*, Vector6& wrench, double*) const override {
    wrench.setZero();
    profile_.value(t, wrench.data());
    if (ee_axes_) {
      const Eigen::Vector3d force = rotate(ee.rotation, wrench.data());
      const Eigen::Vector3d torque = rotate(ee.rotation, wrench.data() + 3);
      wrench << force, torque;
    }
  }
  void log(double t, const EndEffector& ee, const double* state, double* out) const override {
    Vector6 wrench;
    evaluate(t, ee, state, wrench, nullptr);
    Eigen::Map<Vector6> row(out);
    row = wrench;  // force (3) [N], torque (3) [N m]
  }

 private:
  Profile profile_;
  bool ee_axes_;
};

EndEffector end_effector_of(const Array& position, const Array& velocity, const Array& rotation,
                            const Array& angular_velocity) {
  EndEffector ee;
  ee.position = Eigen::Map<const Eigen::Vector3d>(checked(position, 3, "position"));
  ee.velocity = Eigen::Map<const Eigen::Vector3d>(checked(velocity, 3, "velocity"));
  ee.rotation = Eigen::Map<const Eigen::Matrix<double, 3, 3, Eigen::RowMajor>>(checked(rotation, 9, "rotation"));
  ee.angular_velocity = Eigen::Map<const Eigen::Vector3d>(checked(angular_velocity, 3, "angular_velocity"));
  return ee;
}

}  // namespace

Profile Profile::constant(const Array& value) {
  Profile out;
  out.kind_ = Kind::kConstant;
  out.start_ = vector_of(value);
  out.dim_ = static_cast<int>(out.start_.size());
  return out;
}

Profile Profile::ramp(double t_start, double t_end, const Array& start, const Array& end, const Array& rate) {
  Profile out;
  out.kind_ = Kind::kRamp;
  out.t_start_ = t_start;
  out.t_end_ = t_end;
  out.start_ = vector_of(start);
  out.end_ = vector_of(end);
  out.rate_ = vector_of(rate);
  out.dim_ = static_cast<int>(out.start_.size());
  if (out.end_.size() != out.dim_ || out.rate_.size() != out.dim_ || !(t_end > t_start)) {
    throw std::invalid_argument("ramp: start, end and rate must have one size, and t_end > t_start");
  }
  return out;
}

Profile Profile::steps(const Array& times, const Array& levels) {
  Profile out;
  out.kind_ = Kind::kSteps;
  out.times_.assign(times.data(), times.data() + times.size());
  if (levels.ndim() != 2 || levels.shape(0) != times.size() + 1 || times.size() < 1) {
    throw std::invalid_argument("steps: levels must be a (len(times) + 1, dim) array");
  }
  out.dim_ = static_cast<int>(levels.shape(1));
  for (py::ssize_t i = 0; i < levels.shape(0); ++i) out.levels_.push_back(ConstVectorMap(levels.data(i, 0), out.dim_));
  return out;
}

void Profile::value(double t, double* out) const {
  VectorMap value(out, dim_);
  switch (kind_) {
    case Kind::kConstant:
      value = start_;
      return;
    case Kind::kRamp:
      if (t <= t_start_) {
        value = start_;
      } else if (t >= t_end_) {
        value = end_;
      } else {
        value = start_ + rate_ * (t - t_start_);
      }
      return;
    case Kind::kSteps:  // bisect_right: the number of switching times at or before t
      value = levels_[std::upper_bound(times_.begin(), times_.end(), t) - times_.begin()];
      return;
  }
}

Array Profile::value_py(double t) const {
  Vector out(dim_);
  value(t, out.data());
  return copy(out);
}

void Environment::add(std::unique_ptr<Element> element) {
  state_offsets_.push_back(state_size_);
  log_offsets_.push_back(log_width_);
  state_size_ += element->state_size();
  log_width_ += element->log_width();
  elements_.push_back(std::move(element));
}

void Environment::add_wall(const std::string& kind, const Array& normal, double height, double stiffness,
                           double damping, double mass, double ground_stiffness, double ground_damping,
                           const Profile* force) {
  Wall::Kind wall;
  if (kind == "fixed") {
    wall = Wall::Kind::kFixed;
  } else if (kind == "prescribed") {
    wall = Wall::Kind::kPrescribed;
    if (force == nullptr || force->dim() != 1) throw std::invalid_argument("a prescribed-force wall needs a scalar force");
  } else if (kind == "spring") {
    wall = Wall::Kind::kSpring;
  } else {
    throw std::invalid_argument("no wall of kind " + kind + " (fixed, prescribed or spring)");
  }
  add(std::make_unique<Wall>(wall, Eigen::Map<const Eigen::Vector3d>(checked(normal, 3, "normal")), height, stiffness,
                             damping, mass, ground_stiffness, ground_damping, force));
}

void Environment::add_wrench(const Profile& profile, bool ee_axes, bool contact) {
  if (profile.dim() != 3 && profile.dim() != 6) throw std::invalid_argument("a wrench profile gives 3 or 6 numbers");
  add(std::make_unique<Wrench>(profile, ee_axes, contact));
}

void Environment::evaluate(double t, const EndEffector& ee, const double* state, Vector6& total, Vector6& contact,
                           double* rate) const {
  total.setZero();
  contact.setZero();
  Vector6 wrench;
  for (std::size_t i = 0; i < elements_.size(); ++i) {
    elements_[i]->evaluate(t, ee, state + state_offsets_[i], wrench, rate + state_offsets_[i]);
    total += wrench;
    if (elements_[i]->contact()) contact += wrench;
  }
}

void Environment::log(double t, const EndEffector& ee, const double* state, double* out) const {
  for (std::size_t i = 0; i < elements_.size(); ++i) {
    elements_[i]->log(t, ee, state + state_offsets_[i], out + log_offsets_[i]);
  }
}

py::tuple Environment::evaluate_py(double t, const Array& position, const Array& velocity, const Array& rotation,
                                   const Array& angular_velocity, const Array& state) const {
  const EndEffector ee = end_effector_of(position, velocity, rotation, angular_velocity);
  Vector6 total, contact;
  Vector rate(state_size_);
  evaluate(t, ee, checked(state, state_size_, "state"), total, contact, rate.data());
  return py::make_tuple(copy(total), copy(contact), copy(rate));
}

Array Environment::log_py(double t, const Array& position, const Array& velocity, const Array& rotation,
                          const Array& angular_velocity, const Array& state) const {
  const EndEffector ee = end_effector_of(position, velocity, rotation, angular_velocity);
  Vector out(log_width_);
  log(t, ee, checked(state, state_size_, "state"), out.data());
  return copy(out);
}

void bind_environment(py::module_& module) {
  py::class_<Profile>(module, "Profile")
      .def_static("constant", &Profile::constant, py::arg("value"))
      .def_static("ramp", &Profile::ramp, py::arg("t_start"), py::arg("t_end"), py::arg("start"), py::arg("end"),
                  py::arg("rate"))
      .def_static("steps", &Profile::steps, py::arg("times"), py::arg("levels"))
      .def_property_readonly("dim", &Profile::dim)
      .def("__call__", &Profile::value_py, py::arg("t"));
  py::class_<Environment>(module, "Environment")
      .def(py::init<>())
      .def("add_wall", &Environment::add_wall, py::arg("kind"), py::arg("normal"), py::arg("height"),
           py::arg("stiffness"), py::arg("damping"), py::arg("mass"), py::arg("ground_stiffness"),
           py::arg("ground_damping"), py::arg("force").none(true))
      .def("add_wrench", &Environment::add_wrench, py::arg("profile"), py::arg("ee_axes"), py::arg("contact"))
      .def_property_readonly("state_size", &Environment::state_size)
      .def_property_readonly("log_width", &Environment::log_width)
      .def("evaluate", &Environment::evaluate_py, py::arg("t"), py::arg("position"), py::arg("velocity"),
           py::arg("rotation"), py::arg("angular_velocity"), py::arg("state"))
      .def("log", &Environment::log_py, py::arg("t"), py::arg("position"), py::arg("velocity"), py::arg("rotation"),
           py::arg("angular_velocity"), py::arg("state"));
}

}  // namespace puma_native
