#include "deform/problem.h"

#include "core/errors.h"

namespace vfsd {

std::shared_ptr<Problem> make_problem(std::string name, Mesh rest, Boundaries boundaries,
                                      const Eigen::Vector3d& knob, RigidMotion motion,
                                      IntegratorSettings integration, bool quadratic_twist) {
  integration.validate();
  auto p = std::make_shared<Problem>();
  p->name = std::move(name);
  p->rest = std::move(rest);
  p->adjacency = vertex_adjacency(p->rest.F, p->rest.num_vertices());
  p->bbox_diagonal = bounding_box_diagonal(p->rest.V);
  p->boundaries = std::move(boundaries);
  p->motion = motion;
  p->quadratic_twist = quadratic_twist;
  p->integration = integration;
  BoundaryTubes tubes{&p->boundaries.inner, &p->boundaries.outer, p->boundaries.params.t_inner,
                      p->boundaries.params.t_outer};
  p->regions = classify_regions(p->rest, p->adjacency, tubes, knob);
  return p;
}

}  // namespace vfsd
