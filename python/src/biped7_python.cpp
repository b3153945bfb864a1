// The Python module biped7._biped7 (nanobind): the robot, the gait configuration, the walk as
// NumPy columns, and the floating-base dynamics on batches of states. The Python package
// (python/biped7) names and documents the API; this file binds the library's own functions,
// with the same validation and error texts as biped7-cli, and releases the GIL around every
// call that runs longer than a sample.
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <nanobind/nanobind.h>
#include <nanobind/ndarray.h>
#include <nanobind/stl/string.h>
#include <nanobind/stl/vector.h>

#include "biped7/core/error.hpp"
#include "biped7/dynamics/dynamics.hpp"
#include "biped7/io/gait_config.hpp"
#include "biped7/io/gait_csv.hpp"
#include "biped7/io/urdf_loader.hpp"
#include "biped7/io/walk_csv.hpp"
#include "biped7/walk/walk.hpp"
#include "biped7/walk/walk_summary.hpp"

namespace nb = nanobind;

namespace biped7::python {
namespace {

/// A robot as Python holds it: the model and its floating-base dynamics parameters (built once,
/// so that a dynamics call costs what the C++ call costs).
struct Robot {
  Model model;
  double gravity = default_gravity;
  FloatingBaseParameters<double> dynamics;

  Robot(Model m, double g) : model(std::move(m)), gravity(g), dynamics(FloatingBaseParameters<double>::from_model(model, g)) {}
};

using Array = nb::ndarray<nb::numpy, double>;
using Input = nb::ndarray<const double, nb::c_contig, nb::device::cpu>;

/// A new NumPy array of `shape`, uninitialized, owned by Python.
Array new_array(std::initializer_list<std::size_t> shape) {
  std::size_t n = 1;
  for (const std::size_t s : shape) n *= s;
  auto* data = new double[n];
  nb::capsule owner(data, [](void* p) noexcept { delete[] static_cast<double*>(p); });
  return Array(data, shape, owner);
}

/// The states of one argument: an (N, 9) array or one (9,) state. Checks the shape and that every
/// value is finite, with the CLI's message ("q = nan (value 5 of 9) must be a finite number";
/// in a batch, "q[3] = ...").
struct States {
  const double* data = nullptr;
  std::size_t count = 0;
  bool batch = false;
};

States states(const Input& a, const char* name, std::size_t expected_count = 0, bool expected_batch = false,
              bool check_count = false) {
  States s;
  if (a.ndim() == 1 && a.shape(0) == 9) {
    s.count = 1;
  } else if (a.ndim() == 2 && a.shape(1) == 9) {
    s.count = a.shape(0);
    s.batch = true;
  } else {
    std::string shape = "(";
    for (std::size_t i = 0; i < a.ndim(); ++i) shape += (i ? ", " : "") + std::to_string(a.shape(i));
    shape += a.ndim() == 1 ? ",)" : ")";
    throw Error(name, shape, std::string(name) + " has shape " + shape + ": must be (9,) or (N, 9)");
  }
  if (check_count && (s.count != expected_count || s.batch != expected_batch))
    throw Error(name, std::to_string(s.count), std::string(name) + " holds " + std::to_string(s.count) +
                                                   (s.batch ? " states" : " state") + ": must match q's " +
                                                   std::to_string(expected_count));
  s.data = a.data();
  for (std::size_t k = 0; k < s.count; ++k)
    for (std::size_t i = 0; i < 9; ++i) {
      const double x = s.data[k * 9 + i];
      if (!std::isfinite(x)) {
        const std::string who = s.batch ? std::string(name) + "[" + std::to_string(k) + "]" : std::string(name);
        throw Error(name, format_value(x),
                    who + " = " + format_value(x) + " (value " + std::to_string(i + 1) + " of 9) must be a finite number");
      }
    }
  return s;
}

/// Releases the GIL for a batch long enough to be worth it: one state costs about a
/// microsecond, less than releasing and taking back the lock would add to it.
class ReleaseForBatch {
 public:
  explicit ReleaseForBatch(std::size_t count) {
    if (count >= 16) release_.emplace();
  }

