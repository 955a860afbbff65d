#pragma once
// Private to ImageIO: the gzip integrity check run before ITK reads an image's voxels.
#include <cstdint>
#include <string>

namespace pssm::detail {

/// For .nii.gz, and .nrrd/.nhdr with gzip encoding (attached or a detached data file): inflates
/// the whole compressed data, so zlib checks every member's CRC-32 and length, and compares the
/// uncompressed size with the `expectedBytes` of voxel data the header declares. Throws IOError
/// naming the file on corruption or truncation. Other formats and encodings: nothing to check.
void checkCompressedImageData(const std::string& path, std::uint64_t expectedBytes);

}  // namespace pssm::detail
