#pragma once
// Output writers of OptimizeRun (internal): particle files, transforms, energy log, summary.
#include <string>
#include <vector>

#include "pssm/IO/Parameters.h"
#include "pssm/Optimize/Optimizer.h"
#include "pssm/Optimize/OptimizeRun.h"

namespace pssm::detail {

/// Header of the energy log CSV and one row of it.
std::string energyLogHeader();
std::string energyLogRow(const IterationRecord& r);
void writeEnergyLog(const std::string& path, const std::vector<std::string>& rows);

/// The particle files of every domain into `dir` (created): <stem>_local/_world.particles and,
/// when `pointsPrefix` is set, <prefix>.<dom>.lpts/.wpts. Returns the local and world paths.
template <unsigned D>
void writeParticleFiles(const ParticleSystem<D>& system, const std::vector<std::string>& inputs, const std::string& dir,
                        const std::string& pointsPrefix, std::vector<std::string>* localFiles = nullptr,
                        std::vector<std::string>* worldFiles = nullptr);

/// Procrustes transforms, one per domain (its shape's), in the reference binary format.
template <unsigned D>
void writeTransforms(const ParticleSystem<D>& system, const std::string& path);

/// A (D+1)x(D+1) transform as the 4x4 of the reference file (2D: z untouched) and back.
template <unsigned D>
Matrix4 toMatrix4(const TransformD<D>& T);
template <unsigned D>
TransformD<D> fromMatrix4(const Matrix4& M);

void writeSummary(const std::string& path, const Parameters& params, const RunSummary& summary, int threads);

}  // namespace pssm::detail