 private:
  std::optional<nb::gil_scoped_release> release_;
};

Eigen::Map<const Vector9<double>> state(const States& s, std::size_t k) { return Eigen::Map<const Vector9<double>>(s.data + 9 * k); }

/// A (9,) or (N, 9) result for `s`.
Array vectors_like(const States& s) { return s.batch ? new_array({s.count, 9}) : new_array({9}); }

Array mass_matrix(const Robot& r, const Input& q_in) {
  const States q = states(q_in, "q");
  Array out = q.batch ? new_array({q.count, 9, 9}) : new_array({9, 9});
  double* o = out.data();
  const ReleaseForBatch release(q.count);
  for (std::size_t k = 0; k < q.count; ++k) {
    Matrix9<double> h;
    biped7::mass_matrix(r.dynamics, state(q, k), h);
    Eigen::Map<Eigen::Matrix<double, 9, 9, Eigen::RowMajor>>(o + 81 * k) = h;  // NumPy's C order
  }
  return out;
}

Array gravity_forces(const Robot& r, const Input& q_in) {
  const States q = states(q_in, "q");
  Array out = vectors_like(q);
  double* o = out.data();
  const ReleaseForBatch release(q.count);
  for (std::size_t k = 0; k < q.count; ++k) {
    Vector9<double> g;
    gravity_vector(r.dynamics, state(q, k), g);
    Eigen::Map<Vector9<double>>(o + 9 * k) = g;
  }
  return out;
}

/// C(q, q̇) q̇ + G(q): what the motors and the ground must supply at zero acceleration.
Array bias_forces(const Robot& r, const Input& q_in, const Input& qd_in) {
  const States q = states(q_in, "q");
  const States qd = states(qd_in, "qd", q.count, q.batch, true);
  Array out = vectors_like(q);
  double* o = out.data();
  const ReleaseForBatch release(q.count);
  for (std::size_t k = 0; k < q.count; ++k) {
    DynamicsTerms<double> t;
    dynamics_terms(r.dynamics, state(q, k), state(qd, k), t);
    Eigen::Map<Vector9<double>>(o + 9 * k) = t.cqd + t.G;
  }
  return out;
}

/// H q̈ + C q̇ + G, the generalized forces of the motion without contact.
Array inverse_dynamics(const Robot& r, const Input& q_in, const Input& qd_in, const Input& qdd_in) {
  const States q = states(q_in, "q");
  const States qd = states(qd_in, "qd", q.count, q.batch, true);
  const States qdd = states(qdd_in, "qdd", q.count, q.batch, true);
  Array out = vectors_like(q);
  double* o = out.data();
  const ReleaseForBatch release(q.count);
  for (std::size_t k = 0; k < q.count; ++k) {
    Vector9<double> f;
    generalized_forces(r.dynamics, state(q, k), state(qd, k), state(qdd, k), f);
    Eigen::Map<Vector9<double>>(o + 9 * k) = f;
  }
  return out;
}

FootContact foot_contact(const std::string& name, const char* key) {
  if (name == "free") return FootContact::free;
  if (name == "flat") return FootContact::flat;
  if (name == "heel") return FootContact::heel;
  if (name == "toe") return FootContact::toe;
  throw Error(key, name, std::string(key) + " = '" + name + "': valid contacts are free, flat, heel and toe");
}

/// q̈ from the six joint torques and the feet's contacts (the KKT system of forward_dynamics).
Array forward(const Robot& r, const Input& q_in, const Input& qd_in, nb::ndarray<const double, nb::c_contig, nb::device::cpu> tau_in,
              const std::string& left, const std::string& right) {
  const States q = states(q_in, "q");
  const States qd = states(qd_in, "qd", q.count, q.batch, true);
  const bool tau_ok = q.batch ? (tau_in.ndim() == 2 && tau_in.shape(0) == q.count && tau_in.shape(1) == 6)
                              : (tau_in.ndim() == 1 && tau_in.shape(0) == 6);
  if (!tau_ok)
    throw Error("tau", "", std::string("tau must have shape ") + (q.batch ? "(N, 6) with q's N" : "(6,)") +
                               ": the six joint torques in joint_names order");
  const double* tau = tau_in.data();
  for (std::size_t i = 0; i < 6 * q.count; ++i)
    if (!std::isfinite(tau[i]))
      throw Error("tau", format_value(tau[i]), "tau = " + format_value(tau[i]) + " (value " + std::to_string(i % 6 + 1) +
                                                   " of 6) must be a finite number");
  const ContactState contacts{foot_contact(left, "left"), foot_contact(right, "right")};
  Array out = vectors_like(q);
  double* o = out.data();
  DynamicsStatus failed = DynamicsStatus::ok;
  std::size_t failed_at = 0;
  {
    const ReleaseForBatch release(q.count);
    for (std::size_t k = 0; k < q.count && failed == DynamicsStatus::ok; ++k) {
      ForwardDynamicsResult<double> result;
      const DynamicsStatus status =
          forward_dynamics(r.dynamics, contacts, state(q, k), state(qd, k), Eigen::Map<const Vector6<double>>(tau + 6 * k), result);
      if (status != DynamicsStatus::ok) {
        failed = status;
        failed_at = k;
      }
      Eigen::Map<Vector9<double>>(o + 9 * k) = result.qdd;
    }
  }
  if (failed != DynamicsStatus::ok)
    throw InfeasibleError("q", std::to_string(failed_at),
                          "forward dynamics at state " + std::to_string(failed_at) + ": " +
                              (failed == DynamicsStatus::singular_mass_matrix
                                   ? "the mass matrix is not positive definite"
                                   : "the contacts' constraints are redundant (J H^-1 J^T is singular)"));
  return out;
}

/// The walk's columns: the gait CSV's numbers in column order (phase and support as codes),
/// and the summary the CLI prints.
nb::dict walk(const Robot& robot, const GaitParams& params, bool detail) {
  const std::vector<std::string> names = [&] {
    std::vector<std::string> n = gait_csv_columns();
    if (detail) for (const std::string& d : detail_columns()) n.push_back(d);
    return n;
  }();
  const std::size_t detail_count = detail ? detail_columns().size() : 0;
  const std::size_t numbers = gait_csv_number_count() + detail_count;
  std::vector<double> values;
  std::vector<std::uint8_t> phase, support;
  WalkSummary summary;
  {
    nb::gil_scoped_release release;
    const WalkEvaluator<double> w = make_walk(robot.model, params);
    values.reserve(w.plan().sample_times().size() * numbers);
    summary = run_walk(w, [&](const WalkSample<double>& s) {
      const GaitCsvRow row = to_csv_row(s);
      const std::size_t at = values.size();
      values.resize(at + numbers);
      gait_csv_numbers(row, values.data() + at);
      if (detail) {
        double* extra = values.data() + at + gait_csv_number_count();
        detail_values(robot.model, s, extra);
        for (std::size_t k = 0; k < detail_count; ++k) extra[k] += 0.0;  // -0 reads back from the CSV as 0
      }
      phase.push_back(row.phase == Phase::single_support);
      support.push_back(row.support == Side::right);
    });
  }
  const std::size_t rows = phase.size();
  nb::dict columns;
  std::size_t c = 0;
  for (const std::string& name : names) {
    if (name == "phase" || name == "support") continue;
    Array column = new_array({rows});
    double* o = column.data();
    for (std::size_t k = 0; k < rows; ++k) o[k] = values[k * numbers + c];
    columns[name.c_str()] = column;
    ++c;
  }
  auto codes = [rows](const std::vector<std::uint8_t>& v) {
    auto* data = new std::uint8_t[rows];
    std::memcpy(data, v.data(), rows);
    nb::capsule owner(data, [](void* p) noexcept { delete[] static_cast<std::uint8_t*>(p); });
    return nb::ndarray<nb::numpy, std::uint8_t>(data, {rows}, owner);
  };
  nb::dict result;
  result["columns"] = columns;
  result["names"] = names;
  result["phase_single"] = codes(phase);
  result["support_right"] = codes(support);
  nb::dict s;
  s["steps"] = summary.steps;
  s["duration"] = summary.duration;
  s["samples"] = summary.samples;
  s["min_margin"] = summary.min_margin;
  s["min_margin_time"] = summary.min_margin_time;
  s["least_margin"] = summary.least_margin;
  s["balanced"] = summary.balanced;
  s["peak_tau"] = std::vector<double>(summary.peak_tau.begin(), summary.peak_tau.end());
  s["rms_tau"] = std::vector<double>(summary.rms_tau.begin(), summary.rms_tau.end());
  s["peak_knee_torque"] = summary.peak_knee_torque();
  s["knee_rms"] = summary.knee_rms();
  s["peak_friction_ratio"] = summary.peak_friction_ratio;
  s["max_eom_residual"] = summary.max_eom_residual;
  s["impact_energy_lost"] = summary.impact_energy_lost;
  result["summary"] = s;
  return result;
}

/// biped7::Error → the Python exception of its exit status (biped7.errors), with the same text.
void translate_errors(const std::exception_ptr& p, void*) {
  try {
    std::rethrow_exception(p);
  } catch (const Error& e) {
    const nb::object errors = nb::module_::import_("biped7.errors");
    const nb::object type = errors.attr(e.kind() == ErrorKind::infeasible ? "InfeasibleError" : "InvalidInputError");
    const nb::object error = type(e.what(), e.parameter(), e.value());
    PyErr_SetObject(type.ptr(), error.ptr());
  }
}

}  // namespace
}  // namespace biped7::python

