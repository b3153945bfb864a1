// The Python module biped7._biped7 (nanobind): the robot, the gait configuration, the walk as
// NumPy columns, and the floating-base dynamics on batches of states. The Python package
// (python/biped7) names and documents the API; this file binds the library's own functions,
// with the same validation and error texts as biped7-cli, and releases the GIL around every
// call that runs longer than a sample.
#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <tuple>
#include <utility>
#include <vector>

#include <yaml-cpp/yaml.h>

#include <nanobind/nanobind.h>
#include <nanobind/ndarray.h>
#include <nanobind/stl/map.h>
#include <nanobind/stl/optional.h>
#include <nanobind/stl/pair.h>
#include <nanobind/stl/string.h>
#include <nanobind/stl/tuple.h>
#include <nanobind/stl/vector.h>

#include "biped7/control/control_config.hpp"
#include "biped7/control/simulate.hpp"
#include "biped7/core/error.hpp"
#include "biped7/dynamics/dynamics.hpp"
#include "biped7/dynamics/dynamics_parameters.hpp"
#include "biped7/io/gait_config.hpp"
#include "biped7/io/gait_csv.hpp"
#include "biped7/io/input_file.hpp"
#include "biped7/io/simulate_csv.hpp"
#include "biped7/io/urdf_loader.hpp"
#include "biped7/io/walk_csv.hpp"
#include "biped7/optimize/optimize.hpp"
#include "biped7/walk/walk.hpp"
#include "biped7/walk/walk_summary.hpp"

namespace nb = nanobind;

namespace biped7::python {
namespace {

/// A robot as Python holds it: the model and its floating-base dynamics parameters (built once,
/// so that a dynamics call costs what the C++ call costs), and the URDF's text, so that a
/// pickled robot (sent to a Dask worker) is rebuilt from it without the file.
struct Robot {
  std::string urdf;
  Model model;
  double gravity = default_gravity;
  FloatingBaseParameters<double> dynamics;

  Robot(std::string text, const std::string& source, double g)
      : urdf(std::move(text)),
        model(parse_model(urdf, source)),
        gravity(g),
        dynamics(FloatingBaseParameters<double>::from_model(model, g)) {}
};

Robot load_robot(const std::string& path, double gravity) { return Robot(read_input_file(path, "--urdf"), path, gravity); }

/// A configuration file as Python holds it: the gait and its `control:` section, as biped7-cli
/// reads them from one file.
struct Config {
  GaitParams gait;
  SimulationOptions control;

