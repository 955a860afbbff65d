#pragma once
// The reference system's particle files: text, one point per line ("x y z", "x y" in 2D),
// no header; the older .lpts/.wpts files have the same layout. Written atomically with
// full (round-trip) precision.
#include <string>
#include <vector>

#include "pssm/Common/Types.h"

namespace pssm {

/// Read n x dim points. Rejects NaN/Inf, ragged lines, wrong dimension and non-numbers with
/// "file:line: ..." (ParseError); a missing file is an IOError. Blank lines are skipped.
/// dim = 0: infer from the first line (2 or 3).
PointMatrix readParticles(const std::string& path, int dim = 3);
/// Write rows of `points` (n x dim) atomically.
void writeParticles(const std::string& path, const PointMatrix& points);

/// Read several files and check that all have the same particle count (ParseError otherwise).
std::vector<PointMatrix> readParticleSet(const std::vector<std::string>& paths, int dim = 3);

/// One point of a landmark file, with its label and the file line it is on.
struct LandmarkRow {
  std::string label;
  Vector3 x = Vector3::Zero();
  int line = 0;
};
/// A landmark file (issue 13; docs/algorithms/landmark-features.md). Two formats:
///  - `.csv` (any case): a header row naming columns `label`, `x`, `y`, `z` (any order; other
///    columns are ignored), then one point per row; rows sharing a label form one landmark (a
///    curve or point set). Blank lines and lines starting with '#' are skipped.
///  - anything else: the reference's particle / landmark format, "x y z" per line. A point's
///    label is rowLabels[row] when rowLabels is given (it must have one entry per point), else
///    its row index ("0", "1", ...).
/// ParseError (file:line) for non-numbers, NaN/Inf, wrong field counts, empty labels, a missing
/// column, no points, or rowLabels of another size; IOError when the file cannot be read.
std::vector<LandmarkRow> readLandmarkFile(const std::string& path, const std::vector<std::string>& rowLabels = {});

/// The reference's per-vertex feature file (.fea): binary uint32 count N, then N float32 values
/// (little-endian). ParseError when the size is not 4 + 4 N or a value is not finite.
std::vector<double> readFeatureFile(const std::string& path);

/// 4x4 transforms in the reference binary format: int32 count, then count x 16 doubles
/// (row-major, as vnl_matrix_fixed stores them).
std::vector<Matrix4> readTransformFile(const std::string& path);
void writeTransformFile(const std::string& path, const std::vector<Matrix4>& transforms);
/// A 4x4 transform as text: 4 lines of 4 numbers (ParticleSSM's documented text format).
Matrix4 readTransformText(const std::string& path);
void writeTransformText(const std::string& path, const Matrix4& T);

}  // namespace pssm