NB_MODULE(_biped7, m) {
  using namespace biped7;
  using namespace biped7::python;
  m.doc() = "The compiled core of biped7 (use the biped7 package, which documents it).";
  nb::register_exception_translator(translate_errors);

  nb::class_<Robot>(m, "Model", "A robot: its URDF's seven links, and their floating-base dynamics at `gravity`.")
      .def_prop_ro("name", [](const Robot& r) { return r.model.name; })
      .def_prop_ro("source", [](const Robot& r) { return r.model.source; })
      .def_prop_ro("total_mass", [](const Robot& r) { return r.model.total_mass(); })
      .def_prop_ro("gravity", [](const Robot& r) { return r.gravity; });
  m.def("load_model", [](const std::string& path, double gravity) { return Robot(load_model(path), gravity); },
        nb::arg("path"), nb::arg("gravity"));
  m.def("default_urdf_path", &default_urdf_path);

  nb::class_<GaitParams>(m, "GaitParams")
      .def("to_yaml", [](const GaitParams& p) { return to_yaml(p); });
  m.def("parse_gait_config", &parse_gait_config, nb::arg("yaml_text"), nb::arg("source"));
  m.def("load_gait_config", &load_gait_config, nb::arg("path"));
  m.def("default_gait_params", [] { return GaitParams{}; });

// Docstrings are literals: nanobind keeps the pointer.
#define BIPED7_STATES                                                                            \
  " q, qd, qdd: (9,) float arrays [base_x, base_z [m], base_pitch, the six joints in joint_names " \
  "order [rad]] and their rates, or (N, 9) for N states at once, the loop in C++."
  m.def("mass_matrix", &biped7::python::mass_matrix, nb::arg("model"), nb::arg("q"),
        "H(q) of the floating-base model: (9, 9), or (N, 9, 9)." BIPED7_STATES);
  m.def("gravity", &biped7::python::gravity_forces, nb::arg("model"), nb::arg("q"),
        "G(q) at the model's gravity: (9,), or (N, 9)." BIPED7_STATES);
  m.def("bias", &biped7::python::bias_forces, nb::arg("model"), nb::arg("q"), nb::arg("qd"),
        "C(q, qd) qd + G(q): (9,), or (N, 9)." BIPED7_STATES);
  m.def("inverse", &biped7::python::inverse_dynamics, nb::arg("model"), nb::arg("q"), nb::arg("qd"), nb::arg("qdd"),
        "H(q) qdd + C(q, qd) qd + G(q), the generalized forces without contact: (9,), or (N, 9)." BIPED7_STATES);
  m.def("forward", &biped7::python::forward, nb::arg("model"), nb::arg("q"), nb::arg("qd"), nb::arg("tau"), nb::arg("left") = "flat",
        nb::arg("right") = "flat",
        "qdd from the six joint torques tau ((6,) or (N, 6), joint_names order [N m]) with each foot "
        "'free', 'flat', 'heel' or 'toe' on the ground (its point held): (9,), or (N, 9)." BIPED7_STATES);
  m.def("walk", &biped7::python::walk, nb::arg("model"), nb::arg("params"), nb::arg("detail"));
}
