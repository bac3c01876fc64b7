// The "reference_error" metric: the accuracy a VFSD timing was measured at, the largest distance of
// a support vertex from its RK4 path line of 1000 fixed steps (deform/reference_error.h); null for
// methods that are not space deformations.
#include "deform/reference_error.h"
#include "metrics/metric.h"

namespace vfsd {

namespace fmt = metric_format;

namespace {

void compute_reference_error(const MetricInput& in, const MetricOptions&, nlohmann::json& m) {
  m["reference_error"] = nullptr;
  if (!in.space_deformation || !in.problem || !in.amount) {
    m["reference_error_null_reason"] = in.problem ? "the method is not a space deformation (no flow to integrate)"
                                                  : "no scenario (the flow is defined by the problem)";
    return;
  }
  const ReferenceError e = vfsd_reference_error(*in.problem, *in.amount, *in.deformed);
  m["reference_error"] = {{"max_relative", e.max_relative}, {"samples", e.samples}, {"rk4_steps", e.rk4_steps}};
}

std::string summarize_reference_error(const nlohmann::json& m) {
  return "  reference err.  " + fmt::value(m, "reference_error.max_relative") + " x bbox diagonal (" +
         fmt::value(m, "reference_error.samples") + " support vertices vs RK4 " +
         fmt::value(m, "reference_error.rk4_steps") + " steps)" + fmt::reason(m, "reference_error_null_reason") +
         "\n";
}

}  // namespace

Metric reference_error_metric() {
  Metric m;
  m.name = "reference_error";
  m.summary = "VFSD only: max distance of a support vertex from its 1000-step RK4 path line (x diagonal)";
  m.default_on = false;
  m.keys = {"reference_error"};
  m.null_reason_key = "reference_error_null_reason";
  m.compute = compute_reference_error;
  m.columns = {{"reference_error", "reference_error.max_relative"}};
  m.summarize = summarize_reference_error;
  return m;
}

}  // namespace vfsd
