// Voxelization by exact evaluation of the implicit function at voxel centres (optionally at
// k^D sub-voxel centres with a majority vote, ties broken by the centre). OpenMP over slices;
// every voxel is its own slot, so the result does not depend on the thread count.
#include <cmath>

#include "pssm/Generate/CohortWriter.h"

namespace pssm::generate {

namespace {

template <unsigned D>
std::vector<float> evaluate(const Grid& g, const ImplicitShape<D>& shape, int supersample, bool binary) {
  const long nx = g.size[0], ny = g.size[1], nz = D == 3 ? g.size[2] : 1;
  std::vector<float> out(static_cast<size_t>(nx * ny * nz));
  const int k = std::max(1, supersample);
  const int subCount = D == 3 ? k * k * k : k * k;
#pragma omp parallel for schedule(static)
  for (long z = 0; z < nz; ++z)
    for (long y = 0; y < ny; ++y)
      for (long x = 0; x < nx; ++x) {
        const long idx[3] = {x, y, z};
        Point<D> p;
        for (unsigned a = 0; a < D; ++a) p[a] = g.origin[a] + idx[a] * g.spacing[a];
        float v;
        if (!binary) {
          v = static_cast<float>(shape.value(p));
        } else if (k == 1) {
          v = shape.value(p) <= 0 ? 1.0f : 0.0f;
        } else {
          int inside = 0;
          for (int s = 0; s < subCount; ++s) {
            Point<D> q = p;
            int rest = s;
            for (unsigned a = 0; a < D; ++a) {
              const int j = rest % k;
              rest /= k;
              q[a] += ((j + 0.5) / k - 0.5) * g.spacing[a];
            }
            inside += shape.value(q) <= 0 ? 1 : 0;
          }
          // majority vote; a tie (even k) is broken by the voxel centre
          v = 2 * inside > subCount || (2 * inside == subCount && shape.value(p) <= 0) ? 1.0f : 0.0f;
        }
        out[static_cast<size_t>((z * ny + y) * nx + x)] = v;
      }
  return out;
}

std::vector<float> evaluateShape(const Cohort& c, std::size_t k, int supersample, bool binary) {
  const ShapeRecord& r = c.shapes.at(k);
  if (c.dimension == 2) return evaluate<2>(c.grid, *r.shape2, supersample, binary);
  return evaluate<3>(c.grid, *r.shape3, supersample, binary);
}

}  // namespace

std::vector<float> voxelize(const Cohort& cohort, std::size_t shape, int supersample) {
  return evaluateShape(cohort, shape, supersample, true);
}

std::vector<float> sampleImplicit(const Cohort& cohort, std::size_t shape) {
  return evaluateShape(cohort, shape, 1, false);
}

}  // namespace pssm::generate
