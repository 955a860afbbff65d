#include "RunSetup.h"

#include "GeodesicSetup.h"

#include "RunOutputs.h"
#include "SurfaceFeatureSetup.h"

#include "pssm/Common/Exceptions.h"
#include "pssm/Common/FileNames.h"
#include "pssm/IO/ParticleFile.h"
#include "pssm/Optimize/DomainRegistry.h"

namespace pssm::detail {

template <unsigned D>
std::unique_ptr<ParticleSystem<D>> buildParticleSystem(const OptimizeSettings& s) {
  const int dps = s.domainsPerShape, N = s.numberOfShapes();
  auto system = std::make_unique<ParticleSystem<D>>(N, dps);
  for (int dom = 0; dom < s.totalDomains(); ++dom) {
    const std::string& input = s.inputs[std::size_t(dom)];
    std::shared_ptr<SurfaceDomain<D>> domain = makeDomain<D>(s.domainType, DomainSource{input, dom, &s});
    ConstraintSet<D> cs;
    const auto& planes = s.planes[std::size_t(dom)];
    const auto& spheres = s.spheres[std::size_t(dom)];
    if constexpr (D == 3) {
      for (const auto& p : planes) cs.planes.push_back(PlaneConstraint<3>::fromPointNormal(p.point, p.normal));
      for (const auto& sp : spheres) cs.spheres.push_back(SphereConstraint<3>::fromSignedRadius(sp.center, sp.radius));
    } else if (!planes.empty() || !spheres.empty()) {
      throw InvalidArgument(input + ": cutting planes and spheres need 3D distance transforms");
    }
    domain->setConstraints(cs);
    if (s.geodesics.enabled) {
      if constexpr (D == 3) {
        domain = withGeodesics(domain, input, s, s.schedule.numberOfParticles[std::size_t(dom % dps)]);
      } else {
        throw InvalidArgument(s.parameterFile + ": <geodesics_enabled> needs 3D domains (" + input + " is 2D)");
      }
    }
    system->setDomain(dom, domain);
  }
  auto perShape = [&](const std::string& file, const char* what) {
    std::vector<Matrix4> T = readTransformFile(file);
    if (int(T.size()) != N && int(T.size()) != s.totalDomains())
      throw InvalidArgument(file + ": " + std::to_string(T.size()) + " transforms; " + what + " needs one per shape (" +
                            std::to_string(N) + ") or per domain (" + std::to_string(s.totalDomains()) + ")");
    std::vector<TransformD<D>> out;
    for (int sh = 0; sh < N; ++sh) out.push_back(fromMatrix4<D>(T[std::size_t(int(T.size()) == N ? sh : sh * dps)]));
    return out;
  };
  if (!s.prefixTransformFile.empty()) {
    auto T = perShape(s.prefixTransformFile, "<prefix_transform_file>");
    for (int sh = 0; sh < N; ++sh) system->setPrefixTransform(sh, T[std::size_t(sh)]);
  }
  if (!s.transformFile.empty()) {
    auto T = perShape(s.transformFile, "<transform_file>");
    for (int sh = 0; sh < N; ++sh) system->setProcrustesTransform(sh, T[std::size_t(sh)]);
  }
  if (!s.pointFiles.empty()) {
    std::vector<PositionsD<D>> pos;
    for (const auto& f : s.pointFiles) pos.push_back(readParticles(f, int(D)));
    for (int dom = 0; dom < s.totalDomains(); ++dom)
      if (pos[std::size_t(dom)].rows() > s.schedule.numberOfParticles[std::size_t(dom % dps)])
        throw InvalidArgument(s.pointFiles[std::size_t(dom)] + ": " + std::to_string(pos[std::size_t(dom)].rows()) +
                              " particles, more than <number_of_particles> " +
                              std::to_string(s.schedule.numberOfParticles[std::size_t(dom % dps)]));
    for (int d : s.fixedDomains) system->setDomainFixed(d, true);
    system->setAllLocalPositions(pos);
  }
  return system;
}

ScheduleOptions scheduleOptionsOf(const OptimizeSettings& s) {
  ScheduleOptions so = s.schedule;
  so.initialAlignment = so.initialAlignment && s.transformFile.empty();  // given transforms are the alignment
  return so;
}

template <unsigned D>
typename FeatureShapeMatrix<D>::FeatureList attributeFeatures(const OptimizeSettings& s) {
  typename FeatureShapeMatrix<D>::FeatureList out;
  if (!s.meshBasedAttributes) return out;
  const int dps = s.domainsPerShape;
  auto on = [](const std::vector<bool>& v, int d) { return std::size_t(d) < v.size() && v[std::size_t(d)]; };
  std::vector<Vector> xyz(std::size_t(dps), Vector::Zero(int(D))), nrm = xyz;
  bool anyXyz = false, anyNormal = false;
  std::size_t at = 0, need = 0;
  auto scalars = [&](int d) {
    return std::size_t(d) < s.attributesPerDomain.size() ? std::size_t(std::max(0, s.attributesPerDomain[std::size_t(d)])) : 0;
  };
  for (int d = 0; d < dps; ++d)
    need += D * (std::size_t(on(s.useXyz, d)) + std::size_t(on(s.useNormals, d))) + scalars(d);
  if (s.attributeScales.size() != need)
    throw InvalidArgument(s.parameterFile + ": <attribute_scales> has " + std::to_string(s.attributeScales.size()) +
                          " numbers; the attributes of this " + std::to_string(D) + "D run need " +
                          std::to_string(need) + " (" + std::to_string(D) +
                          " per use_xyz and per use_normals, one per attributes_per_domain)");
  for (int d = 0; d < dps; ++d) {
    if (on(s.useXyz, d)) {
      anyXyz = true;
      for (unsigned k = 0; k < D; ++k) xyz[std::size_t(d)][k] = s.attributeScales[at++];
    }
    if (on(s.useNormals, d)) {
      anyNormal = true;
      for (unsigned k = 0; k < D; ++k) nrm[std::size_t(d)][k] = s.attributeScales[at++];
    }
    at += scalars(d);  // the per-vertex attributes' scales (surfaceFeatures)
  }
  if (anyXyz) out.push_back(std::make_shared<DomainScaledFeature<D>>(std::make_shared<PositionFeature<D>>(1.0), xyz));
  if (anyNormal) out.push_back(std::make_shared<DomainScaledFeature<D>>(std::make_shared<NormalFeature<D>>(1.0), nrm));
  std::size_t anyScalar = 0;
  for (int d = 0; d < dps; ++d) anyScalar += scalars(d);
  if (out.empty() && anyScalar == 0)
    throw InvalidArgument(s.parameterFile + ": <mesh_based_attributes> 1 but no attribute is on");
  return out;
}

template <unsigned D>
typename FeatureShapeMatrix<D>::FeatureList correspondenceFeatures(const OptimizeSettings& s,
                                                                   const ParticleSystem<D>& system,
                                                                   std::vector<SurfaceFeatureDomainInfo>* info) {
  auto out = attributeFeatures<D>(s);
  const double unit = shapeSpaceUnitOf(system);
  const bool landmarks = s.surfaceFeatures.landmarks;
  if (landmarks && !s.meshBasedAttributes) {
    // positions as the schedule's default (world / unit), per domain type unless use_xyz is 0
    std::vector<Vector> xyz;
    bool any = false;
    for (int d = 0; d < s.domainsPerShape; ++d) {
      const bool on = s.useXyz.empty() || (std::size_t(d) < s.useXyz.size() && s.useXyz[std::size_t(d)]);
      xyz.push_back(Vector::Constant(int(D), on ? 1.0 : 0.0));
      any = any || on;
    }
    if (any)
      out.push_back(std::make_shared<DomainScaledFeature<D>>(std::make_shared<PositionFeature<D>>(1.0 / unit), xyz));
  }
  for (auto& f : surfaceFeatures<D>(s, system, unit, info)) out.push_back(f);
  return out;
}

std::vector<std::string> domainNames(const OptimizeSettings& s) {
  std::vector<std::string> names;
  for (const auto& in : s.inputs) names.push_back(subjectStem(in));
  return names;
}

template <unsigned D>
void markFixedLandmarks(ParticleSystem<D>& system, const OptimizeSettings& s) {
  for (const auto& [dom, i] : s.fixedLandmarks) {
    if (i < 0 || i >= system.numParticles(system.typeOf(dom)))
      throw InvalidArgument("<fixed_landmarks>: domain " + std::to_string(dom) + " has no particle " + std::to_string(i));
    system.setParticleFixed(dom, i, true);
  }
}

template <unsigned D>
TimeModelOutputInfo timeModelOutputInfo(const ParticleSystem<D>& system, const OptimizeSettings& s,
                                        const std::string& outputDir, const std::string& pointsPrefix, double unit) {
  TimeModelOutputInfo info;
  info.outputDir = outputDir;
  info.pointsPrefix = pointsPrefix;
  for (int sh = 0; sh < system.numShapes(); ++sh)
    info.shapeNames.push_back(subjectStem(s.inputs[std::size_t(system.domainIndex(sh, 0))]));
  for (int d = 0; d < system.domainsPerShape(); ++d) info.particlesPerDomain.push_back(system.numParticles(d));
  info.dimension = int(D);
  info.unit = unit;
  return info;
}

int runDimension(const OptimizeSettings& s) {
  if (s.inputs.empty()) throw InvalidArgument("no <inputs>");
  const int dim = domainDimension(s.domainType, s.inputs.front());
  if (dim != 2 && dim != 3)
    throw InvalidArgument(s.inputs.front() + ": " + std::to_string(dim) + "D input; domains must be 2D or 3D");
  return dim;
}

template std::unique_ptr<ParticleSystem<2>> buildParticleSystem<2>(const OptimizeSettings&);
template std::unique_ptr<ParticleSystem<3>> buildParticleSystem<3>(const OptimizeSettings&);
template FeatureShapeMatrix<2>::FeatureList attributeFeatures<2>(const OptimizeSettings&);
template FeatureShapeMatrix<3>::FeatureList attributeFeatures<3>(const OptimizeSettings&);
template FeatureShapeMatrix<2>::FeatureList correspondenceFeatures<2>(const OptimizeSettings&, const ParticleSystem<2>&,
                                                                       std::vector<SurfaceFeatureDomainInfo>*);
template FeatureShapeMatrix<3>::FeatureList correspondenceFeatures<3>(const OptimizeSettings&, const ParticleSystem<3>&,
                                                                       std::vector<SurfaceFeatureDomainInfo>*);
template TimeModelOutputInfo timeModelOutputInfo<2>(const ParticleSystem<2>&, const OptimizeSettings&,
                                                    const std::string&, const std::string&, double);
template TimeModelOutputInfo timeModelOutputInfo<3>(const ParticleSystem<3>&, const OptimizeSettings&,
                                                    const std::string&, const std::string&, double);
template void markFixedLandmarks<2>(ParticleSystem<2>&, const OptimizeSettings&);
template void markFixedLandmarks<3>(ParticleSystem<3>&, const OptimizeSettings&);

}  // namespace pssm::detail
