#pragma once
// Test inputs for the optimizer: analytic distance transforms written as NRRD, the reference
// sphere DTs made from its binary segmentations, and measurements on particle files.
#include <functional>
#include <string>
#include <vector>

#include "pssm/Common/Types.h"
#include "pssm/Optimize/OptimizeRun.h"
#include "pssm/Particles/Geometry.h"

namespace pssm::test {

/// Write f (a signed distance: < 0 inside) sampled on a grid of `size` voxels, isotropic
/// `spacing`, centred at the origin, as a float image.
template <unsigned D>
void writeAnalyticDT(const std::string& path, int size, double spacing, const std::function<double(const PointD<D>&)>& f);

/// Signed distance of an axis-aligned ellipsoid (radii r), exact on the surface and scaled so
/// that |grad| = 1 there: (|x/r| - 1) / |grad of |x/r|| (a first-order distance).
double ellipsoidDistance(const Vector3& x, const Vector3& r);

/// The reference test's DT: binary segmentation -> signed Maurer distance (physical units,
/// inside negative) -> Gaussian blur (variance in voxels^2).
void distanceFromSegmentation(const std::string& segmentation, const std::string& out, double variance = 1.0);

/// Trilinear interpolation of a 3D image at physical points (independent of the domain's spline).
std::vector<double> sampleImageLinear(const std::string& image, const PointMatrix& points);

/// Eigenvalues (descending) of the covariance (1/(N-1)) of shape vectors (one file per shape).
Vector pcaEigenvalues(const std::vector<std::string>& particleFiles, int dim = 3);

/// Each point's distance to its nearest other point (brute force; rows of `points`).
std::vector<double> nearestNeighbourDistances(const PointMatrix& points);

/// Parse the parameter file at `path` with the optimize table and run it (no progress output).
RunSummary runParameterFile(const std::string& path, RunOptions options = {});
/// A parameter file: <inputs> (the file names of `inputs`, relative to the file's folder),
/// <output_dir> out, then `extra`.
std::string inputsXml(const std::vector<std::string>& inputs, const std::string& extra);
/// A short schedule: 100 particles, 6 iterations per split, 12 optimization iterations,
/// regularization 10 -> 0.1, Procrustes every 2, checkpoints every 5.
extern const std::string kSmallSchedule;
/// Write `xml` as dir/params.xml and run it (relative paths resolve against dir).
RunSummary runXml(const std::string& dir, const std::string& xml, RunOptions options = {});
/// The resume tests' first half: remove dir/out and run `xml` stopped after `stopAt` iterations
/// in total (the checkpoint then holds the state). Returns whether the run was interrupted.
bool runInterrupted(const std::string& dir, const std::string& xml, long stopAt);
/// The second half: the same run with --resume.
RunSummary resumeRun(const std::string& dir, const std::string& xml);

/// The determinism check of a run: `outputs()` (file contents) after running `xml` with 1 thread,
/// with 2 threads, and interrupted after each of `stops` iterations then resumed (thread count
/// reset to the default afterwards). Every entry must equal the first.
std::vector<std::vector<std::string>> outputsAcrossThreadsAndResumes(
    const std::string& dir, const std::string& xml, const std::function<std::vector<std::string>()>& outputs,
    const std::vector<long>& stops);

std::string readFileBytes(const std::string& path);
/// A fresh empty directory under the system temp folder.
std::string freshDirectory(const std::string& name);

}  // namespace pssm::test
