// The Python module `boomgov` (pybind11, docs/python.md): compile a site, load an artifact, step
// the governor with numpy arrays, simulate a scenario into numpy arrays, verify a trajectory.csv
// against the site. Errors raise boomgov.Error with the command line's one-line message.
#include <pybind11/eigen.h>
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <memory>
#include <optional>
#include <string>

#include "boomgov/compiler/compile_site.hpp"
#include "boomgov/compiler/site_loader.hpp"
#include "boomgov/runtime/artifact.hpp"
#include "boomgov/runtime/explicit_reference_governor.hpp"
#include "boomgov/runtime/files.hpp"
#include "boomgov/runtime/signature.hpp"
#include "boomgov/simulation/compiled_site.hpp"
#include "boomgov/simulation/simulator.hpp"
#include "boomgov/verify/verify_files.hpp"
#include "exit_codes.hpp"

namespace py = pybind11;

namespace boomgov::python {
namespace {

// A compiled site and what compiling it said.
struct PyArtifact {
  CompiledSite site;
  std::vector<std::string> warnings;
};

std::shared_ptr<PyArtifact> compile_file(const std::string& path) {
  auto out = std::make_shared<PyArtifact>();
  const Site site = load_site(path);  // InputError: FILE:LINE: FIELD: problem
  CompileReport report;
  out->site = compile_site(site, report);
  out->warnings = report.warnings;
  return out;
}

std::shared_ptr<PyArtifact> load_file(const std::string& path, const std::optional<std::string>& trusted_key) {
  auto out = std::make_shared<PyArtifact>();
  std::string error;
  PublicKey key{};
  if (trusted_key && !read_public_key(*trusted_key, key, error)) throw InputError(error);
  if (!load_compiled_site(path, out->site, error, trusted_key ? &key : nullptr)) throw InputError(error);
  return out;
}

// The project's one atomic writer (runtime/.../files.hpp), as `boomgov compile` writes.
void save_file(const PyArtifact& a, const std::string& path) {
  std::string error;
  if (!write_file_atomically(path, serialize_compiled_site(a.site), error)) throw InputError(error);
}

// The governor with the artifact it was built from kept alive beside it.
class PyGovernor {
 public:
  explicit PyGovernor(std::shared_ptr<PyArtifact> a)
      : artifact_(std::move(a)),
        erg_(artifact_->site.artifact) {}

  // With integral action the governor keeps the inner loop's integrator xi, as the C interface
  // does (runtime/c): reset sets it to 0, each torque() advances it by one control period, each
  // step() reads it; without, xi stays 0 and changes nothing.
  py::tuple reset(const Vector8& x0, const Vector2& v0) {
    xi_.setZero();
    return result(erg_.reset(x0, v0));
  }
  py::tuple step(const Vector8& x, const Vector2& r) { return result(erg_.step(x, xi_, r)); }
  Vector2 torque(const Vector8& x, const Vector2& v) {
    const Vector2 u = erg_.controller().torque(x, v, xi_);
    xi_ = erg_.controller().integrate(xi_, x, v);
    return u;
  }
  Vector2 integrator() const { return xi_; }
  double control_period() const { return artifact_->site.artifact.timing.control_period(); }
  double governor_period() const { return artifact_->site.artifact.timing.governor_period(); }
  // The payload measured at the start of a lift (docs/erg.md, "Payload"); refused with InputError.
  void set_payload(double mass, double accuracy) {
    const Artifact& a = artifact_->site.artifact;
    if (erg_.set_payload(mass, accuracy) != PayloadStatus::ok) throw InputError("set_payload: " + a.payload_problem(mass, accuracy));
  }
  std::string describe(int limiting) const { return erg_.describe(limiting); }
  double payload_at_rest() const { return erg_.payload_at_rest(); }

