// Image IO keeps geometry (spacing, origin, non-identity direction) and voxels in 2D and 3D.
#include "pssm/IO/ImageIO.h"

#include <itkImageRegionIterator.h>

#include <cmath>
#include <filesystem>

#include <gtest/gtest.h>

#include "TempDir.h"
#include "pssm/Common/Exceptions.h"

namespace pssm {

using test::TempDir;

namespace {

// A rotation about a tilted axis (3D) or by 30 degrees (2D): orthonormal, not identity, not a permutation.
template <unsigned D>
typename FloatImage<D>::DirectionType rotation() {
  typename FloatImage<D>::DirectionType R;
  if constexpr (D == 2) {
    const double c = std::cos(M_PI / 6), s = std::sin(M_PI / 6);
    R(0, 0) = c, R(0, 1) = -s, R(1, 0) = s, R(1, 1) = c;
  } else {
    // Rz(40°) * Rx(25°)
    const double a = 40 * M_PI / 180, b = 25 * M_PI / 180;
    const double ca = std::cos(a), sa = std::sin(a), cb = std::cos(b), sb = std::sin(b);
    const double Rz[3][3] = {{ca, -sa, 0}, {sa, ca, 0}, {0, 0, 1}};
    const double Rx[3][3] = {{1, 0, 0}, {0, cb, -sb}, {0, sb, cb}};
    for (int i = 0; i < 3; ++i)
      for (int j = 0; j < 3; ++j) {
        R(i, j) = 0;
        for (int k = 0; k < 3; ++k) R(i, j) += Rz[i][k] * Rx[k][j];
      }
  }
  return R;
}

template <unsigned D>
typename FloatImage<D>::Pointer makeImage() {
  auto img = FloatImage<D>::New();
  typename FloatImage<D>::SizeType size;
  typename FloatImage<D>::SpacingType spacing;
  typename FloatImage<D>::PointType origin;
  const unsigned sz[3] = {7, 5, 4};
  const double sp[3] = {0.5, 1.25, 2.0}, org[3] = {-3.0, 4.5, 10.25};
  for (unsigned d = 0; d < D; ++d) size[d] = sz[d], spacing[d] = sp[d], origin[d] = org[d];
  img->SetRegions(size);
  img->SetSpacing(spacing);
  img->SetOrigin(origin);
  img->SetDirection(rotation<D>());
  img->Allocate();
  itk::ImageRegionIterator<FloatImage<D>> it(img, img->GetLargestPossibleRegion());
  for (float v = -1.75f; !it.IsAtEnd(); ++it, v += 0.375f) it.Set(v);
  return img;
}

template <unsigned D>
void expectSameImage(const FloatImage<D>* a, const FloatImage<D>* b, double geomTol, const std::string& what) {
  ASSERT_EQ(a->GetLargestPossibleRegion().GetSize(), b->GetLargestPossibleRegion().GetSize()) << what;
  for (unsigned i = 0; i < D; ++i) {
    EXPECT_NEAR(a->GetSpacing()[i], b->GetSpacing()[i], geomTol) << what;
    EXPECT_NEAR(a->GetOrigin()[i], b->GetOrigin()[i], geomTol) << what;
    for (unsigned j = 0; j < D; ++j) EXPECT_NEAR(a->GetDirection()(i, j), b->GetDirection()(i, j), geomTol) << what;
  }
  itk::ImageRegionConstIterator<FloatImage<D>> ia(a, a->GetLargestPossibleRegion()), ib(b, b->GetLargestPossibleRegion());
  int differing = 0;
  for (; !ia.IsAtEnd(); ++ia, ++ib) differing += ia.Get() != ib.Get();
  EXPECT_EQ(differing, 0) << what;
}

// Files in the folder other than the expected outputs (temporaries, stray data files).
std::vector<std::string> hiddenEntries(const TempDir& dir) {
  std::vector<std::string> out;
  for (const auto& e : dir.entries())
    if (e.front() == '.') out.push_back(e);
  return out;
}

template <unsigned D>
void roundTrip(const std::string& ext, double geomTol) {
  TempDir dir;
  auto img = makeImage<D>();
  const std::string f = dir.file("img" + std::to_string(D) + "d" + ext);
  writeImage<D>(f, img);
  auto back = readImage<D>(f);
  expectSameImage<D>(img, back, geomTol, ext + " " + std::to_string(D) + "D");
  // uncompressed as well, over the existing file
  writeImage<D>(f, img, /*compress=*/false);
  expectSameImage<D>(img, readImage<D>(f), geomTol, ext + " uncompressed");
  EXPECT_TRUE(hiddenEntries(dir).empty()) << ext;
  ImageInfo info = readImageInfo(f);
  EXPECT_EQ(info.dimension, D);
  EXPECT_EQ(info.size[0], 7u);
  EXPECT_EQ(info.size[1], 5u);
  EXPECT_NEAR(info.spacing[1], 1.25, geomTol);
  EXPECT_NEAR(info.origin[0], -3.0, geomTol);
  EXPECT_EQ(info.pixelType, "float");
}

}  // namespace

// NRRD and MetaImage store the direction as doubles in text; NIfTI stores a float sform/qform.
TEST(ImageIO, Nrrd3D) { roundTrip<3>(".nrrd", 1e-12); }
TEST(ImageIO, Nrrd2D) { roundTrip<2>(".nrrd", 1e-12); }
TEST(ImageIO, NiftiGz3D) { roundTrip<3>(".nii.gz", 1e-5); }
TEST(ImageIO, NiftiGz2D) { roundTrip<2>(".nii.gz", 1e-5); }
TEST(ImageIO, Nifti3D) { roundTrip<3>(".nii", 1e-5); }
TEST(ImageIO, Mha3D) { roundTrip<3>(".mha", 1e-12); }
TEST(ImageIO, Mha2D) { roundTrip<2>(".mha", 1e-12); }

TEST(ImageIO, DetachedHeadersNameTheirFinalDataFile) {
  for (const char* ext : {".nhdr", ".mhd"}) {
    TempDir dir;
    auto img = makeImage<3>();
    writeImage<3>(dir.file("seg" + std::string(ext)), img);
    writeImage<3>(dir.file("seg" + std::string(ext)), img);  // overwrite in place
    auto entries = dir.entries();
    ASSERT_EQ(entries.size(), 2u) << ext;  // the header and its data file, nothing else
    EXPECT_EQ(entries[0].rfind("seg.", 0), 0u);
    EXPECT_EQ(entries[1].rfind("seg.", 0), 0u);
    expectSameImage<3>(img, readImage<3>(dir.file("seg" + std::string(ext))), 1e-12, ext);
  }
}

TEST(ImageIO, ThinThreeDFileReadsAs2D) {
  TempDir dir;
  auto img = FloatImage3::New();
  FloatImage3::SizeType size = {{4, 3, 1}};
  img->SetRegions(size);
  img->Allocate();
  img->FillBuffer(2.0f);
  writeImage<3>(dir.file("slice.nrrd"), img);
  auto two = readImage<2>(dir.file("slice.nrrd"));
  EXPECT_EQ(two->GetLargestPossibleRegion().GetSize()[0], 4u);
  EXPECT_EQ(two->GetLargestPossibleRegion().GetSize()[1], 3u);
}

TEST(ImageIO, ErrorsNameTheFile) {
  TempDir dir;
  writeImage<2>(dir.file("flat.nrrd"), makeImage<2>());
  try {
    readImage<3>(dir.file("flat.nrrd"));
    FAIL();
  } catch (const IOError& e) {
    EXPECT_EQ(std::string(e.what()), dir.file("flat.nrrd") + ": image is 2D, expected 3D");
  }
  try {
    readImage<3>(dir.file("none.nrrd"));
    FAIL();
  } catch (const IOError& e) {
    EXPECT_EQ(std::string(e.what()), dir.file("none.nrrd") + ": image file does not exist");
  }
  dir.write("text.nrrd", "this is not an image\n");
  EXPECT_THROW(readImage<3>(dir.file("text.nrrd")), IOError);
  dir.write("x.png", "png?");
  EXPECT_THROW(readImage<2>(dir.file("x.png")), IOError);
}

TEST(ImageIO, NonFiniteVoxelRejected) {
  TempDir dir;
  auto img = makeImage<3>();
  FloatImage3::IndexType idx = {{2, 1, 3}};
  img->SetPixel(idx, std::numeric_limits<float>::quiet_NaN());
  writeImage<3>(dir.file("nan.nrrd"), img);
  try {
    readImage<3>(dir.file("nan.nrrd"));
    FAIL();
  } catch (const InvalidArgument& e) {
    EXPECT_EQ(std::string(e.what()), dir.file("nan.nrrd") + ": non-finite voxel value at index (2,1,3)");
  }
}

// Issue 15: gzip data whose CRC or length does not match was read as valid voxels.
template <unsigned D>
void expectCorruptionRefused(const std::string& ext) {
  TempDir dir;
  const std::string f = dir.file("img" + ext);
  // large enough (values that compress poorly) that ITK's readers stop before the gzip trailer
  auto img = FloatImage<D>::New();
  typename FloatImage<D>::SizeType size;
  size.Fill(48);
  img->SetRegions(size);
  img->Allocate();
  std::uint32_t state = 12345;
  itk::ImageRegionIterator<FloatImage<D>> it(img, img->GetLargestPossibleRegion());
  for (; !it.IsAtEnd(); ++it) {
    state = state * 1664525u + 1013904223u;
    it.Set(float(state >> 8) / float(1 << 24));
  }
  writeImage<D>(f, img);
  std::string bytes = test::readAll(f);
  // the gzip trailer (CRC-32, then the length) is the file's last 8 bytes: flip one CRC bit
  bytes[bytes.size() - 8] = char(bytes[bytes.size() - 8] ^ 0x01);
  dir.write("img" + ext, bytes);
  try {
    readImage<D>(f);
    ADD_FAILURE() << ext << ": a corrupted CRC was read";
  } catch (const IOError& e) {
    EXPECT_NE(std::string(e.what()).find(f + ": corrupted gzip data (incorrect data check)"), std::string::npos) << e.what();
  }
  // cut off the trailer: truncated
  dir.write("img" + ext, bytes.substr(0, bytes.size() - 8));
  try {
    readImage<D>(f);
    ADD_FAILURE() << ext << ": a truncated stream was read";
  } catch (const IOError& e) {
    EXPECT_NE(std::string(e.what()).find(f + ": corrupted gzip data (truncated"), std::string::npos) << e.what();
  }
}

TEST(ImageIO, GzipCorruptedNrrdIsRefused) { expectCorruptionRefused<3>(".nrrd"); }
TEST(ImageIO, GzipCorruptedNiftiIsRefused) { expectCorruptionRefused<3>(".nii.gz"); }

TEST(ImageIO, HeaderAskingForMoreMemoryThanAvailableIsRefusedBeforeReading) {
  TempDir dir;
  // a NRRD header declaring 100000^3 floats, with no data
  const std::string f = dir.write("big.nrrd", "NRRD0004\ntype: float\ndimension: 3\nsizes: 100000 100000 100000\n"
                                              "encoding: raw\nendian: little\n\n");
  try {
    readImage<3>(f);
    ADD_FAILURE() << "read";
  } catch (const InvalidArgument& e) {
    EXPECT_NE(std::string(e.what()).find(f + " (image header: 100000x100000x100000 voxels): needs about 7.1 PB of memory but"),
              std::string::npos)
        << e.what();
  }
}

}  // namespace pssm
