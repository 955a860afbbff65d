#pragma once
// Domain types by name (<domain_type>): how the file layer turns one input file into a particle
// domain (pssm/Particles/SurfaceDomain.h). "image" (distance transforms -> ImplicitSurfaceDomain)
// and "mesh" (triangle meshes -> MeshSurfaceDomain) are built in. A new kind (mesh, contour, ...) is a SurfaceDomain subclass in its own files, a
// maker function, and one line in DomainRegistry.cxx's list; the optimizer and the schedule do
// not change. Library users who build domains in memory do not need the registry at all.
#include <memory>
#include <string>
#include <vector>

#include "pssm/Particles/SurfaceDomain.h"

namespace pssm {

struct OptimizeSettings;

/// One input of the run.
struct DomainSource {
  std::string path;                  ///< the input file
  int index = 0;                     ///< domain index (shape * domains_per_shape + k)
  const OptimizeSettings* settings;  ///< the run's settings (domain options live there)
};

struct DomainType {
  std::string name;
  std::string description;  ///< one line for docs and messages
  /// Spatial dimension of the domain the file describes (2 or 3); throws IOError/InvalidArgument
  /// naming the file when it cannot tell.
  int (*dimensionOf)(const std::string& path);
  std::shared_ptr<SurfaceDomain<2>> (*make2)(const DomainSource& source);
  std::shared_ptr<SurfaceDomain<3>> (*make3)(const DomainSource& source);
  /// File extensions (lower case, with the dot) that only this type reads. An input with one of
  /// them is of this type whatever <domain_type> says, so one run can mix types (domain 0 an
  /// image, domain 1 a mesh); other extensions (.vtk: images and meshes) take <domain_type>.
  std::vector<std::string> extensions = {};
};

/// Every registered type, in registration order.
const std::vector<DomainType>& domainTypes();
/// The type named `name`, or null.
const DomainType* findDomainType(const std::string& name);
/// "image, ..." (for messages and docs).
std::string domainTypeNames();

/// The type of input `path` when <domain_type> is `declared`: the one type whose `extensions`
/// claim the file's extension, else `declared`.
std::string domainTypeOf(const std::string& declared, const std::string& path);
/// Spatial dimension of input `path` (its type's dimensionOf; InvalidArgument for an unknown type).
int domainDimension(const std::string& declared, const std::string& path);

/// Build domain `source` in dimension D, of type domainTypeOf(type, source.path)
/// (InvalidArgument for an unknown type).
template <unsigned D>
std::shared_ptr<SurfaceDomain<D>> makeDomain(const std::string& type, const DomainSource& source);

}  // namespace pssm