 private:
  static py::tuple result(const GovernorOutput& o) {
    return py::make_tuple(o.applied, to_string(o.status), o.safety_margin, o.limiting_constraint);
  }
  std::shared_ptr<PyArtifact> artifact_;
  ExplicitReferenceGovernor erg_;
  Vector2 xi_ = Vector2::Zero();
};

// boomgov run's simulation (tools/boomgov/command_run.cpp), as numpy arrays.
py::dict simulate_scenario(const PyArtifact& a, const std::string& scenario_name, const std::string& governor,
                           const std::string& plant_kinematics) {
  const Artifact& artifact = a.site.artifact;
  const Scenario* scenario = a.site.find_scenario(scenario_name);
  if (!scenario) throw InputError("scenario '" + scenario_name + "': not in the artifact");
  if (governor != "erg" && governor != "none") throw InputError("governor '" + governor + "': expected 'erg' or 'none'");
  if (plant_kinematics != "exact" && plant_kinematics != "paper")
    throw InputError("plant '" + plant_kinematics + "': expected 'exact' or 'paper'");
  const Controller controller = artifact.controller();
  const CraneModel plant{artifact.crane, plant_kinematics == "paper" ? PlantModel::paper : PlantModel::exact};
  std::unique_ptr<ExplicitReferenceGovernor> erg;
  if (governor == "erg") erg = std::make_unique<ExplicitReferenceGovernor>(artifact);
  SimulationResult r;
  {
    py::gil_scoped_release release;  // a 120 s scenario takes ~0.1 s
    r = simulate(plant, controller, *scenario, artifact.limits, a.site.simulation, erg.get());
  }
  const auto n = static_cast<py::ssize_t>(r.samples.size());
  py::array_t<double> t(n), margin(n);
  py::array_t<double> x({n, py::ssize_t{8}}), u({n, py::ssize_t{2}}), v({n, py::ssize_t{2}}), req({n, py::ssize_t{2}}),
      load({n, py::ssize_t{3}});
  py::array_t<int> limiting(n);
  py::list status;
  auto T = t.mutable_unchecked<1>();
  auto M = margin.mutable_unchecked<1>();
  auto X = x.mutable_unchecked<2>();
  auto U = u.mutable_unchecked<2>();
  auto V = v.mutable_unchecked<2>();
  auto R = req.mutable_unchecked<2>();
  auto P = load.mutable_unchecked<2>();
  auto L = limiting.mutable_unchecked<1>();
  for (py::ssize_t i = 0; i < n; ++i) {
    const TrajectorySample& s = r.samples[static_cast<std::size_t>(i)];
    T(i) = s.time;
    M(i) = s.safety_margin;
    L(i) = s.limiting_constraint;
    for (int k = 0; k < 8; ++k) X(i, k) = s.x(k);
    for (int k = 0; k < 2; ++k) U(i, k) = s.u(k), V(i, k) = s.applied(k), R(i, k) = s.requested(k);
    for (int k = 0; k < 3; ++k) P(i, k) = s.load(k);
    status.append(to_string(s.status));
  }
  py::list violations, references;
  for (const ViolationEvent& e : r.violations)
    violations.append(py::dict(py::arg("kind") = std::string(to_string(e.kind)), py::arg("name") = e.name, py::arg("start") = e.start,
                               py::arg("end") = e.end, py::arg("worst") = e.worst));
  for (const ReferenceOutcome& o : r.references)
    references.append(py::dict(py::arg("target") = o.target, py::arg("requested_at") = o.requested_at,
                               py::arg("reached") = o.reached, py::arg("time_to_within") = o.time_to_within,
                               py::arg("time_to_settled") = o.time_to_settled));
  py::dict out;
  out["t"] = t, out["x"] = x, out["u"] = u, out["applied"] = v, out["requested"] = req, out["load"] = load;
  out["safety_margin"] = margin, out["limiting_constraint"] = limiting, out["status"] = status;
  out["violations"] = violations, out["references"] = references, out["min_clearance"] = r.min_clearance;
  out["peak_swing"] = std::max(r.peak_theta1, r.peak_theta2);
  out["stalled_at"] = r.stalled_at, out["infeasible_start"] = r.infeasible_start;
  out["plant_failed"] = r.plant_failed, out["failure"] = r.failure, out["end_time"] = r.end_time;
  return out;
}

// boomgov verify (tools/boomgov/command_verify.cpp) as Python values: the report the command
// writes with -o (docs/formats.md, "Verify report"), its points as numpy arrays, plus the line it
// prints and the status it ends with.
py::dict verify_file(const std::string& trajectory, const std::string& site, const std::optional<std::string>& octomap) {
  verify::Report r;
  {
    py::gil_scoped_release release;
    r = verify::verify_files(trajectory, site, octomap.value_or(""));
  }
  py::dict out = py::module_::import("json").attr("loads")(verify::report_json(r));
  const py::module_ np = py::module_::import("numpy");
  auto points = [&](py::dict d) {
    for (py::handle key : py::list(d))  // the keys first: values change, the dict's size does not
      if (const std::string name = py::str(key); name == "point" || name.ends_with("_at")) d[key] = np.attr("array")(d[key]);
  };
  for (py::handle obstacle : out["obstacles"]) points(obstacle.cast<py::dict>());
  if (!out["first_intrusion"].is_none()) points(out["first_intrusion"].cast<py::dict>());
  out["status"] = !r.clear() ? "intrusion" : !r.certified() ? "not_certified" : "certified";
  out["exit_code"] = static_cast<int>(!r.clear() ? cli::kExitIntrusion : !r.certified() ? cli::kExitNotCertified : cli::kExitOk);
  out["summary"] = verify::summary_line(r);
  return out;
}

}  // namespace
}  // namespace boomgov::python

