#pragma once
// Level sets and distance transforms. Sign convention of every function here:
// negative inside the shape, positive outside, values in physical units (mm) unless stated.
#include "pssm/IO/ImageIO.h"

namespace pssm {

/// ITK's AntiAliasBinaryImageFilter (Whitaker's r-tightening equivalent) on a 0/1 binary:
/// a smooth level set whose zero crossing stays within each voxel's binary band.
/// Output sign flipped to the convention above; values are in voxels near the surface.
/// @param iterations     maximum number of iterations (> 0)
/// @param maxRmsError    stop when the RMS change falls below this (0 = run all iterations)
template <unsigned D>
typename FloatImage<D>::Pointer antialias(const FloatImage<D>* binary, int iterations, double maxRmsError);

/// A 0/1 binary as a level set without smoothing: 0.5 - b (surface midway between voxel centres).
template <unsigned D>
typename FloatImage<D>::Pointer binaryToLevelSet(const FloatImage<D>* binary);

/// Signed Euclidean distance (physical units) to the `isovalue` crossing of `levelSet`, found with
/// sub-voxel (linear) interpolation and propagated by fast marching (ReinitializeLevelSetImageFilter).
template <unsigned D>
typename FloatImage<D>::Pointer signedDistance(const FloatImage<D>* levelSet, double isovalue = 0.0);

/// Recursive Gaussian smoothing with `sigma` in physical units (spacing honoured per axis).
template <unsigned D>
typename FloatImage<D>::Pointer gaussianBlur(const FloatImage<D>* image, double sigma);

/// Partial-volume interior volume (physical units^D) of a level set: each voxel contributes
/// clamp(0.5 - value / h, 0, 1) of its volume, h = the voxel's smallest spacing.
/// For a 0/1 binary pass binaryToLevelSet(b) (gives the voxel count times the voxel volume).
template <unsigned D>
double interiorVolume(const FloatImage<D>* levelSet);

/// The same partial-volume rule for values in units of `unit` (1 for antialias output, which is in
/// voxels; the smallest spacing for distances).
template <unsigned D>
double levelSetVolume(const FloatImage<D>* levelSet, double unit);

/// Add the constant c (|c| <= 3 unit) that makes levelSetVolume(image, unit) equal `targetVolume`.
/// Returns false, leaving the image unchanged, when no such constant exists.
template <unsigned D>
bool shiftToVolume(FloatImage<D>* levelSet, double targetVolume, double unit);

/// Add a constant to every voxel.
template <unsigned D>
void addConstant(FloatImage<D>* image, float c);

/// Linear interpolation of `image` at physical point `p`; `inside` tells whether p was in the grid.
template <unsigned D>
double interpolateAt(const FloatImage<D>* image, const double* p, bool* inside = nullptr);

}  // namespace pssm
