#pragma once
// Surface reconstruction from particles: a template surface is warped through the particle
// correspondences with a regularised thin-plate spline (ReconstructionWarp.h) onto the mean shape,
// the mode samples mean +- k sqrt(lambda) u and the group means, and the mean mesh carries the
// per-vertex arrays people look at in ParaView (docs/algorithms/reconstruction.md).
#include <memory>
#include <string>
#include <vector>

#include "pssm/Analyze/AnalysisResults.h"
#include "pssm/Common/TriangleMesh.h"

namespace pssm {

struct ReconstructionOptions {
  /// Thin-plate-spline regularisation, relative to the median nearest-neighbour spacing h of the
  /// template's particles: lambda = regularization * h. 0 interpolates the particles exactly.
  double regularization = 0.01;
  /// Subject whose mesh is the template (0-based); -1 picks the subject with meshes closest to
  /// the mean shape (Euclidean distance of shape vectors).
  int templateSubject = -1;
  /// Number of leading modes reconstructed at each AnalysisResults::modeSigmas value.
  int maxModes = 3;
  /// Subjects whose own trend (mixed effects) is reconstructed, in order of first appearance.
  int maxTrendSubjects = 6;
  /// Icosphere subdivisions of the template built from the particles when no mesh is given
  /// (level 4: 2562 vertices).
  int sphereSubdivisions = 4;
  /// Mesh file extension for written surfaces (".vtk" or ".vtp" keep the point-data arrays).
  std::string meshExtension = ".vtk";
};

struct ModeSurface {
  int mode = 0;        ///< 0-based
  double sigma = 0.0;  ///< multiple of sqrt(lambda)
  TriangleMesh mesh;   ///< arrays: displacement (from the mean mesh), displacement_magnitude, normal_displacement
};

struct GroupSurface {
  std::string group;
  TriangleMesh mesh;
};

/// A shape on the fitted time trend (AnalysisResults::timeTrend, TimeTrend.h's trendShape).
struct TrendSurface {
  std::string label;  ///< e.g. "t = 2.5 (min)" or "subject ann, t = 1"
  int subject = -1;   ///< -1: the regression line / population trend; else index into timeTrend.subjects
  double t = 0.0;
  TriangleMesh mesh;  ///< arrays: displacement (from the mean mesh), normal_displacement
};

struct ReconstructedSurfaces {
  bool available = false;     ///< false: no surfaces (see note)
  std::string note;           ///< how the template was obtained, or why there are no surfaces
  int templateSubject = -1;   ///< subject whose mesh was the template, -1 otherwise
  double lambda = 0.0;        ///< absolute regularisation used
  TriangleMesh mean;          ///< mean shape, with the point-data arrays listed in the docs
  std::vector<ModeSurface> modes;
  std::vector<GroupSurface> groups;
  /// With a time trend: the line (population trend) at the smallest, mean and largest t, then for
  /// the mixed-effects fit each of the first ReconstructionOptions::maxTrendSubjects subjects'
  /// trend at its own smallest and largest t.
  std::vector<TrendSurface> trend;
  std::vector<std::string> files;  ///< written files, relative to the output directory
};

/// The template surface(s) and their thin-plate-spline warps, set up once; every shape of the
/// cohort (any shape vector of length dims * particles) can then be reconstructed cheaply.
/// Template, in order of preference: results.templateMesh (taken to lie in the space of the mean
/// shape), the mesh of the chosen subject (results.meshFiles, one per subject and domain), or an
/// icosphere mapped onto the mean particles (3D only; refused when the warped sphere folds, i.e.
/// the shape is not star-shaped about its centroid). Multi-domain shapes get one warp per domain
/// (from that domain's particles) and one merged mesh. 2D results give no surfaces.
class SurfaceReconstructor {
public:
  /// Throws IOError/InvalidArgument for unreadable or mismatched meshes or options.
  SurfaceReconstructor(const AnalysisResults& results, const ReconstructionOptions& options);
  ~SurfaceReconstructor();
  SurfaceReconstructor(const SurfaceReconstructor&) = delete;
  SurfaceReconstructor& operator=(const SurfaceReconstructor&) = delete;

  bool available() const;
  const std::string& note() const;  ///< template used, or why there are no surfaces
  int templateSubject() const;      ///< -1 unless a subject's mesh is the template
  double lambda() const;            ///< largest absolute regularisation over the domains

  /// The template warped onto a shape (shape vector, length dims * particles).
  TriangleMesh shape(const Vector& shapeVector) const;
  /// Thin-plate interpolant of a per-particle vector field (particles x 3) at the template's
  /// vertices; linear, so shape(a + b) = shape(a) + field(b) vertex by vertex.
  PointMatrix field(const PointMatrix& perParticle) const;

private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

/// Unit icosphere (radius 1, centred at 0) subdivided `level` times; counter-clockwise outward faces.
TriangleMesh icosphereMesh(int level);

/// Picks the template subject: the one closest to the mean among those with meshes.
int closestSubjectToMean(const AnalysisResults& results);

/// Mean, mode-sample and group-mean surfaces with the mean mesh's point-data arrays (see
/// SurfaceReconstructor for the template). Throws like SurfaceReconstructor.
ReconstructedSurfaces reconstructSurfaces(const AnalysisResults& results, const ReconstructionOptions& options);

/// Writes mean, mode and group surfaces into `outputDir`/meshes/ (names in the docs) and records
/// them in surfaces.files.
void writeReconstructedSurfaces(ReconstructedSurfaces& surfaces, const std::string& outputDir,
                                const ReconstructionOptions& options);

}  // namespace pssm
