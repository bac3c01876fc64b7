// The `vfsd` Python module (README "Using the testbed as a library"): problems from numpy arrays and
// two polygons (or a scenario file), every registered method at any amount, reports and metrics as
// dicts. Errors are the library's typed exceptions with the same messages (vfsd.InvalidInput is a
// ValueError, vfsd.IoError an OSError, vfsd.SolverFailure and vfsd.BackendUnavailable RuntimeErrors).
// Arrays: V is copied once into the problem (the library's column-major Eigen layout); positions and
// normals of a result are returned without a copy (views of the result's own buffers, which the array
// keeps alive); Problem.V / Problem.F / Problem.regions are read-only views of the problem.
// Deformer.deform releases the GIL: two Python threads with a deformer each run in parallel.
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <cmath>
#include <memory>
#include <mutex>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "core/errors.h"
#include "mesh/io.h"
#include "mesh/validate.h"
#include "methods/method_registry.h"
#include "metrics/metric_registry.h"
#include "scenario/problem_builder.h"
#include "scenario/scenario.h"
#include "sweep/deformation_report.h"

namespace py = pybind11;

namespace {

using vfsd::InvalidInput;

/// nlohmann::json → Python object (through the json module: exact for every JSON value).
py::object to_python(const nlohmann::json& j) { return py::module_::import("json").attr("loads")(j.dump()); }

/// Python object → nlohmann::json (dicts, lists, numbers, strings, numpy arrays via tolist()).
nlohmann::json to_json(const py::handle& obj, const std::string& what) {
  py::object o = py::reinterpret_borrow<py::object>(obj);
  if (py::isinstance<py::array>(o)) o = o.attr("tolist")();
  std::string text;
  try {
    text = py::module_::import("json").attr("dumps")(o, py::arg("allow_nan") = true).cast<std::string>();
  } catch (const py::error_already_set& e) {
    VFSD_THROW(InvalidInput, what, ": not JSON-serialisable (", e.what(), ")");
  }
  nlohmann::json j = nlohmann::json::parse(text, nullptr, /*allow_exceptions=*/false);
  // JSON has no NaN or Infinity (json.dumps writes them as extensions, which do not parse).
  if (j.is_discarded()) VFSD_THROW(InvalidInput, what, ": not valid JSON (", text.substr(0, 80), "): a NaN or infinity?");
  return j;
}

/// A C-contiguous (rows × 3) array of `kind` ('f' floating, 'i' integer) as that dtype, or InvalidInput
/// naming `what`, the expected and the actual shape or dtype.
py::array require_rows3(const py::handle& obj, const std::string& what, char kind) {
  if (!py::isinstance<py::array>(obj))
    VFSD_THROW(InvalidInput, what, ": expected a numpy array of shape (n, 3), got ",
               py::str(py::type::of(obj).attr("__name__")).cast<std::string>());
  py::array a = py::reinterpret_borrow<py::array>(obj);
  const char k = a.dtype().kind();
  const bool ok_kind = kind == 'f' ? k == 'f' : (k == 'i' || k == 'u');
  if (!ok_kind)
    VFSD_THROW(InvalidInput, what, ": expected dtype ", kind == 'f' ? "float64 (or another float)" : "an integer type",
               ", got ", py::str(a.dtype()).cast<std::string>());
  if (a.ndim() != 2 || a.shape(1) != 3) {
    std::string shape = "(";
    for (py::ssize_t d = 0; d < a.ndim(); ++d) shape += (d ? ", " : "") + std::to_string(a.shape(d));
    VFSD_THROW(InvalidInput, what, ": expected shape (n, 3), got ", shape, a.ndim() == 1 ? ",)" : ")");
  }
  return a;
}

vfsd::Mesh mesh_from_arrays(const py::handle& V_obj, const py::handle& F_obj, const std::string& what) {
  const auto V = require_rows3(V_obj, what + ": V", 'f').cast<py::array_t<double, py::array::c_style | py::array::forcecast>>();
  const auto F = require_rows3(F_obj, what + ": F", 'i').cast<py::array_t<long long, py::array::c_style | py::array::forcecast>>();
  vfsd::Mesh mesh;
  mesh.V.resize(V.shape(0), 3);
  mesh.F.resize(F.shape(0), 3);
  const auto v = V.unchecked<2>();
  for (py::ssize_t i = 0; i < V.shape(0); ++i)
    for (int c = 0; c < 3; ++c) mesh.V(i, c) = v(i, c);
  const auto f = F.unchecked<2>();
  for (py::ssize_t i = 0; i < F.shape(0); ++i)
    for (int c = 0; c < 3; ++c) {
      const long long idx = f(i, c);
      VFSD_CHECK(idx >= 0 && idx < V.shape(0), what, ": F: face ", i, " has vertex index ", idx, " outside [0, ",
                 V.shape(0), ")");
      mesh.F(i, c) = static_cast<int>(idx);
    }
  vfsd::validate_mesh(mesh, what);  // non-finite coordinates, repeated corners, empty meshes
  return mesh;
}

/// Deformed positions (rows × 3 floats, finite) over a mesh of `rows` vertices.
vfsd::Positions positions_from_array(const py::handle& obj, const std::string& what, Eigen::Index rows) {
  const auto P = require_rows3(obj, what, 'f').cast<py::array_t<double, py::array::c_style | py::array::forcecast>>();
  VFSD_CHECK(P.shape(0) == rows, what, ": ", P.shape(0), " positions for ", rows, " rest vertices");
  vfsd::Positions out(rows, 3);
  const auto p = P.unchecked<2>();
  for (py::ssize_t i = 0; i < P.shape(0); ++i)
    for (int c = 0; c < 3; ++c) {
      out(i, c) = p(i, c);
      VFSD_CHECK(std::isfinite(out(i, c)), what, ": vertex ", i, " has a non-finite coordinate");
    }
  return out;
}

/// A read-only numpy view of column-major #rows×3 data owned by `owner`.
template <class T>
py::array view_rows3(const T* data, Eigen::Index rows, py::handle owner) {
  py::array a(py::dtype::of<T>(), {static_cast<py::ssize_t>(rows), py::ssize_t{3}},
              {static_cast<py::ssize_t>(sizeof(T)), static_cast<py::ssize_t>(sizeof(T) * rows)}, data, owner);
  py::detail::array_proxy(a.ptr())->flags &= ~py::detail::npy_api::NPY_ARRAY_WRITEABLE_;
  return a;
}

/// Positions moved into a capsule: the returned array owns them (no copy).
py::array own_positions(vfsd::Positions&& p) {
  auto* heap = new vfsd::Positions(std::move(p));
  py::capsule owner(heap, [](void* q) { delete static_cast<vfsd::Positions*>(q); });
  return py::array(py::dtype::of<double>(), {static_cast<py::ssize_t>(heap->rows()), py::ssize_t{3}},
                   {static_cast<py::ssize_t>(sizeof(double)), static_cast<py::ssize_t>(sizeof(double) * heap->rows())},
                   heap->data(), owner);
}

struct PyProblem {
  std::shared_ptr<vfsd::Problem> problem;
};

std::shared_ptr<PyProblem> problem_from_arrays(const py::handle& V, const py::handle& F, const py::handle& inner,
                                               const py::handle& outer, const py::handle& knob, const py::handle& motion,
                                               const py::handle& joint, double t_inner, double t_outer, double w_inner,
                                               double w_outer, int k, const py::handle& integration,
                                               const std::string& name) {
  vfsd::Mesh rest = mesh_from_arrays(V, F, name);
  auto polygon = [&](const py::handle& pts, const char* which) {
    const std::string what = name + ": " + which;
    const auto a = require_rows3(pts, what, 'f').cast<py::array_t<double, py::array::c_style | py::array::forcecast>>();
    nlohmann::json points = nlohmann::json::array();
    const auto p = a.unchecked<2>();
    for (py::ssize_t i = 0; i < a.shape(0); ++i) {
      for (int c = 0; c < 3; ++c)
        VFSD_CHECK(std::isfinite(p(i, c)), what, ": point ", i, " has a non-finite coordinate (", p(i, c), ")");
      points.push_back({p(i, 0), p(i, 1), p(i, 2)});
    }
    return points;  // fewer than 3 points: the scenario parser's "a closed polygon needs at least 3 points"
  };
  nlohmann::json s = {{"name", name},
                      {"mesh", "python arrays"},
                      {"boundaries",
                       {{"k", k},
                        {"inner", {{"points", polygon(inner, "inner")}, {"threshold", t_inner}, {"weight", w_inner}}},
                        {"outer", {{"points", polygon(outer, "outer")}, {"threshold", t_outer}, {"weight", w_outer}}}}},
                      {"handle", {{"knob", to_json(knob, name + ": knob")}}},
                      {"motion", to_json(motion, name + ": motion")}};
  if (!joint.is_none()) s["handle"]["joint"] = to_json(joint, name + ": joint");
  if (!integration.is_none()) s["integration"] = to_json(integration, name + ": integration");
  // The scenario parser checks everything a scenario file is checked for, in the same words.
  const vfsd::Scenario scenario = vfsd::parse_scenario(s.dump(), name);
  return std::make_shared<PyProblem>(PyProblem{vfsd::build_problem(scenario, std::move(rest))});
}

struct PyDeformer {
  std::shared_ptr<vfsd::Deformer> deformer;
  std::shared_ptr<vfsd::Problem> problem;
  std::mutex busy;  // one deform at a time per deformer (each thread should use its own)
};

struct PyResult {
  std::shared_ptr<vfsd::Deformer> deformer;
  std::shared_ptr<vfsd::Problem> problem;
  /// The problem the result indexes: the deformer's result_problem() (vfsd-refined: the refined mesh,
  /// other connectivity and more vertices), else `problem`.
  std::shared_ptr<const vfsd::Problem> mesh_problem;
  vfsd::DeformResult result;
  double amount = 1.0;
};

nlohmann::json result_report(const PyResult& r, const std::vector<std::string>& metrics) {
  vfsd::require_known_metrics(metrics, "metrics");
  const nlohmann::json j = vfsd::measured_report(*r.problem, *r.deformer, r.amount, r.result, metrics);
  vfsd::require_finite_json(j, r.problem->name + ": report");
  return j;
}

}  // namespace

