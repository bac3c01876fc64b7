#pragma once
/// \file scene.h
/// What the renderer draws: one shaded mesh with per-vertex colours, overlay primitives (tubes along
/// closed polygons, sticks, spheres), a camera (fitted to the mesh or explicit) and 2-D decorations
/// (title, caption, colour bar). Plain data; engines turn it into pixels.

#include <Eigen/Core>
#include <optional>
#include <string>
#include <vector>

#include "mesh/mesh.h"
#include "render/colormap.h"

namespace vfsd::render {

/// A tube of `radius` along a polyline (closed: the last point joins the first), with sphere joints.
struct Tube {
  std::vector<Eigen::Vector3d> points;
  bool closed = true;
  double radius = 0.01;
  Rgb color = kInnerBoundaryColor;
};

/// A cylinder from `a` to `b` (the knob).
struct Stick {
  Eigen::Vector3d a = Eigen::Vector3d::Zero(), b = Eigen::Vector3d::UnitZ();
  double radius = 0.01;
  Rgb color = kKnobColor;
};

struct Sphere {
  Eigen::Vector3d centre = Eigen::Vector3d::Zero();
  double radius = 0.02;
  Rgb color = kJointColor;
  bool always_visible = false;  ///< drawn over the mesh (no depth test), e.g. a joint inside the shape
};

/// A perspective camera.
struct Camera {
  Eigen::Vector3d eye{0, 0, 5};
  Eigen::Vector3d target{0, 0, 0};
  Eigen::Vector3d up{0, 1, 0};
  double fov_y_deg = 30.0;
};

/// How to fit a camera to a bounding sphere: look along `view` (from the eye towards the object),
/// with `up`, so the sphere fills the view; `zoom` > 1 moves closer.
struct CameraFit {
  Eigen::Vector3d view{-0.4, -0.3, -1.0};
  Eigen::Vector3d up{0, 1, 0};
  double zoom = 1.0;
  double fov_y_deg = 30.0;
};

/// Centre and radius of a bounding sphere of `points` (Ritter's approximation, then grown to contain all).
std::pair<Eigen::Vector3d, double> bounding_sphere(const Positions& points);

/// The camera that shows the sphere (centre, radius) as `fit` says, for aspect = width/height.
/// \throw InvalidInput for a zero view direction or an up vector parallel to it.
Camera fit_camera(const Eigen::Vector3d& centre, double radius, const CameraFit& fit, double aspect);

struct ColorBar {
  ColorMap map = ColorMap::Viridis;
  double lo = 0.0, hi = 1.0;
  std::string label;
};

struct Scene {
  Positions V;                     ///< #V×3 (may be empty: overlays only)
  Faces F;                         ///< #F×3
  std::vector<Rgb> vertex_colors;  ///< #V, or empty for kSurfaceColor
  std::vector<Tube> tubes;
  std::vector<Stick> sticks;
  std::vector<Sphere> spheres;
  Camera camera;
  std::optional<ColorBar> colorbar;
  std::string title;    ///< drawn top-left
  std::string caption;  ///< drawn bottom-centre
  Rgb background{1.f, 1.f, 1.f};
};

struct RenderSettings {
  int width = 800, height = 600;
  int samples = 8;  ///< MSAA samples requested (clamped to what the driver allows; 1 = none)
};

/// Triangulated overlays (positions, normals and colours per vertex, three per triangle): what the
/// GL engine uploads. Exposed for tests.
struct TriangleSoup {
  std::vector<float> position, normal, color;  ///< 3 floats per vertex each
  std::size_t vertices() const { return position.size() / 3; }
};
/// Appends the mesh (smooth normals) and the overlays that are depth tested.
void tessellate_scene(const Scene& scene, TriangleSoup& depth_tested, TriangleSoup& always_visible);

}  // namespace vfsd::render
