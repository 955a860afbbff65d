#include "pssm/Particles/SurfaceDomain.h"

#include <sstream>

#include "pssm/Common/Exceptions.h"

namespace pssm {

template <unsigned D>
PointD<D> SurfaceDomain<D>::project(const Point& x) const {
  Point out;
  if (!tryProject(x, out)) {
    std::ostringstream os;
    os << "projection onto the surface failed from (" << x.transpose() << ")";
    throw NumericalError(os.str());
  }
  return out;
}

template <unsigned D>
StepResult<D> SurfaceDomain<D>::move(const Point& x, const Point& step) const {
  StepResult<D> r;
  r.position = x;
  r.status = StepStatus::Rejected;
  r.fraction = 0;
  if (!step.allFinite()) return r;
  const bool wasValid = isValid(x);
  const double before = wasValid ? 0.0 : constraints_.minSignedDistance(x);
  double t = constraints_.limitStep(x, step);
  if (t > 0) t *= clampStep(x, t * step);
  // The projection can still carry a point across a boundary near it: halve a few times.
  for (int attempt = 0; attempt < 4 && t > 0; ++attempt, t *= 0.5) {
    Point y;
    if (!tryProject(x + t * step, y)) continue;
    // From an invalid start (e.g. loaded points) any move that improves the constraints counts.
    const bool ok = isValid(y) ||
                    (!wasValid && isInside(y) && constraints_.minSignedDistance(y) > before);
    if (!ok) continue;
    r.position = y;
    r.fraction = t;
    r.status = t < 1.0 ? StepStatus::Shortened : StepStatus::Accepted;
    return r;
  }
  return r;
}

template class SurfaceDomain<2>;
template class SurfaceDomain<3>;

}  // namespace pssm