PYBIND11_MODULE(vfsd, m) {
  m.doc() = "VFSD testbed: implicit-boundary vector-field shape deformation and its baselines";
  static py::exception<vfsd::InvalidInput> invalid(m, "InvalidInput", PyExc_ValueError);
  static py::exception<vfsd::IoError> io(m, "IoError", PyExc_OSError);
  static py::exception<vfsd::SolverFailure> solver(m, "SolverFailure", PyExc_RuntimeError);
  static py::exception<vfsd::BackendUnavailable> backend(m, "BackendUnavailable", PyExc_RuntimeError);
  py::register_exception_translator([](std::exception_ptr p) {
    try {
      if (p) std::rethrow_exception(p);
    } catch (const vfsd::InvalidInput& e) {
      invalid(e.what());
    } catch (const vfsd::IoError& e) {
      io(e.what());
    } catch (const vfsd::SolverFailure& e) {
      solver(e.what());
    } catch (const vfsd::BackendUnavailable& e) {
      backend(e.what());
    } catch (const nlohmann::json::exception& e) {
      invalid(e.what());
    }
  });

  m.def("method_names", &vfsd::method_names, "The methods of this build, in `vfsd compare` order.");
  m.def("metric_names", &vfsd::metric_names, "Every metric of the registry.");
  m.def("default_metric_names", &vfsd::default_metric_names, "The metrics a report computes by default.");
  m.def(
      "load_mesh",
      [](const std::string& spec) {
        vfsd::Mesh mesh = vfsd::load_mesh(spec);
        py::array V = own_positions(std::move(mesh.V));
        py::array_t<int> F({static_cast<py::ssize_t>(mesh.F.rows()), py::ssize_t{3}});
        auto f = F.mutable_unchecked<2>();
        for (Eigen::Index i = 0; i < mesh.F.rows(); ++i)
          for (int c = 0; c < 3; ++c) f(i, c) = mesh.F(i, c);
        return py::make_tuple(V, F);
      },
      py::arg("spec"), "(V, F) of a mesh file (.off .obj .ply .stl) or a builtin: spec.");

  py::class_<PyProblem, std::shared_ptr<PyProblem>>(m, "Problem",
                                                    "One deformation problem: rest mesh, two polygons, regions, motion.")
      .def(py::init(&problem_from_arrays), py::arg("V"), py::arg("F"), py::arg("inner"), py::arg("outer"),
           py::arg("knob"), py::arg("motion"), py::arg("joint") = py::none(), py::arg("t_inner") = 0.1,
           py::arg("t_outer") = 0.1, py::arg("w_inner") = 1.0, py::arg("w_outer") = 1.0, py::arg("k") = 2,
           py::arg("integration") = py::none(), py::arg("name") = "python",
           "V (n,3) float, F (m,3) int, inner/outer (p,3) closed polygons, knob (3,), motion as in a scenario "
           "file (docs/design.md \"Scenario file\"), joint for rotate/twist.")
      .def_static(
          "from_scenario",
          [](const std::string& path) {
            return std::make_shared<PyProblem>(PyProblem{vfsd::build_problem(vfsd::load_scenario(path))});
          },
          py::arg("path"), "The problem of a scenario JSON file.")
      .def_property_readonly("name", [](const PyProblem& p) { return p.problem->name; })
      .def_property_readonly(
          "V", [](py::object self) { return view_rows3(self.cast<PyProblem&>().problem->rest.V.data(), self.cast<PyProblem&>().problem->rest.V.rows(), self); },
          "rest positions (read-only view, no copy)")
      .def_property_readonly(
          "F", [](py::object self) { return view_rows3(self.cast<PyProblem&>().problem->rest.F.data(), self.cast<PyProblem&>().problem->rest.F.rows(), self); },
          "faces (read-only view, no copy)")
      .def_property_readonly(
          "regions",
          [](py::object self) {
            const auto& labels = self.cast<PyProblem&>().problem->regions.labels;
            static_assert(sizeof(vfsd::Region) == 1);
            py::array a(py::dtype::of<std::uint8_t>(), {static_cast<py::ssize_t>(labels.size())}, {py::ssize_t{1}},
                        reinterpret_cast<const std::uint8_t*>(labels.data()), self);
            py::detail::array_proxy(a.ptr())->flags &= ~py::detail::npy_api::NPY_ARRAY_WRITEABLE_;
            return a;
          },
          "per-vertex labels: 0 handle, 1 inner band, 2 support, 3 outer band, 4 fixed (read-only view)")
      .def_property_readonly("region_counts", [](const PyProblem& p) {
        py::dict d;
        for (int r = 0; r < 5; ++r) d[vfsd::region_name(static_cast<vfsd::Region>(r))] = p.problem->regions.counts[r];
        return d;
      });

  py::class_<PyResult, std::shared_ptr<PyResult>>(m, "Result", "One deformation: positions, normals, its report.")
      .def_property_readonly("positions",
                             [](py::object self) {
                               auto& r = self.cast<PyResult&>();
                               return view_rows3(r.result.positions.data(), r.result.positions.rows(), self);
                             }, "deformed positions (n,3), a read-only view of the result (no copy)")
      .def_property_readonly("normals",
                             [](py::object self) {
                               auto& r = self.cast<PyResult&>();
                               return view_rows3(r.result.normals.data(), r.result.normals.rows(), self);
                             }, "unit vertex normals (n,3), read-only view")
      .def_property_readonly("amount", [](const PyResult& r) { return r.amount; })
      .def_property_readonly(
          "F",
          [](py::object self) {
            const auto& F = self.cast<PyResult&>().mesh_problem->rest.F;
            return view_rows3(F.data(), F.rows(), self);
          },
          "faces (m,3) of the result mesh, a read-only view: the problem's faces, except for a method that "
          "changes the connectivity (vfsd-refined: the refined mesh's faces)")
      .def_property_readonly(
          "rest_V",
          [](py::object self) {
            const auto& V = self.cast<PyResult&>().mesh_problem->rest.V;
            return view_rows3(V.data(), V.rows(), self);
          },
          "rest positions (n,3) of the result mesh, a read-only view (vfsd-refined: the problem's vertices, "
          "then the inserted ones)")
      .def_property_readonly(
          "num_vertices", [](const PyResult& r) { return r.result.positions.rows(); },
          "vertices of the result mesh (vfsd-refined: more than the problem's)")
      .def_property_readonly(
          "changes_connectivity", [](const PyResult& r) { return r.mesh_problem != r.problem; },
          "True when the result mesh is not the problem's mesh (vfsd-refined)")
      .def(
          "report",
          [](const PyResult& r, const std::optional<std::vector<std::string>>& metrics) {
            return to_python(result_report(r, metrics.value_or(vfsd::default_metric_names())));
          },
          py::arg("metrics") = py::none(),
          "The report of docs/design.md \"Report (JSON) keys\" as a dict, with the given metrics "
          "(default: the default metrics).");

  py::class_<PyDeformer, std::shared_ptr<PyDeformer>>(m, "Deformer", "A registered method (vfsd.method_names()).")
      .def(py::init([](const std::string& method, int threads, const std::string& backend, bool preflight) {
             vfsd::MethodOptions o;
             o.threads = threads;
             o.backend = backend;
             o.preflight = preflight;
             auto d = std::make_shared<PyDeformer>();
             d->deformer = std::shared_ptr<vfsd::Deformer>(vfsd::make_deformer(method, o));
             return d;
           }),
           py::arg("method") = "vfsd", py::arg("threads") = 0, py::arg("backend") = "cpu", py::arg("preflight") = true)
      .def_property_readonly("method", [](const PyDeformer& d) { return d.deformer->method(); })
      .def(
          "prepare",
          [](PyDeformer& d, const PyProblem& p) {
            std::lock_guard lock(d.busy);
            d.deformer->prepare(p.problem);
            d.problem = p.problem;
          },
          py::arg("problem"), "Once per problem (factorisations, field set-up).")
      .def(
          "deform",
          [](PyDeformer& d, double amount) {
            VFSD_CHECK(d.problem != nullptr, d.deformer->method(), ": deform before prepare");
            auto r = std::make_shared<PyResult>();
            {
              py::gil_scoped_release release;
              std::lock_guard lock(d.busy);
              r->result = d.deformer->deform(amount);
            }
            r->deformer = d.deformer;
            r->problem = d.problem;
            r->mesh_problem = d.deformer->result_problem();
            if (!r->mesh_problem) r->mesh_problem = d.problem;
            r->amount = amount;
            // The one failure policy of every command (deformation_report.h).
            const std::string failure = vfsd::result_failure(r->result, d.deformer->method());
            if (!failure.empty()) VFSD_THROW(vfsd::SolverFailure, d.problem->name, ": ", failure);
            return r;
          },
          py::arg("amount") = 1.0, "Deforms by amount λ of the motion (the GIL is released meanwhile).");

  m.def(
      "metrics",
      [](const PyProblem* problem, const py::handle& V, const py::handle& F, const py::handle& deformed,
         const std::optional<std::vector<std::string>>& names) {
        std::vector<std::string> selected = names.value_or(vfsd::default_metric_names());
        vfsd::require_known_metrics(selected, "metrics");
        vfsd::Mesh rest = problem ? problem->problem->rest : mesh_from_arrays(V, F, "metrics");
        const vfsd::Positions moved = positions_from_array(deformed, "metrics: deformed", rest.V.rows());
        vfsd::MetricInput in;
        in.rest = &rest;
        in.deformed = &moved;
        in.regions = problem ? &problem->problem->regions : nullptr;
        in.problem = problem ? problem->problem.get() : nullptr;
        const nlohmann::json j = vfsd::compute_metrics(selected, in);
        vfsd::require_finite_json(j, "metrics");
        return to_python(j);
      },
      py::arg("problem") = nullptr, py::arg("V") = py::none(), py::arg("F") = py::none(), py::arg("deformed"),
      py::arg("names") = py::none(),
      "The metrics block for deformed positions over a problem's rest mesh (or over V, F).");
}
