// Issue 9, point 5: no hidden global state. Deformations of different methods and scenarios run
// concurrently in one process give bit-identical results to the same deformations run alone.
#include <gtest/gtest.h>

#include <thread>

#include "methods/method_registry.h"
#include "reliability_support.h"

namespace vfsd::reliability {
namespace {

struct Job {
  std::string method;
  CylinderScenario scenario;
  double amount = 1.0;
};

/// Builds the problem and deforms it, everything inside the calling thread.
Positions run_job(const Job& job) {
  const auto problem = cylinder_problem(job.scenario);
  auto deformer = make_deformer(job.method, {.threads = 1});
  deformer->prepare(problem);
  return deformer->deform(job.amount).positions;
}

std::vector<Job> jobs() {
  std::vector<Job> out;
  Job bend{"vfsd", {}, 1.0};
  bend.scenario.angle_deg = 75;
  out.push_back(bend);
  Job shift{"vfsd", {}, 0.7};
  shift.scenario.motion = "translate";
  shift.scenario.offset = {0, 0.8, 0.4};
  shift.scenario.segments = 24;
  shift.scenario.rings = 30;
  shift.scenario.integration = R"({"method":"rk4","steps":40})";
  out.push_back(shift);
  Job twist{"vfsd", {}, 1.0};
  twist.scenario.motion = "twist";
  twist.scenario.angle_deg = 120;
  twist.scenario.z_inner = 3.0;
  out.push_back(twist);
  if (find_method("membrane") == nullptr) return out;  // a build without the baselines
  Job membrane{"membrane", {}, 1.0};
  membrane.scenario.angle_deg = 45;
  membrane.scenario.z_outer = 1.0;
  out.push_back(membrane);
  Job arap{"arap", {}, 0.5};
  arap.scenario.segments = 16;
  arap.scenario.rings = 20;
  out.push_back(arap);
  return out;
}

bool bit_identical(const Positions& a, const Positions& b) {
  return a.rows() == b.rows() && (a.array() == b.array()).all();
}

TEST(Concurrency, ConcurrentDeformationsMatchSolitaryOnes) {
  const std::vector<Job> all = jobs();
  std::vector<Positions> alone;
  for (const Job& j : all) alone.push_back(run_job(j));

  for (int round = 0; round < 2; ++round) {
    std::vector<Positions> together(all.size());
    std::vector<std::string> errors(all.size());
    std::vector<std::thread> threads;
    for (std::size_t i = 0; i < all.size(); ++i)
      threads.emplace_back([&, i] {
        try {
          together[i] = run_job(all[i]);
        } catch (const std::exception& e) {
          errors[i] = e.what();
        }
      });
    for (auto& t : threads) t.join();
    for (std::size_t i = 0; i < all.size(); ++i) {
      ASSERT_EQ(errors[i], "") << all[i].method << " job " << i;
      EXPECT_TRUE(bit_identical(together[i], alone[i])) << all[i].method << " job " << i << " round " << round;
    }
  }
}

TEST(Concurrency, OneDeformerPerThreadOnASharedProblem) {
  // The Problem is shared read-only (shared_ptr<const Problem>); each thread has its own deformer.
  CylinderScenario c;
  c.angle_deg = 60;
  const std::shared_ptr<const Problem> problem = cylinder_problem(c);
  const auto solo = [&](double amount) {
    VfsdDeformer d({.threads = 1});
    d.prepare(problem);
    return d.deform(amount).positions;
  };
  const std::vector<double> amounts = {0.25, 0.5, 0.75, 1.0};
  std::vector<Positions> alone;
  for (double a : amounts) alone.push_back(solo(a));
  std::vector<Positions> together(amounts.size());
  std::vector<std::thread> threads;
  for (std::size_t i = 0; i < amounts.size(); ++i) threads.emplace_back([&, i] { together[i] = solo(amounts[i]); });
  for (auto& t : threads) t.join();
  for (std::size_t i = 0; i < amounts.size(); ++i) EXPECT_TRUE(bit_identical(together[i], alone[i])) << amounts[i];
}

}  // namespace
}  // namespace vfsd::reliability
