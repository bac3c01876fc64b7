#include "render/scene.h"

#include <cmath>

#include "core/errors.h"

namespace vfsd::render {

std::pair<Eigen::Vector3d, double> bounding_sphere(const Positions& P) {
  if (P.rows() == 0) return {Eigen::Vector3d::Zero(), 1.0};
  // Ritter: farthest from p0 -> a, farthest from a -> b, grow.
  auto farthest = [&](const Eigen::Vector3d& from) {
    Eigen::Index best = 0;
    (P.rowwise() - from.transpose()).rowwise().squaredNorm().maxCoeff(&best);
    return Eigen::Vector3d(P.row(best).transpose());
  };
  const Eigen::Vector3d a = farthest(P.row(0).transpose());
  const Eigen::Vector3d b = farthest(a);
  Eigen::Vector3d c = 0.5 * (a + b);
  double r = 0.5 * (b - a).norm();
  for (Eigen::Index i = 0; i < P.rows(); ++i) {
    const Eigen::Vector3d p = P.row(i).transpose();
    const double d = (p - c).norm();
    if (d > r) {
      const double nr = 0.5 * (r + d);
      c += (d - nr) / d * (p - c);
      r = nr;
    }
  }
  return {c, std::max(r, 1e-9)};
}

Camera fit_camera(const Eigen::Vector3d& centre, double radius, const CameraFit& fit, double aspect) {
  VFSD_CHECK(fit.view.norm() > 0 && std::isfinite(fit.view.norm()), "camera: the view direction must be non-zero");
  VFSD_CHECK(fit.zoom > 0 && std::isfinite(fit.zoom), "camera: zoom must be positive, got ", fit.zoom);
  const Eigen::Vector3d dir = fit.view.normalized();
  VFSD_CHECK(fit.up.cross(dir).norm() > 1e-9 * fit.up.norm() && fit.up.norm() > 0,
             "camera: the up vector must not be parallel to the view direction");
  const double half_y = fit.fov_y_deg * M_PI / 360.0;
  const double half_x = std::atan(std::tan(half_y) * aspect);
  const double half = std::min(half_x, half_y);
  const double dist = radius / std::sin(half) / fit.zoom;
  Camera cam;
  cam.target = centre;
  cam.eye = centre - dir * dist;
  cam.up = fit.up.normalized();
  cam.fov_y_deg = fit.fov_y_deg;
  return cam;
}

namespace {
void push(TriangleSoup& s, const Eigen::Vector3d& p, const Eigen::Vector3d& n, Rgb c) {
  s.position.insert(s.position.end(), {float(p.x()), float(p.y()), float(p.z())});
  s.normal.insert(s.normal.end(), {float(n.x()), float(n.y()), float(n.z())});
  s.color.insert(s.color.end(), {c.r, c.g, c.b});
}

void add_sphere(TriangleSoup& s, const Eigen::Vector3d& c, double r, Rgb color, int slices = 20, int stacks = 12) {
  auto at = [&](int i, int j) {
    const double th = M_PI * j / stacks, ph = 2 * M_PI * i / slices;
    return Eigen::Vector3d(std::sin(th) * std::cos(ph), std::sin(th) * std::sin(ph), std::cos(th));
  };
  for (int j = 0; j < stacks; ++j)
    for (int i = 0; i < slices; ++i) {
      const Eigen::Vector3d a = at(i, j), b = at(i + 1, j), d = at(i, j + 1), e = at(i + 1, j + 1);
      if (j > 0) {
        push(s, c + r * a, a, color), push(s, c + r * d, d, color), push(s, c + r * b, b, color);
      }
      if (j + 1 < stacks) {
        push(s, c + r * b, b, color), push(s, c + r * d, d, color), push(s, c + r * e, e, color);
      }
    }
}

void add_cylinder(TriangleSoup& s, const Eigen::Vector3d& a, const Eigen::Vector3d& b, double r, Rgb color,
                  int sides = 16) {
  const Eigen::Vector3d axis = b - a;
  if (axis.norm() < 1e-15) return;
  const Eigen::Vector3d w = axis.normalized();
  Eigen::Vector3d u = std::fabs(w.x()) < 0.9 ? Eigen::Vector3d::UnitX().cross(w) : Eigen::Vector3d::UnitY().cross(w);
  u.normalize();
  const Eigen::Vector3d v = w.cross(u);
  for (int i = 0; i < sides; ++i) {
    const double p0 = 2 * M_PI * i / sides, p1 = 2 * M_PI * (i + 1) / sides;
    const Eigen::Vector3d n0 = std::cos(p0) * u + std::sin(p0) * v, n1 = std::cos(p1) * u + std::sin(p1) * v;
    push(s, a + r * n0, n0, color), push(s, a + r * n1, n1, color), push(s, b + r * n1, n1, color);
    push(s, a + r * n0, n0, color), push(s, b + r * n1, n1, color), push(s, b + r * n0, n0, color);
  }
}
}  // namespace

void tessellate_scene(const Scene& scene, TriangleSoup& depth_tested, TriangleSoup& always_visible) {
  if (scene.V.rows() > 0 && scene.F.rows() > 0) {
    const Positions N = vertex_normals(scene.V, scene.F);
    const bool colored = scene.vertex_colors.size() == static_cast<std::size_t>(scene.V.rows());
    depth_tested.position.reserve(depth_tested.position.size() + scene.F.rows() * 9);
    for (Eigen::Index f = 0; f < scene.F.rows(); ++f)
      for (int k = 0; k < 3; ++k) {
        const int v = scene.F(f, k);
        push(depth_tested, scene.V.row(v).transpose(), N.row(v).transpose(),
             colored ? scene.vertex_colors[v] : kSurfaceColor);
      }
  }
  for (const Tube& t : scene.tubes) {
    const std::size_t n = t.points.size();
    for (std::size_t i = 0; i < n; ++i) {
      add_sphere(depth_tested, t.points[i], t.radius, t.color, 12, 8);
      if (i + 1 < n || (t.closed && n > 2)) add_cylinder(depth_tested, t.points[i], t.points[(i + 1) % n], t.radius, t.color);
    }
  }
  for (const Stick& k : scene.sticks) {
    add_cylinder(depth_tested, k.a, k.b, k.radius, k.color);
    add_sphere(depth_tested, k.b, 1.8 * k.radius, k.color);
  }
  for (const Sphere& s : scene.spheres) add_sphere(s.always_visible ? always_visible : depth_tested, s.centre, s.radius, s.color);
}

}  // namespace vfsd::render
