#pragma once
// Voxelizing and writing a drawn cohort: one binary segmentation per shape (float 0/1), optional
// marching-cubes meshes, ground-truth points, and the cohort table cohort.csv (written last: its
// presence marks a complete cohort). Every file is written atomically.
#include <string>
#include <vector>

#include "pssm/Common/TriangleMesh.h"
#include "pssm/Generate/Cohort.h"

namespace pssm::generate {

struct WriteOptions {
  std::string outputDir;
  std::string imageExtension = ".nrrd";  ///< .nrrd, .nhdr, .nii, .nii.gz, .mha, .mhd
  bool writeParticles = true;
  bool writeMeshes = false;
  std::string meshExtension = ".vtk";
  bool meshFromSegmentation = false;  ///< false: contour the analytic implicit function
  int supersample = 1;
  bool force = false;            ///< overwrite existing outputs
  std::string parametersXml;     ///< written to generate-params.xml when not empty
};

/// Binary occupancy on the cohort grid (x fastest). supersample = 1: 1 where the implicit
/// function is <= 0 at the voxel centre; k > 1: 1 where more than half of the k^D sub-voxel
/// centres are inside (a tie, possible for even k, is decided by the voxel centre).
std::vector<float> voxelize(const Cohort& cohort, std::size_t shape, int supersample = 1);
/// The implicit function sampled at the voxel centres (negative inside).
std::vector<float> sampleImplicit(const Cohort& cohort, std::size_t shape);

/// Marching cubes (VTK flying edges) of a 3D scalar field on the cohort grid at `isoValue`,
/// triangles oriented outward (faces flipped if the enclosed signed volume is negative).
TriangleMesh contourField(const Grid& grid, const std::vector<float>& field, double isoValue);

/// The files writeCohort would write for `cohort`, relative to the output directory.
std::vector<std::string> plannedOutputs(const Cohort& cohort, const WriteOptions& options);

/// Write everything. Throws IOError before writing anything when an output exists and
/// !options.force.
void writeCohort(const Cohort& cohort, const WriteOptions& options);

}  // namespace pssm::generate
