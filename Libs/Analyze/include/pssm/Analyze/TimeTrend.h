#pragma once
// The time-trend analysis of pssm-analyze on given particles (docs/algorithms/time-models.md,
// "pssm-analyze on given particles"): the regression of the leading PCA mode scores on the
// explanatory variable with its parametric and permutation p-values (ModeRegression.h), the
// shape's regression line, and, when a subject id repeats, the linear mixed-effects fit
// (pssm/Optimize/TimeShapeModels.h) of every coordinate.
#include <string>
#include <vector>

#include "pssm/Analyze/Analysis.h"

namespace pssm {

/// Fills results.timeTrend from settings.explanatory (nothing when it is empty). results.shapes
/// must be set. InvalidArgument naming the problem (wrong count, constant t, subjects).
void computeTimeTrend(AnalysisResults& results, const AnalysisSettings& settings);

/// Writes regression.json and, with the mixed-effects fit, mixed_effects.json, slope, intercept,
/// sloperand and interceptrand (the layout of pssm-optimize's, world units) into
/// results.outputDir, atomically; returns the names relative to it. Nothing without a trend.
std::vector<std::string> writeTimeTrendFiles(const AnalysisResults& results);

/// The shape of the fitted trend at t: for subject < 0 the regression line (or, with the
/// mixed-effects fit, the population trend: fixed effects), else that subject's trend (fixed +
/// its random effects; subject indexes results.timeTrend.subjects).
Vector trendShape(const AnalysisResults& results, double t, int subject = -1);

}  // namespace pssm
