#include "datasets_gen/scaling_series.h"

#include <sstream>

#include "core/atomic_file.h"
#include "datasets_gen/mesh_checks.h"
#include "mesh/builtin.h"
#include "mesh/io.h"

namespace vfsd::datasets {

std::vector<SeriesLevel> write_capsule_series(const std::filesystem::path& dir, int levels) {
  std::filesystem::create_directories(dir);
  CapsuleSettings cs;
  cs.radius = 0.5;
  cs.length = 3.0;
  cs.segments = 52;
  Mesh m = make_capsule(cs);
  std::vector<SeriesLevel> out;
  std::ostringstream md;
  md << "# Scaling series: builtin:capsule?radius=0.5&length=3&segments=52, CGAL Loop subdivision\n\n"
     << "| level | file | vertices | faces |\n|---|---|---|---|\n";
  for (int k = 0; k <= levels; ++k) {
    if (k > 0) m = loop_subdivide(m, 1);
    SeriesLevel l{k, "capsule_L" + std::to_string(k) + ".off", m.num_vertices(), m.num_faces()};
    write_mesh(dir / l.file, m);
    md << "| " << k << " | " << l.file << " | " << l.vertices << " | " << l.faces << " |\n";
    out.push_back(l);
  }
  write_text_atomically(dir / "series.md", md.str());
  return out;
}

}  // namespace vfsd::datasets
