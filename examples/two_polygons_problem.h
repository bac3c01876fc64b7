#pragma once
/// \file two_polygons_problem.h
/// The problem both examples deform: a closed cylinder (radius 1, height 4 along +z), an inner polygon
/// (octagon at z = 3.4) around the end that moves, an outer one (octagon at z = 0.6) around the part
/// that stays, and a 90° bend about the x axis through the joint (0, 0, 2). Everything is given in code;
/// a scenario file (docs/design.md "Scenario file") says the same in JSON.
#include <cmath>
#include <memory>
#include <numbers>
#include <vector>

#include "deform/problem.h"
#include "mesh/builtin.h"

namespace example {

/// `n` points on the circle of radius r about the z axis at height z: a closed polygon (the last point
/// joins the first).
inline std::vector<Eigen::Vector3d> ring(double z, int n = 8, double r = 1.0) {
  std::vector<Eigen::Vector3d> points;
  for (int i = 0; i < n; ++i) {
    const double a = 2.0 * std::numbers::pi * i / n;
    points.emplace_back(r * std::cos(a), r * std::sin(a), z);
  }
  return points;
}

/// \param bend_deg the bend of the full motion (amount 1), in degrees.
inline std::shared_ptr<vfsd::Problem> two_polygons_problem(double bend_deg = 90.0) {
  vfsd::Mesh rest = vfsd::make_cylinder({.radius = 1.0, .height = 4.0, .segments = 32, .rings = 40});
  vfsd::Boundaries boundaries{vfsd::PolygonDistance(ring(3.4), 2), vfsd::PolygonDistance(ring(0.6), 2),
                              vfsd::BlendParams{}};  // tube thresholds 0.1, weights 1
  const Eigen::Vector3d knob(0, 0, 4), joint(0, 0, 2);
  const vfsd::RigidMotion motion =
      vfsd::RigidMotion::rotation(Eigen::Vector3d::UnitX(), bend_deg * std::numbers::pi / 180.0, joint);
  vfsd::IntegratorSettings integration;  // DOPRI5
  const double diagonal = (rest.V.colwise().maxCoeff() - rest.V.colwise().minCoeff()).norm();
  integration.atol = 1e-7 * diagonal;  // tolerances are relative to the bbox diagonal in scenario files
  return vfsd::make_problem("two-polygons", std::move(rest), std::move(boundaries), knob, motion, integration);
}

}  // namespace example
