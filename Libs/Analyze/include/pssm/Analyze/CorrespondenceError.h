#pragma once
// Correspondence error against ground-truth points (docs/algorithms/correspondence-error.md).
//
// Per shape s: the optimizer's particles P_s (n_p x D, the shape's own frame) and its ground-truth
// points G_s (n_g x D, the same frame; row k of every G_s is the same parameter value). Each
// particle is mapped to the parameter it lands on, expressed as a position on one reference
// configuration (the Procrustes mean of the G_s); the error of particle i is the RMS spread of its
// mapped positions across shapes divided by the mean particle spacing on the reference. Invariant
// to a similarity applied to one shape's particles and ground truth together, and unit-free.
#include <string>
#include <vector>

#include "pssm/Common/Types.h"

namespace pssm {

struct CorrespondenceErrorOptions {
  /// Ground-truth neighbours of a particle used by the local affine interpolation; 0 = 4 in 2D,
  /// 8 in 3D (capped at n_g).
  int neighbours = 0;
  /// A ground-truth point is uncovered when its nearest particle is farther than this many mean
  /// particle spacings of its shape.
  double coverageSpacings = 2.0;
};

struct CorrespondenceErrorResult {
  bool available = false;  ///< false: not computed (no ground truth given)
  int shapes = 0, particles = 0, groundTruthPoints = 0, dims = 0;
  std::vector<std::string> subjectNames;     ///< N
  std::vector<std::string> particleFiles;    ///< N: the particle files compared (as given)
  std::vector<std::string> groundTruthFiles; ///< N
  std::vector<std::string> transformFiles;   ///< N or empty

  PointMatrix reference;  ///< n_g x D: Procrustes mean of the ground-truth sets
  /// n_p x D: mean over shapes of each particle's mapped position on the reference.
  PointMatrix meanPositions;
  /// Mean nearest-neighbour distance of meanPositions (the unit of every error figure).
  double meanSpacing = 0;
  Vector spread;        ///< n_p: RMS over shapes of |m(i,s) - mean_i| (reference units)
  Vector error;         ///< n_p: spread / meanSpacing
  Vector maxDeviation;  ///< n_p: max over shapes of |m(i,s) - mean_i| / meanSpacing
  std::vector<int> worstShape;  ///< n_p: the shape attaining maxDeviation
  double median = 0, p90 = 0, max = 0, mean = 0;  ///< of `error` over particles

  Vector shapeError;        ///< N: RMS over particles of |m(i,s) - mean_i| / meanSpacing
  Vector shapeSpacing;      ///< N: mean nearest-neighbour distance of P_s (the shape's own units)
  Vector uncoveredFraction; ///< N: fraction of G_s farther than coverageSpacings * shapeSpacing from P_s
  Vector largestGap;        ///< N: max over G_s of the distance to the nearest particle / shapeSpacing
  double coverageSpacings = 2.0;
};

/// The computation. particles[s] and groundTruth[s] are in the same frame per shape; every
/// particles[s] has the same n_p >= 2 rows, every groundTruth[s] the same n_g >= 3 rows, one
/// dimension D (2 or 3) throughout; N >= 2. Throws InvalidArgument otherwise (naming the shape).
/// referenceSets: the ground truth the reference configuration is built from (empty = groundTruth);
/// the same sets in another frame per shape, e.g. before a groom step mirrored some shapes (a
/// mirror is not a Procrustes motion, the local interpolation does not mind it).
CorrespondenceErrorResult computeCorrespondenceError(const std::vector<PointMatrix>& particles,
                                                     const std::vector<PointMatrix>& groundTruth,
                                                     const CorrespondenceErrorOptions& options = {},
                                                     const std::vector<PointMatrix>& referenceSets = {});

/// Reads the files and computes. transformFiles: empty, or one 4x4 text transform per shape
/// (pssm-groom's `<name>.transform.txt`, groomed -> original) mapping the particles' frame to the
/// ground truth's; the ground truth is moved by its inverse (the reference configuration is built
/// from the ground truth as read). dims: expected dimension (0 = infer
/// from the first particle file). ParseError/IOError name the file (and line) of a bad input:
/// count mismatches, missing files, a dimension or point-count mismatch.
CorrespondenceErrorResult correspondenceErrorFromFiles(const std::vector<std::string>& particleFiles,
                                                       const std::vector<std::string>& groundTruthFiles,
                                                       const std::vector<std::string>& transformFiles,
                                                       int dims = 0, const CorrespondenceErrorOptions& options = {});

/// `correspondence_error.csv` (one row per particle) and `correspondence_coverage.csv` (one row
/// per shape) written atomically into dir; returns their names.
std::vector<std::string> writeCorrespondenceErrorTables(const CorrespondenceErrorResult& r, const std::string& dir);
/// The summary as one JSON object (the "correspondence_error" entry of analysis.json), indented,
/// without a final newline; "null" when !r.available. Throws NumericalError for a non-finite value.
std::string correspondenceErrorJson(const CorrespondenceErrorResult& r);
/// Two human-readable lines (median, p90, max; coverage).
std::string correspondenceErrorSummary(const CorrespondenceErrorResult& r);

}  // namespace pssm
