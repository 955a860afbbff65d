#include "pssm/Optimize/DomainRegistry.h"

#include <algorithm>
#include <cctype>
#include <filesystem>

#include "pssm/Common/Exceptions.h"
#include "pssm/IO/ImageIO.h"
#include "pssm/Optimize/OptimizeParameters.h"
#include "pssm/Particles/ImplicitSurfaceDomain.h"
#include "pssm/Particles/MeshSurfaceDomain.h"

namespace pssm {

namespace {

// ---- "image": a distance transform, zero level set = surface ------------------------------
int imageDimension(const std::string& path) { return readImageInfo(path).dimension; }

template <unsigned D>
std::shared_ptr<SurfaceDomain<D>> makeImage(const DomainSource& source) {
  return std::make_shared<ImplicitSurfaceDomain<D>>(source.path, source.settings->implicitDomain);
}

// ---- "mesh": a triangle mesh (MeshSurfaceDomain); 3D only ---------------------------------
int meshDimension(const std::string& path) {
  if (!std::filesystem::is_regular_file(path)) throw IOError(path + ": mesh file does not exist");
  return 3;
}

template <unsigned D>
std::shared_ptr<SurfaceDomain<D>> makeMesh(const DomainSource& source) {
  if constexpr (D == 3) {
    return std::make_shared<MeshSurfaceDomain>(source.path);
  } else {
    throw InvalidArgument(source.path + ": a mesh domain is a 3D triangle mesh; 2D contours (polylines) are not "
                          "mesh domains: give 2D shapes as distance-transform images");
  }
}

std::string lowerExtension(const std::string& path) {
  std::string name = std::filesystem::path(path).filename().string();
  std::transform(name.begin(), name.end(), name.begin(), [](unsigned char c) { return char(std::tolower(c)); });
  if (name.size() > 7 && name.compare(name.size() - 7, 7, ".nii.gz") == 0) return ".nii.gz";
  const auto dot = name.rfind('.');
  return dot == std::string::npos ? std::string() : name.substr(dot);
}

}  // namespace

const std::vector<DomainType>& domainTypes() {
  // The registration list: one line per domain type.
  static const std::vector<DomainType> types{
      {"image", "distance transforms (any image format); the surface is the zero level set", &imageDimension,
       &makeImage<2>, &makeImage<3>, {".nrrd", ".nhdr", ".nii", ".nii.gz", ".mha", ".mhd"}},
      {"mesh", "triangle meshes (any format MeshIO reads; 3D)", &meshDimension, &makeMesh<2>, &makeMesh<3>,
       {".ply", ".stl", ".obj", ".vtp", ".off"}},
  };
  return types;
}

std::string domainTypeOf(const std::string& declared, const std::string& path) {
  const std::string ext = lowerExtension(path);
  const DomainType* claimed = nullptr;
  for (const auto& t : domainTypes())
    if (std::find(t.extensions.begin(), t.extensions.end(), ext) != t.extensions.end()) {
      if (claimed) return declared;  // two types read it: <domain_type> decides
      claimed = &t;
    }
  return claimed ? claimed->name : declared;
}

int domainDimension(const std::string& declared, const std::string& path) {
  const std::string type = domainTypeOf(declared, path);
  const DomainType* t = findDomainType(type);
  if (!t) throw InvalidArgument("<domain_type> '" + type + "' is not a domain type (known: " + domainTypeNames() + ")");
  return t->dimensionOf(path);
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
std::shared_ptr<SurfaceDomain<D>> makeDomain(const std::string& declared, const DomainSource& source) {
  const std::string type = domainTypeOf(declared, source.path);
  const DomainType* t = findDomainType(type);
  if (!t) throw InvalidArgument("<domain_type> '" + type + "' is not a domain type (known: " + domainTypeNames() + ")");
  if constexpr (D == 2) return t->make2(source);
  else return t->make3(source);
}

template std::shared_ptr<SurfaceDomain<2>> makeDomain<2>(const std::string&, const DomainSource&);
template std::shared_ptr<SurfaceDomain<3>> makeDomain<3>(const std::string&, const DomainSource&);

}  // namespace pssm