PYBIND11_MODULE(boomgov, m) {
  using namespace boomgov;
  using namespace boomgov::python;
  m.doc() = "boomgov: constraint control of a boom crane (Explicit Reference Governor over an LQR). docs/python.md";
  // boomgov.Error (a ValueError) carries the one-line message of the command line.
  py::register_exception<InputError>(m, "Error", PyExc_ValueError);

  py::class_<PyArtifact, std::shared_ptr<PyArtifact>>(m, "Artifact", "A compiled site (docs/formats.md)")
      .def_property_readonly("site_name", [](const PyArtifact& a) { return a.site.artifact.site_name; })
      .def_property_readonly("site_path", [](const PyArtifact& a) { return a.site.artifact.site_path; })
      .def_property_readonly("warnings", [](const PyArtifact& a) { return a.warnings; })
      .def_property_readonly("scenarios", [](const PyArtifact& a) {
        std::vector<std::string> names;
        for (const Scenario& s : a.site.scenarios) names.push_back(s.name);
        return names;
      })
      .def_property_readonly("governor_period", [](const PyArtifact& a) { return a.site.artifact.timing.governor_period(); })
      .def_property_readonly("polygons", [](const PyArtifact& a) { return a.site.artifact.polygons.size(); })
      .def_property_readonly("limits", [](const PyArtifact& a) {
        const SafetyLimits& l = a.site.artifact.limits;
        return py::dict(py::arg("pitch_min") = l.theta3_min, py::arg("pitch_max") = l.theta3_max,
                        py::arg("swing") = l.swing_limit, py::arg("ground_z") = l.ground_z,
                        py::arg("load_radius") = l.load_radius, py::arg("obstacles") = l.boxes.size());
      })
      .def("save", &save_file, py::arg("path"), "Write the artifact (JSON, docs/formats.md)");

  m.def("compile_site", &compile_file, py::arg("site_path"), "Compile a site file (YAML) into an Artifact");
  m.def("load_artifact", &load_file, py::arg("path"), py::arg("trusted_key") = py::none(),
        "Load a compiled artifact; refused when corrupt or invalid, and, given a public key file (boomgov keygen), "
        "when it is not signed by that key");

  py::class_<PyGovernor>(m, "Governor", "The Explicit Reference Governor of an artifact (docs/erg.md)")
      .def(py::init<std::shared_ptr<PyArtifact>>(), py::arg("artifact"))
      .def("reset", &PyGovernor::reset, py::arg("x0"), py::arg("v0"),
           "Start from state x0 [8] with applied reference v0 [2]: (v, status, safety_margin, limiting_constraint)")
      .def("step", &PyGovernor::step, py::arg("x"), py::arg("r"),
           "One governor period: (v, status, safety_margin, limiting_constraint)")
      .def("torque", &PyGovernor::torque, py::arg("x"), py::arg("v"),
           "The inner loop's torque u [2] (eq 20); with integral action it also advances the integrator: call once per control period")
      .def("integrator", &PyGovernor::integrator, "The inner loop's integrator state xi [2] (0 without integral action)")
      .def_property_readonly("control_period", &PyGovernor::control_period, "The inner loop's period [s]")
      .def_property_readonly("governor_period", &PyGovernor::governor_period, "The governor's period Ts [s]")
      .def("set_payload", &PyGovernor::set_payload, py::arg("mass"), py::arg("accuracy") = 0.0,
           "The payload measured at the start of a lift [kg] and its relative accuracy (0.05 = 5 %); then reset")
      .def("describe", &PyGovernor::describe, py::arg("limiting_constraint"), "Name of a constraint index")
      .def_property_readonly("payload_at_rest", &PyGovernor::payload_at_rest,
                             "The payload the boom's torque held while the crane was still for a second or more [kg]; NaN before");

  m.def("simulate", &simulate_scenario, py::arg("artifact"), py::arg("scenario") = "paper", py::arg("governor") = "erg",
        py::arg("plant") = "exact", "Simulate a scenario as `boomgov run` does: a dict of numpy arrays");
  m.def("verify", &verify_file, py::arg("trajectory"), py::arg("site"), py::arg("octomap") = py::none(),
        "Replay a trajectory.csv against the site's boxes (or an octree's voxels) as `boomgov verify` does: "
        "a dict with status, exit_code, clearances per obstacle, the first intrusion and gap");
}