  std::string to_yaml() const { return biped7::to_yaml(gait) + biped7::to_yaml(control); }
};

Config parse_config(const std::string& text, const std::string& source) {
  return Config{parse_gait_config(text, source), parse_control_config(text, source)};
}

Config load_config(const std::string& path) { return parse_config(read_input_file(path, "--config"), path); }

/// A YAML scalar as the Python value it spells: a bool, an int, a float, else a str.
nb::object scalar_value(const std::string& text) {
  if (text == "true") return nb::bool_(true);
  if (text == "false") return nb::bool_(false);
  if (!text.empty()) {
    char* end = nullptr;
    const long long integer = std::strtoll(text.c_str(), &end, 10);
    if (*end == '\0') return nb::int_(integer);
    const double number = std::strtod(text.c_str(), &end);
    if (*end == '\0') return nb::float_(number);
  }
  return nb::str(text.c_str());
}

/// The YAML of a configuration as nested dicts and lists (to_yaml's text read back).
nb::object python_value(const YAML::Node& node) {
  if (node.IsMap()) {
    nb::dict d;
    for (const auto& kv : node) d[kv.first.Scalar().c_str()] = python_value(kv.second);
    return std::move(d);
  }
  if (node.IsSequence()) {
    nb::list l;
    for (const auto& v : node) l.append(python_value(v));
    return std::move(l);
  }
  return scalar_value(node.Scalar());
}

nb::dict config_dict(const Config& c) { return nb::cast<nb::dict>(python_value(YAML::Load(c.to_yaml()))); }

/// The `out=` argument of the dynamics: None, or the array the caller wants the result in.
struct Out {
  nb::object array;
};

/// An array's shape as NumPy prints it: "(9,)", "(4, 9, 9)".
template <class Extents>
std::string shape_text(const Extents& extents) {
  std::string text = "(";
  std::size_t n = 0;
  for (const auto extent : extents) text += (n++ ? ", " : "") + std::to_string(extent);
  return text + (n == 1 ? ",)" : ")");
}

/// A result array of `shape`: the caller's `out`, checked, or a new float64 NumPy array made by
/// numpy.empty (nanobind's export of a C++ buffer as a NumPy array costs about twice as much a
/// call, more than H(q) itself). A batch of 10^5 mass matrices is 65 MB, whose first touch
/// costs about half the computing: `out` lets a caller reuse one (BENCHMARKS.md, "From Python").
class Array {
 public:
  explicit Array(std::initializer_list<std::size_t> shape, const Out& out = {}) {
    if (out.array.is_valid() && !out.array.is_none()) {
      use(shape, out.array);
      return;
    }
    // numpy.empty, looked up once and kept for the life of the process (never released: the
    // interpreter may be gone when static objects are destroyed).
    static PyObject* const empty = nb::object(nb::module_::import_("numpy").attr("empty")).release().ptr();
    PyObject* dims = PyTuple_New(static_cast<Py_ssize_t>(shape.size()));
    if (dims == nullptr) throw nb::python_error();
    Py_ssize_t i = 0;
    for (const std::size_t n : shape) PyTuple_SET_ITEM(dims, i++, PyLong_FromSize_t(n));
    object_ = nb::steal(PyObject_CallOneArg(empty, dims));
    Py_DECREF(dims);
    if (!object_.is_valid()) throw nb::python_error();
    Py_buffer view;
    if (PyObject_GetBuffer(object_.ptr(), &view, PyBUF_WRITABLE | PyBUF_C_CONTIGUOUS) != 0) throw nb::python_error();
    data_ = static_cast<double*>(view.buf);  // the array owns it; the view is not needed to keep it
    PyBuffer_Release(&view);
  }
  Array() = default;

  double* data() const noexcept { return data_; }
  const nb::object& object() const noexcept { return object_; }

 private:
  // The caller's array, if it is float64, C-contiguous, writable and of `shape`.
  void use(std::initializer_list<std::size_t> shape, const nb::object& array) {
    const std::string valid = ": must be a writable, C-contiguous float64 array of shape " + shape_text(shape);
    Py_buffer view;
    if (PyObject_GetBuffer(array.ptr(), &view, PyBUF_WRITABLE | PyBUF_C_CONTIGUOUS | PyBUF_FORMAT) != 0) {
      PyErr_Clear();
      const std::string type = Py_TYPE(array.ptr())->tp_name;
      throw Error("out", type, "out = a " + type + " object, not a writable, C-contiguous buffer" + valid);
    }
    const std::string format = view.format ? view.format : "B";
    const std::vector<Py_ssize_t> extents(view.shape, view.shape + view.ndim);
    const std::string got = shape_text(extents);
    const bool same = view.itemsize == 8 && (format == "d" || format == "=d" || format == "<d") &&
                      std::equal(extents.begin(), extents.end(), shape.begin(), shape.end(),
                                 [](Py_ssize_t a, std::size_t b) { return a == static_cast<Py_ssize_t>(b); });
    data_ = static_cast<double*>(view.buf);
    PyBuffer_Release(&view);
    if (!same) throw Error("out", got, "out has shape " + got + " and format '" + format + "'" + valid);
    object_ = array;
  }

