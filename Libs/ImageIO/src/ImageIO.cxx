#include "pssm/IO/ImageIO.h"

#include <itkDataObject.h>
#include <itkImageFileReader.h>
#include <itkImageSource.h>
#include <itkMultiThreaderBase.h>
#include <itkOutputWindow.h>
#include <itkImageFileWriter.h>
#include <itkImageIOFactory.h>
#include <itkImageRegionConstIterator.h>
#include <itkMetaImageIOFactory.h>
#include <itkNiftiImageIOFactory.h>
#include <itkNrrdImageIOFactory.h>

#include <cmath>
#include <filesystem>
#include <mutex>

#include "pssm/Common/AtomicFile.h"
#include "pssm/Common/Exceptions.h"
#include "pssm/Common/Memory.h"
#include "CompressedData.h"

namespace pssm {

void registerImageIOFactories() {
  static std::once_flag once;
  std::call_once(once, [] {
    // ITK 5.2 creates its global singletons lazily and inserts them into one unguarded
    // std::map (itk::SingletonIndex): two threads touching one for the first time at once
    // corrupt that map (seen: pssm-groom segfaulting in DataObject::GetGlobalReleaseDataFlag
    // when subjects are read in parallel). Touch them here, once, before any parallel use.
    itk::Object::GetGlobalWarningDisplay();
    itk::DataObject::GetGlobalReleaseDataFlag();
    itk::ObjectFactoryBase::GetRegisteredFactories();
    itk::MultiThreaderBase::GetGlobalDefaultNumberOfThreads();
    itk::MultiThreaderBase::GetGlobalMaximumNumberOfThreads();
    itk::MultiThreaderBase::GetGlobalDefaultThreader();
    itk::ImageSourceCommon::GetGlobalDefaultSplitter();
    itk::OutputWindow::GetInstance();
    itk::NrrdImageIOFactory::RegisterOneFactory();
    itk::NiftiImageIOFactory::RegisterOneFactory();
    itk::MetaImageIOFactory::RegisterOneFactory();
  });
}

static itk::ImageIOBase::Pointer openIO(const std::string& path) {
  registerImageIOFactories();
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec)) throw IOError(path + ": image file does not exist");
  auto io = itk::ImageIOFactory::CreateImageIO(path.c_str(), itk::IOFileModeEnum::ReadMode);
  if (!io) throw IOError(path + ": not a readable image (supported: .nrrd .nhdr .nii .nii.gz .mha .mhd)");
  try {
    io->SetFileName(path);
    io->ReadImageInformation();
  } catch (const itk::ExceptionObject& e) {
    throw IOError(path + ": cannot read image header: " + e.GetDescription());
  }
  return io;
}

ImageInfo readImageInfo(const std::string& path) {
  auto io = openIO(path);
  ImageInfo info;
  info.dimension = io->GetNumberOfDimensions();
  for (unsigned d = 0; d < std::min(3u, info.dimension); ++d) {
    info.size[d] = io->GetDimensions(d);
    info.spacing[d] = io->GetSpacing(d);
    info.origin[d] = io->GetOrigin(d);
  }
  info.pixelType = itk::ImageIOBase::GetComponentTypeAsString(io->GetComponentType());
  if (io->GetNumberOfComponents() != 1) info.pixelType += " x" + std::to_string(io->GetNumberOfComponents());
  return info;
}

