#include "pssm/Optimize/DomainRegistry.h"

#include "pssm/Common/Exceptions.h"
#include "pssm/IO/ImageIO.h"
#include "pssm/Optimize/OptimizeParameters.h"
#include "pssm/Particles/ImplicitSurfaceDomain.h"

namespace pssm {

namespace {

// ---- "image": a distance transform, zero level set = surface ------------------------------
int imageDimension(const std::string& path) { return readImageInfo(path).dimension; }

template <unsigned D>
std::shared_ptr<SurfaceDomain<D>> makeImage(const DomainSource& source) {
  return std::make_shared<ImplicitSurfaceDomain<D>>(source.path, source.settings->implicitDomain);
}

}  // namespace

const std::vector<DomainType>& domainTypes() {
  // The registration list: one line per domain type.
  static const std::vector<DomainType> types{
      {"image", "distance transforms (any image format); the surface is the zero level set", &imageDimension,
       &makeImage<2>, &makeImage<3>},
  };
  return types;
}

const DomainType* findDomainType(const std::string& name) {
  for (const auto& t : domainTypes())
    if (t.name == name) return &t;
  return nullptr;
}

std::string domainTypeNames() {
  std::string s;
  for (const auto& t : domainTypes()) s += (s.empty() ? "" : ", ") + t.name;
  return s;
}

template <unsigned D>
std::shared_ptr<SurfaceDomain<D>> makeDomain(const std::string& type, const DomainSource& source) {
  const DomainType* t = findDomainType(type);
  if (!t) throw InvalidArgument("<domain_type> '" + type + "' is not a domain type (known: " + domainTypeNames() + ")");
  if constexpr (D == 2) return t->make2(source);
  else return t->make3(source);
}

template std::shared_ptr<SurfaceDomain<2>> makeDomain<2>(const std::string&, const DomainSource&);
template std::shared_ptr<SurfaceDomain<3>> makeDomain<3>(const std::string&, const DomainSource&);

}  // namespace pssm