  nb::object object_;
  double* data_ = nullptr;
};

using Input = nb::ndarray<const double, nb::c_contig, nb::device::cpu>;


/// The states of one argument: an (N, 9) array or one (9,) state. Checks the shape and that every
/// value is finite, with the CLI's message ("q = nan (value 5 of 9) must be a finite number";
/// in a batch, "q[3] = ...").
struct States {
  const double* data = nullptr;
  std::size_t count = 0;
  bool batch = false;
};

/// Throws the CLI's message for the first value of `count` rows of `width` that is not finite.
void require_finite(const double* data, std::size_t count, std::size_t width, const char* name, bool batch) {
  for (std::size_t k = 0; k < count; ++k)
    for (std::size_t i = 0; i < width; ++i) {
      const double x = data[k * width + i];
      if (!std::isfinite(x)) {
        const std::string who = batch ? std::string(name) + "[" + std::to_string(k) + "]" : std::string(name);
        throw Error(name, format_value(x),
                    who + " = " + format_value(x) + " (value " + std::to_string(i + 1) + " of " +
                        std::to_string(width) + ") must be a finite number");
      }
    }
}

States states(const Input& a, const char* name, std::size_t expected_count = 0, bool expected_batch = false,
              bool check_count = false) {
  States s;
  if (a.ndim() == 1 && a.shape(0) == 9) {
    s.count = 1;
  } else if (a.ndim() == 2 && a.shape(1) == 9) {
    s.count = a.shape(0);
    s.batch = true;
  } else {
    std::vector<std::size_t> extents;
    for (std::size_t i = 0; i < a.ndim(); ++i) extents.push_back(a.shape(i));
    const std::string shape = shape_text(extents);
    throw Error(name, shape, std::string(name) + " has shape " + shape + ": must be (9,) or (N, 9)");
  }
  if (check_count && (s.count != expected_count || s.batch != expected_batch))
    throw Error(name, std::to_string(s.count), std::string(name) + " holds " + std::to_string(s.count) +
                                                   (s.batch ? " states" : " state") + ": must match q's " +
                                                   std::to_string(expected_count));
  s.data = a.data();
  require_finite(s.data, s.count, 9, name, s.batch);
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
Array vectors_like(const States& s, const Out& out) { return s.batch ? Array({s.count, 9}, out) : Array({9}, out); }

Array mass_matrix(const Robot& r, const Input& q_in, const Out& into) {
  const States q = states(q_in, "q");
  Array out = q.batch ? Array({q.count, 9, 9}, into) : Array({9, 9}, into);
  double* o = out.data();
  const ReleaseForBatch release(q.count);
  for (std::size_t k = 0; k < q.count; ++k) {
    Matrix9<double> h;
    biped7::mass_matrix(r.dynamics, state(q, k), h);
    Eigen::Map<Eigen::Matrix<double, 9, 9, Eigen::RowMajor>>(o + 81 * k) = h;  // NumPy's C order
  }
  return out;
}

Array gravity_forces(const Robot& r, const Input& q_in, const Out& into) {
  const States q = states(q_in, "q");
  Array out = vectors_like(q, into);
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
Array bias_forces(const Robot& r, const Input& q_in, const Input& qd_in, const Out& into) {
  const States q = states(q_in, "q");
  const States qd = states(qd_in, "qd", q.count, q.batch, true);
  Array out = vectors_like(q, into);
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
Array inverse_dynamics(const Robot& r, const Input& q_in, const Input& qd_in, const Input& qdd_in, const Out& into) {
  const States q = states(q_in, "q");
  const States qd = states(qd_in, "qd", q.count, q.batch, true);
  const States qdd = states(qdd_in, "qdd", q.count, q.batch, true);
  Array out = vectors_like(q, into);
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
              const std::string& left, const std::string& right, const Out& into) {
  const States q = states(q_in, "q");
  const States qd = states(qd_in, "qd", q.count, q.batch, true);
  const bool tau_ok = q.batch ? (tau_in.ndim() == 2 && tau_in.shape(0) == q.count && tau_in.shape(1) == 6)
                              : (tau_in.ndim() == 1 && tau_in.shape(0) == 6);
  if (!tau_ok)
    throw Error("tau", "", std::string("tau must have shape ") + (q.batch ? "(N, 6) with q's N" : "(6,)") +
                               ": the six joint torques in joint_names order");
  const double* tau = tau_in.data();
  require_finite(tau, q.count, 6, "tau", q.batch);
  const ContactState contacts{foot_contact(left, "left"), foot_contact(right, "right")};
  Array out = vectors_like(q, into);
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

/// A table's columns as Python receives them: the numbers row by row in column order (phase,
/// support and the simulation's contact_<side> left out, as the CSVs' *_numbers give them), and
/// those words as codes.
struct Table {
  std::vector<std::string> names;
  std::size_t numbers = 0;  // per row
  std::vector<double> values;
  std::vector<std::uint8_t> single_support, right_support;
  bool has_contacts = false;  // the simulation's table: contact_<side> codes (FootContact values)
  std::vector<std::uint8_t> contact_left, contact_right;

  void add_row(Phase phase, Side support) {
    values.resize(values.size() + numbers);
    single_support.push_back(phase == Phase::single_support);
    right_support.push_back(support == Side::right);
  }
  double* last_row() { return values.data() + values.size() - numbers; }
  void add_contacts(const ContactState& c) {
    contact_left.push_back(static_cast<std::uint8_t>(c.left));
    contact_right.push_back(static_cast<std::uint8_t>(c.right));
  }

  /// {"columns": {name: float64 array}, "names", "phase_single", "support_right"} and, for the
  /// simulation, "contact_left", "contact_right" (FootContact codes).
  nb::dict to_python() const {
    const std::size_t rows = single_support.size();
    nb::dict columns;
    std::size_t c = 0;
    for (const std::string& name : names) {
      if (name == "phase" || name == "support" || name == "contact_left" || name == "contact_right") continue;
      Array column({rows});
      double* o = column.data();
      for (std::size_t k = 0; k < rows; ++k) o[k] = values[k * numbers + c];
      columns[name.c_str()] = column.object();
      ++c;
    }
    const auto codes = [rows](const std::vector<std::uint8_t>& v) {
      auto* data = new std::uint8_t[rows];
      if (rows > 0) std::memcpy(data, v.data(), rows);
      nb::capsule owner(data, [](void* p) noexcept { delete[] static_cast<std::uint8_t*>(p); });
      return nb::ndarray<nb::numpy, std::uint8_t>(data, {rows}, owner);
    };
    nb::dict result;
    result["columns"] = columns;
    result["names"] = names;
    result["phase_single"] = codes(single_support);
    result["support_right"] = codes(right_support);
    if (has_contacts) {
      result["contact_left"] = codes(contact_left);
      result["contact_right"] = codes(contact_right);
    }
    return result;
  }
};

template <std::size_t N>
std::vector<double> list(const std::array<double, N>& a) {
  return std::vector<double>(a.begin(), a.end());
}

/// A walk's summary, the fields of biped7.WalkSummary.
nb::dict summary_dict(const WalkSummary& summary) {
  nb::dict s;
  s["steps"] = summary.steps;
  s["duration"] = summary.duration;
  s["samples"] = summary.samples;
  s["min_margin"] = summary.min_margin;
  s["min_margin_time"] = summary.min_margin_time;
  s["least_margin"] = summary.least_margin;
  s["balanced"] = summary.balanced;
  s["peak_tau"] = list(summary.peak_tau);
  s["rms_tau"] = list(summary.rms_tau);
  s["peak_knee_torque"] = summary.peak_knee_torque();
  s["knee_rms"] = summary.knee_rms();
  s["peak_friction_ratio"] = summary.peak_friction_ratio;
  s["max_eom_residual"] = summary.max_eom_residual;
  s["impact_energy_lost"] = summary.impact_energy_lost;
  return s;
}

/// The walk's columns: the gait CSV's numbers in column order (phase and support as codes),
/// and the summary the CLI prints.
nb::dict walk(const Robot& robot, const Config& config, bool detail) {
  Table table;
  table.names = gait_csv_columns();
  if (detail)
    for (const std::string& d : detail_columns()) table.names.push_back(d);
  const std::size_t detail_count = detail ? detail_columns().size() : 0;
  table.numbers = gait_csv_number_count() + detail_count;
  WalkSummary summary;
  {
    nb::gil_scoped_release release;
    const WalkEvaluator<double> w = make_walk(robot.model, config.gait);
    table.values.reserve(w.plan().sample_times().size() * table.numbers);
    summary = run_walk(w, [&](const WalkSample<double>& s) {
      const GaitCsvRow row = to_csv_row(s);
      table.add_row(row.phase, row.support);
      double* values = table.last_row();
      gait_csv_numbers(row, values);
      if (detail) {
        double* extra = values + gait_csv_number_count();
        detail_values(robot.model, s, extra);
        for (std::size_t k = 0; k < detail_count; ++k) extra[k] += 0.0;  // -0 reads back from the CSV as 0
      }
    });
  }
  nb::dict result = table.to_python();
  result["summary"] = summary_dict(summary);
  return result;
}

nb::dict objectives_dict(const GaitObjectives& o) {
  nb::dict d;
  d["knee_peak"] = o.knee_peak;
  d["knee_rms"] = o.knee_rms;
  d["energy"] = o.energy;
  d["min_margin"] = o.min_margin;
  d["summary"] = summary_dict(o.summary);
  return d;
}

/// The hip optimization as biped7-cli optimize runs it, with its options as arguments; the
/// optimized configuration carries the start's control: section, as the CLI's YAML does.
nb::dict optimize(const Robot& robot, const Config& start, const std::string& objective, double min_margin,
                  const std::string& algorithm, const std::map<std::string, std::pair<double, double>>& bounds,
                  bool torso_pitch, bool joint_limits, double search_period) {
  OptimizeSettings settings;
  settings.objective = parse_objective(objective);
  settings.min_margin = min_margin;
  settings.algorithm = parse_algorithm(algorithm);
  for (const auto& [name, interval] : bounds) {
    VariableBounds& b = settings.bounds[static_cast<std::size_t>(parse_design_variable(name))];
    b.lower = interval.first;
    b.upper = interval.second;
  }
  settings.optimize_torso_pitch = torso_pitch;
  settings.joint_limits = joint_limits;
  set_search_period(settings, search_period);
  validate(settings);
  OptimizeResult r;
  {
    nb::gil_scoped_release release;
    r = optimize_gait(robot.model, start.gait, settings);
  }
  if (!r.feasible) throw infeasible_error(r, settings);
  nb::dict d;
  d["config"] = Config{r.params, start.control};
  d["message"] = r.message;
  d["evaluations"] = r.evaluations;
  d["before"] = r.before_valid ? nb::object(objectives_dict(r.before)) : nb::none();
  d["after"] = objectives_dict(r.after);
  nb::dict variables;
  for (std::size_t i = 0; i < design_variable_count; ++i) {
    const auto v = static_cast<DesignVariable>(i);
    if (v == DesignVariable::torso_pitch && !torso_pitch) continue;
    variables[to_string(v)] = std::make_pair(get(r.start, v), get(r.params, v));
  }
  d["variables"] = variables;
  return d;
}

nb::dict step_dict(const StepSummary& s) {
  nb::dict d;
  d["step"] = s.step;
  d["begin"] = s.begin;
  d["end"] = s.end;
  d["samples"] = s.samples;
  d["rms_error"] = s.rms_error;
  d["peak_error"] = s.peak_error;
  d["end_error"] = s.end_error;
  d["end_velocity_error"] = s.end_velocity_error;
  d["peak_velocity_error"] = s.peak_velocity_error;
  d["parameter_error"] = s.parameter_error;
  d["peak_tau"] = s.peak_tau;
  d["peak_tau_joint"] = joint_names[static_cast<std::size_t>(s.peak_tau_joint)];
  d["struck"] = s.struck;
  d["striking"] = s.struck ? nb::object(nb::str(side_name(s.striking))) : nb::none();
  d["heel_speed"] = s.heel_speed;
  d["heel_gap"] = s.heel_gap;
  d["strike_energy_lost"] = s.strike_energy_lost;
  d["strike_pulls"] = s.strike_pulls;
  d["flat_energy_lost"] = s.flat_energy_lost;
  d["pull_samples"] = s.pull_samples;
  d["cop_outside_samples"] = s.cop_outside_samples;
  d["max_constraint_drift"] = s.max_constraint_drift;
  // The contact plant's: offsets of the planned contact changes (NaN where none), by kind.
  nb::dict offsets;
  for (std::size_t k = 0; k < s.contact_offset.size(); ++k)
    offsets[to_string(static_cast<PlannedContact>(k))] = s.contact_offset[k];
  d["contact_offset"] = offsets;
  d["missed_contacts"] = s.missed_contacts;
  d["unplanned_contacts"] = s.unplanned_contacts;
  d["slip_distance"] = s.slip_distance;
  d["least_normal_force"] = s.least_normal_force;
  d["fell"] = s.fell;
  return d;
}

std::vector<double> list(const BaseParameterVector<double>& v) { return std::vector<double>(v.data(), v.data() + v.size()); }

/// The closed-loop simulation as biped7-cli simulate runs it: the simulation CSV's columns, the
/// per-step summaries and the run's totals. `controller` and `mass_error` override the
/// configuration's control: section, as --controller and --mass-error do.
nb::dict simulate(const Robot& robot, const Config& config, const std::optional<std::string>& controller,
                  const std::optional<double>& mass_error) {
  SimulationOptions options = config.control;
  if (controller) options.controller = parse_controller(*controller);
  if (mass_error) set_mass_error(options, *mass_error);
  validate(options);
  Table table;
  table.names = simulation_csv_columns();
  table.numbers = simulation_csv_number_count();
  table.has_contacts = true;
  const BaseParameterVector<double> theta_true = floating_base_base_parameters(robot.model);
  SimulationResult r;
  {
    nb::gil_scoped_release release;
    r = run_simulation(robot.model, config.gait, options, [&](const SimulationRow& row) {
      table.add_row(row.phase, row.support);
      table.add_contacts(row.contacts);
      simulation_csv_numbers(row, theta_true, table.last_row());
    });
  }
  nb::dict d = table.to_python();
  nb::list steps;
  for (const StepSummary& s : r.steps) steps.append(step_dict(s));
  d["steps"] = steps;
  d["controller"] = to_string(r.controller);
  d["duration"] = r.duration;
  d["samples"] = r.samples;
  d["work"] = r.work;
  d["impact_energy_lost"] = r.impact_energy_lost;
  d["friction_energy_lost"] = r.friction_energy_lost;
  d["plant"] = to_string(r.plant);
  d["fall"] = r.fall == FallCause::none ? nb::none() : nb::object(nb::str(to_string(r.fall)));
  d["fall_time"] = r.fall == FallCause::none ? nb::none() : nb::object(nb::float_(r.fall_time));
  d["fall_step"] = r.fall == FallCause::none ? nb::none() : nb::object(nb::int_(r.fall_step));
  d["theta_true"] = list(r.theta_true);
  d["theta_initial"] = list(r.theta_initial);
  d["theta_final"] = list(r.theta_final);
  d["base_parameter_names"] = std::vector<std::string>(base_parameter_names.begin(), base_parameter_names.end());
  return d;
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

// A biped7::python::Array goes to Python as the NumPy array it is, typed as such in the stubs.
namespace nanobind::detail {
template <>
struct type_caster<biped7::python::Array> {
  NB_TYPE_CASTER(biped7::python::Array, const_name("numpy.typing.NDArray[numpy.float64]"))
  bool from_python(handle, uint8_t, cleanup_list*) noexcept { return false; }
  static handle from_cpp(const biped7::python::Array& a, rv_policy, cleanup_list*) noexcept {
    return a.object().inc_ref();
  }
};
template <>
struct type_caster<biped7::python::Out> {
  NB_TYPE_CASTER(biped7::python::Out, const_name("numpy.typing.NDArray[numpy.float64]"))  // the stub adds "| None"
  // Anything: the function checks it and says what is wrong in biped7's words.
  bool from_python(handle src, uint8_t, cleanup_list*) noexcept {
    value.array = borrow(src);
    return true;
  }
  static handle from_cpp(const biped7::python::Out& o, rv_policy, cleanup_list*) noexcept { return o.array.inc_ref(); }
};
}  // namespace nanobind::detail

NB_MODULE(_biped7, m) {
  using namespace biped7;
  using namespace biped7::python;
  m.doc() = "The compiled core of biped7 (use the biped7 package, which documents it).";
  nb::register_exception_translator(translate_errors);

  nb::class_<Robot>(m, "Model", "A robot: its URDF's seven links, and their floating-base dynamics at `gravity`.")
      .def_prop_ro("name", [](const Robot& r) { return r.model.name; })
      .def_prop_ro("source", [](const Robot& r) { return r.model.source; })
      .def_prop_ro("total_mass", [](const Robot& r) { return r.model.total_mass(); })
      .def_prop_ro("gravity", [](const Robot& r) { return r.gravity; })
      .def_prop_ro("urdf", [](const Robot& r) { return r.urdf; })
      .def("__getstate__", [](const Robot& r) { return std::make_tuple(r.urdf, r.model.source, r.gravity); })
      .def("__setstate__", [](Robot& r, const std::tuple<std::string, std::string, double>& state) {
        new (&r) Robot(std::get<0>(state), std::get<1>(state), std::get<2>(state));
      });
  m.def("load_model", &load_robot, nb::arg("path"), nb::arg("gravity"));
  m.def("default_urdf_path", &default_urdf_path);

  nb::class_<Config>(m, "Config")
      .def("to_yaml", &Config::to_yaml)
      .def("to_dict", &config_dict)
      .def("__getstate__", [](const Config& c) { return c.to_yaml(); })
      .def("__setstate__", [](Config& c, const std::string& yaml) { new (&c) Config(parse_config(yaml, "pickled config")); });
  m.def("parse_config", &parse_config, nb::arg("yaml_text"), nb::arg("source"));
  m.def("load_config", &load_config, nb::arg("path"));
  m.def("default_config", [] { return Config{}; });

// Docstrings are literals: nanobind keeps the pointer.
#define BIPED7_STATES                                                                            \
  " q, qd, qdd: (9,) float arrays [base_x, base_z [m], base_pitch, the six joints in joint_names " \
  "order [rad]] and their rates, or (N, 9) for N states at once, the loop in C++. out: an array of "  \
  "the result's shape to write it into (float64, C-contiguous), returned; by default a new one."
  const auto out = nb::arg("out") = nb::none();
  m.def("mass_matrix", &biped7::python::mass_matrix, nb::arg("model"), nb::arg("q"), out,
        "H(q) of the floating-base model: (9, 9), or (N, 9, 9)." BIPED7_STATES);
  m.def("gravity", &biped7::python::gravity_forces, nb::arg("model"), nb::arg("q"), out,
        "G(q) at the model's gravity: (9,), or (N, 9)." BIPED7_STATES);
  m.def("bias", &biped7::python::bias_forces, nb::arg("model"), nb::arg("q"), nb::arg("qd"), out,
        "C(q, qd) qd + G(q): (9,), or (N, 9)." BIPED7_STATES);
  m.def("inverse", &biped7::python::inverse_dynamics, nb::arg("model"), nb::arg("q"), nb::arg("qd"), nb::arg("qdd"), out,
        "H(q) qdd + C(q, qd) qd + G(q), the generalized forces without contact: (9,), or (N, 9)." BIPED7_STATES);
  m.def("forward", &biped7::python::forward, nb::arg("model"), nb::arg("q"), nb::arg("qd"), nb::arg("tau"), nb::arg("left") = "flat",
        nb::arg("right") = "flat", out,
        "qdd from the six joint torques tau ((6,) or (N, 6), joint_names order [N m]) with each foot "
        "'free', 'flat', 'heel' or 'toe' on the ground (its point held): (9,), or (N, 9)." BIPED7_STATES);
  m.def("walk", &biped7::python::walk, nb::arg("model"), nb::arg("config"), nb::arg("detail"));
  m.def("optimize", &biped7::python::optimize, nb::arg("model"), nb::arg("config"), nb::arg("objective"),
        nb::arg("min_margin"), nb::arg("algorithm"), nb::arg("bounds"), nb::arg("torso_pitch"), nb::arg("joint_limits"),
        nb::arg("search_period"));
  m.def("simulate", &biped7::python::simulate, nb::arg("model"), nb::arg("config"), nb::arg("controller").none(),
        nb::arg("mass_error").none());
}
