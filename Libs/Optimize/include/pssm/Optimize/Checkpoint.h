#pragma once
// The complete state of an interrupted run, so that --resume ends in byte-identical files:
// positions, sigma caches, time steps and their bounds, curvature ranges, the energy history of
// the convergence test, the phase and iteration (which fix alpha and the split schedule; split
// directions depend only on the seed and indices), the Procrustes transforms and the energy
// log so far, the fixed particles and domains, the convergence failures so far. Binary, little-endian doubles bit-exact; written atomically.
#include <string>
#include <vector>

#include "pssm/Common/Types.h"

namespace pssm {

struct CheckpointData {
  std::string parametersXml;  ///< resolved parameters of the run that wrote it
  int dimension = 3;
  int phaseIndex = 0;         ///< index into the run's phase list
  long totalIterations = 0;
  std::vector<int> counts;    ///< particles per domain type
  std::vector<Matrix> positions;  ///< per domain, n x D local
  std::vector<std::vector<double>> sigma, timeStep;
  std::vector<double> maxTime, minTime, curvatureLow, curvatureHigh;
  double previousEnergy = 0;
  int havePreviousEnergy = 0, saturation = 0, iteration = 0;
  std::vector<Matrix> procrustes;  ///< per shape, (D+1) x (D+1)
  std::vector<std::string> logRows;
  std::vector<double> phaseSeconds;
  std::vector<double> phaseCoverage, phaseCoverageMean;  ///< per phase done (coverage at its end)
  std::vector<std::vector<int>> fixedParticles;  ///< per domain: indices of fixed particles
  std::vector<int> fixedDomains;                 ///< fixed domain indices
  long procrustesNotConverged = 0;               ///< alignments that did not converge so far
  std::string procrustesNotConvergedPhase;       ///< the phase of the first
  std::vector<double> shapeModelState;           ///< Schedule::shapeModelState (warm-started EM)
};

void writeCheckpoint(const std::string& path, const CheckpointData& data);
/// Throws IOError (missing/unreadable) or ParseError naming the file (truncated, wrong magic).
CheckpointData readCheckpoint(const std::string& path);

}  // namespace pssm
