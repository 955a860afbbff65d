#pragma once
// Image IO through ITK (nrrd/nhdr, nii/nii.gz, mha/mhd), 2D and 3D, keeping spacing, origin and
// direction. This header includes ITK: include it only where images live (IO, Image, Groom,
// implicit-surface domains), never from widely included headers.
#include <string>

#include <itkImage.h>

namespace pssm {

template <unsigned D>
using FloatImage = itk::Image<float, D>;
using FloatImage2 = FloatImage<2>;
using FloatImage3 = FloatImage<3>;

/// Dimension, size and pixel type of an image file without reading the pixels.
struct ImageInfo {
  unsigned dimension = 0;
  std::size_t size[3] = {0, 0, 0};
  double spacing[3] = {1, 1, 1};
  double origin[3] = {0, 0, 0};
  std::string pixelType;  ///< "float", "unsigned char", ...
};
ImageInfo readImageInfo(const std::string& path);

/// Read any scalar image as float. Throws IOError naming the file (missing, unreadable,
/// wrong dimension) and InvalidArgument if a voxel is NaN/Inf.
template <unsigned D>
typename FloatImage<D>::Pointer readImage(const std::string& path);

/// Write atomically (temporary name, then rename). Compression on by default.
template <unsigned D>
void writeImage(const std::string& path, const FloatImage<D>* image, bool compress = true);

/// Registers the ITK IO factories ParticleSSM supports and creates ITK's global singletons, once
/// and thread-safely (idempotent; called by the functions above, so the first image read or
/// written makes later parallel ITK use safe).
void registerImageIOFactories();

}  // namespace pssm