template <unsigned D>
typename FloatImage<D>::Pointer readImage(const std::string& path) {
  auto io = openIO(path);
  unsigned dim = io->GetNumberOfDimensions();
  // a 3D file whose last axis has one slice is accepted as 2D
  bool ok = dim == D || (D == 2 && dim == 3 && io->GetDimensions(2) == 1);
  if (!ok)
    throw IOError(path + ": image is " + std::to_string(dim) + "D, expected " + std::to_string(D) + "D");
  if (io->GetNumberOfComponents() != 1)
    throw IOError(path + ": image has " + std::to_string(io->GetNumberOfComponents()) +
                  " components per voxel; a scalar image is expected");
  // Declared sizes against memory, before ITK allocates the file's buffer and the float image.
  double voxels = 1;
  std::string dims;
  for (unsigned d = 0; d < dim; ++d) {
    voxels *= double(io->GetDimensions(d));
    dims += (d ? "x" : "") + std::to_string(io->GetDimensions(d));
  }
  const double componentBytes = double(io->GetComponentSize());
  ensureMemoryFits(voxels * (sizeof(float) + componentBytes), path + " (image header: " + dims + " voxels)");
  detail::checkCompressedImageData(path, std::uint64_t(voxels * componentBytes));
  using Reader = itk::ImageFileReader<FloatImage<D>>;
  auto reader = Reader::New();
  reader->SetFileName(path);
  try {
    reader->Update();
  } catch (const itk::ExceptionObject& e) {
    throw IOError(path + ": cannot read image: " + e.GetDescription());
  }
  typename FloatImage<D>::Pointer img = reader->GetOutput();
  img->DisconnectPipeline();
  itk::ImageRegionConstIterator<FloatImage<D>> it(img, img->GetLargestPossibleRegion());
  for (; !it.IsAtEnd(); ++it)
    if (!std::isfinite(it.Get())) {
      auto idx = it.GetIndex();
      std::string s;
      for (unsigned d = 0; d < D; ++d) s += (d ? "," : "") + std::to_string(idx[d]);
      throw InvalidArgument(path + ": non-finite voxel value at index (" + s + ")");
    }
  return img;
}

template <unsigned D>
static void writeWithItk(const std::string& file, const std::string& path, const FloatImage<D>* image, bool compress) {
  auto writer = itk::ImageFileWriter<FloatImage<D>>::New();
  writer->SetFileName(file);
  writer->SetInput(image);
  writer->SetUseCompression(compress);
  try {
    writer->Update();
  } catch (const itk::ExceptionObject& e) {
    throw IOError(path + ": cannot write image: " + e.GetDescription());
  }
}

static bool hasDetachedData(const std::string& path) {
  std::string e = std::filesystem::path(path).extension().string();
  for (auto& c : e) c = char(std::tolower(static_cast<unsigned char>(c)));
  return e == ".nhdr" || e == ".mhd";
}

// Header + data file formats (.nhdr/.raw.gz, .mhd/.zraw): the header names its data file, so
// both are written under their final names in a temporary folder beside the target and then
// moved into place, data first and header last.
template <unsigned D>
static void writeDetached(const std::string& path, const FloatImage<D>* image, bool compress) {
  namespace fs = std::filesystem;
  const fs::path target(path);
  const std::string sibling = temporarySibling(path);
  forgetTemporary(sibling);  // only its name is used: the folder below is removed by this function
  const fs::path dir = fs::path(sibling + ".d");
  std::error_code ec;
  if (!target.parent_path().empty()) fs::create_directories(target.parent_path(), ec);
  if (!fs::create_directory(dir, ec)) throw IOError(path + ": cannot create temporary folder " + dir.string());
  try {
    writeWithItk<D>((dir / target.filename()).string(), path, image, compress);
    for (const auto& entry : fs::directory_iterator(dir))
      if (entry.path().filename() != target.filename())
        fs::rename(entry.path(), target.parent_path() / entry.path().filename());
    fs::rename(dir / target.filename(), target);
  } catch (const fs::filesystem_error& e) {
    fs::remove_all(dir, ec);
    throw IOError(path + ": cannot move image into place: " + e.what());
  } catch (...) {
    fs::remove_all(dir, ec);
    throw;
  }
  fs::remove_all(dir, ec);
}

template <unsigned D>
void writeImage(const std::string& path, const FloatImage<D>* image, bool compress) {
  registerImageIOFactories();
  if (hasDetachedData(path)) return writeDetached<D>(path, image, compress);
  writeViaTemporary(path, [&](const std::string& tmp) { writeWithItk<D>(tmp, path, image, compress); });
}

template FloatImage<2>::Pointer readImage<2>(const std::string&);
template FloatImage<3>::Pointer readImage<3>(const std::string&);
template void writeImage<2>(const std::string&, const FloatImage<2>*, bool);
template void writeImage<3>(const std::string&, const FloatImage<3>*, bool);

}  // namespace pssm
