#pragma once
// A long test section for scaling benchmarks and tests (bench_scaling, tests/core BandedOa):
// header-only, needs only the instance library.
#include <cmath>
#include <string>

#include "areabench/instance.hpp"

namespace areabench::bench {

// mb06-b5 (10 km, 1 km stages) extended or cut to `stages` stages: the SVP prior (mean and σ on
// the original 1 km x 5 m grid) and the bathymetry are mirrored about every multiple of 10 km
// (r -> a 20-km-periodic triangle wave), so the fields stay continuous and every 10 km has the
// statistics of the bundled section. Everything else (levels, pitch, OA grid, Lr, Lz) unchanged.
inline Instance long_section(int stages, const std::string& instances_dir) {
  const Instance base = load_instance(instances_dir + "/mb06-b5.json");
  Instance inst = base;
  const double P = base.section.max_range_m, R = stages * base.graph.stage_spacing_m;
  auto fold = [P](double r) {
    const double t = std::fmod(r, 2 * P);
    return t <= P ? t : 2 * P - t;
  };
  const Axis& z = base.svp.mean_m_s.z;
  const double step = base.svp.mean_m_s.r.x[1] - base.svp.mean_m_s.r.x[0];
  Axis r;
  for (int i = 0; i * step <= R + 1e-9; ++i) r.x.push_back(i * step);
  for (Field2D* f : {&inst.svp.mean_m_s, &inst.svp.sigma_m_s}) {
    const Field2D& b = f == &inst.svp.mean_m_s ? base.svp.mean_m_s : base.svp.sigma_m_s;
    f->r = r;
    f->v.resize(r.size(), z.size());
    for (int i = 0; i < r.size(); ++i)
      for (int j = 0; j < z.size(); ++j) f->v(i, j) = b.at(fold(r.x[i]), z.x[j]);
  }
  inst.section.bathymetry_m.pts.clear();
  for (double x = 0; x <= R + 1e-9; x += 50.0) inst.section.bathymetry_m.pts.emplace_back(x, base.section.seabed_depth(fold(x)));
  inst.section.max_range_m = R;
  return inst;
}

}  // namespace areabench::bench
