#include "OptimizeTestSupport.h"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <filesystem>
#include <functional>
#include <fstream>
#include <limits>
#include <sstream>
#include <stdexcept>

#include <itkBinaryThresholdImageFilter.h>
#include <itkDiscreteGaussianImageFilter.h>
#include <itkLinearInterpolateImageFunction.h>
#include <itkSignedMaurerDistanceMapImageFilter.h>

#include "pssm/Common/Threads.h"
#include "pssm/IO/ImageIO.h"
#include "pssm/IO/ParticleFile.h"
#include "pssm/Optimize/OptimizeParameters.h"
#include "pssm/Statistics/PCA.h"

namespace fs = std::filesystem;

namespace pssm::test {

template <unsigned D>
void writeAnalyticDT(const std::string& path, int size, double spacing, const std::function<double(const PointD<D>&)>& f) {
  using Image = FloatImage<D>;
  auto img = Image::New();
  typename Image::SizeType sz;
  typename Image::SpacingType sp;
  typename Image::PointType origin;
  for (unsigned k = 0; k < D; ++k) {
    sz[k] = std::size_t(size);
    sp[k] = spacing;
    origin[k] = -0.5 * (size - 1) * spacing;
  }
  img->SetRegions(sz);
  img->SetSpacing(sp);
  img->SetOrigin(origin);
  img->Allocate();
  float* buf = img->GetBufferPointer();
  std::size_t idx = 0;
  const std::size_t total = img->GetLargestPossibleRegion().GetNumberOfPixels();
  for (; idx < total; ++idx) {
    std::size_t rest = idx;
    PointD<D> x;
    for (unsigned k = 0; k < D; ++k) {
      x[k] = origin[k] + spacing * double(rest % std::size_t(size));
      rest /= std::size_t(size);
    }
    buf[idx] = float(f(x));
  }
  writeImage<D>(path, img.GetPointer());
}
template void writeAnalyticDT<2>(const std::string&, int, double, const std::function<double(const PointD<2>&)>&);
template void writeAnalyticDT<3>(const std::string&, int, double, const std::function<double(const PointD<3>&)>&);

double ellipsoidDistance(const Vector3& x, const Vector3& r) {
  const Vector3 q = x.cwiseQuotient(r);
  const double n = q.norm();
  if (n < 1e-12) return -r.minCoeff();
  const Vector3 g = q.cwiseQuotient(r) / n;  // gradient of |x/r|
  return (n - 1.0) / g.norm();
}

void distanceFromSegmentation(const std::string& segmentation, const std::string& out, double variance) {
  using Image = FloatImage3;
  auto seg = readImage<3>(segmentation);
  auto bin = itk::BinaryThresholdImageFilter<Image, Image>::New();
  bin->SetInput(seg);
  bin->SetLowerThreshold(0.5f);
  bin->SetUpperThreshold(1e30f);
  bin->SetInsideValue(1.0f);
  bin->SetOutsideValue(0.0f);
  auto dist = itk::SignedMaurerDistanceMapImageFilter<Image, Image>::New();
  dist->SetInput(bin->GetOutput());
  dist->SetInsideIsPositive(false);
  dist->SetSquaredDistance(false);
  dist->SetUseImageSpacing(true);
  dist->SetBackgroundValue(0.0f);
  auto blur = itk::DiscreteGaussianImageFilter<Image, Image>::New();
  blur->SetInput(dist->GetOutput());
  blur->SetVariance(variance);
  blur->SetUseImageSpacing(false);
  blur->Update();
  writeImage<3>(out, blur->GetOutput());
}

std::vector<double> sampleImageLinear(const std::string& image, const PointMatrix& points) {
  auto img = readImage<3>(image);
  auto interp = itk::LinearInterpolateImageFunction<FloatImage3, double>::New();
  interp->SetInputImage(img);
  std::vector<double> out;
  for (Eigen::Index i = 0; i < points.rows(); ++i) {
    itk::Point<double, 3> p;
    for (int k = 0; k < 3; ++k) p[k] = points(i, k);
    out.push_back(interp->Evaluate(p));
  }
  return out;
}

Vector pcaEigenvalues(const std::vector<std::string>& files, int dim) {
  std::vector<PointMatrix> shapes = readParticleSet(files, dim);
  const Eigen::Index rows = shapes[0].size();
  Matrix Y(rows, Eigen::Index(shapes.size()));
  for (std::size_t s = 0; s < shapes.size(); ++s)
    Y.col(Eigen::Index(s)) = Eigen::Map<const Vector>(shapes[s].data(), rows);  // row-major: x y z per particle
  const Matrix R = Y.colwise() - Y.rowwise().mean();
  const Matrix K = R.transpose() * R / double(shapes.size() - 1);
  Eigen::SelfAdjointEigenSolver<Matrix> eig(K);
  return eig.eigenvalues().reverse().cwiseMax(0.0);
}

std::vector<double> nearestNeighbourDistances(const PointMatrix& points) {
  std::vector<double> out;
  for (Eigen::Index i = 0; i < points.rows(); ++i) {
    double best = std::numeric_limits<double>::infinity();
    for (Eigen::Index j = 0; j < points.rows(); ++j)
      if (j != i) best = std::min(best, (points.row(i) - points.row(j)).norm());
    out.push_back(best);
  }
  return out;
}

RunSummary runParameterFile(const std::string& path, RunOptions options) {
  const Parameters p = parseParameterFile(path, optimizeParameterTable());
  options.showProgress = false;
  return runOptimization(optimizeSettingsFrom(p), p, options);
}

std::string inputsXml(const std::vector<std::string>& inputs, const std::string& extra) {
  std::string s = "<?xml version=\"1.0\" ?>\n<inputs>\n";
  for (const auto& f : inputs) s += std::filesystem::path(f).filename().string() + "\n";
  return s + "</inputs>\n<output_dir>out</output_dir>\n" + extra;
}

const std::string kSmallSchedule =
    "<number_of_particles>100</number_of_particles>\n<iterations_per_split>6</iterations_per_split>\n"
    "<optimization_iterations>12</optimization_iterations>\n<starting_regularization>10</starting_regularization>\n"
    "<ending_regularization>0.1</ending_regularization>\n<procrustes_interval>2</procrustes_interval>\n"
    "<checkpointing_interval>5</checkpointing_interval>\n<save_init_splits>0</save_init_splits>\n";

RunSummary runXml(const std::string& dir, const std::string& xml, RunOptions options) {
  const std::string path = dir + "/params.xml";
  std::ofstream(path) << xml;
  return runParameterFile(path, options);
}

std::vector<std::vector<std::string>> outputsAcrossThreadsAndResumes(
    const std::string& dir, const std::string& xml, const std::function<std::vector<std::string>()>& outputs,
    const std::vector<long>& stops) {
  std::vector<std::vector<std::string>> out;
  for (int threads : {1, 2}) {
    setThreadCount(threads);
    runXml(dir, xml);
    out.push_back(outputs());
  }
  for (long stopAt : stops) {
    if (!runInterrupted(dir, xml, stopAt)) throw std::runtime_error("the run was not interrupted at " + std::to_string(stopAt));
    resumeRun(dir, xml);
    out.push_back(outputs());
  }
  setThreadCount(0);
  return out;
}

bool runInterrupted(const std::string& dir, const std::string& xml, long stopAt) {
  std::filesystem::remove_all(dir + "/out");
  RunOptions interrupted;
  interrupted.stopAfterIterations = stopAt;
  return runXml(dir, xml, interrupted).interrupted;
}

RunSummary resumeRun(const std::string& dir, const std::string& xml) {
  RunOptions resume;
  resume.resume = true;
  return runXml(dir, xml, resume);
}

std::string readFileBytes(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

std::string freshDirectory(const std::string& name) {
  // one folder set per working directory (ctest runs a build tree's tests in its own): two build
  // trees (worktrees) testing at the same time must not share /tmp/pssm-optimize-test-<name>
  std::error_code ec;
  const std::size_t tree = std::hash<std::string>{}(fs::current_path(ec).string()) % 1000000;
  const fs::path dir = fs::temp_directory_path() / ("pssm-optimize-test-" + std::to_string(tree) + "-" + name);
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir.string();
}

double varianceOutsideTwoModes(const std::vector<std::string>& worldFiles, Vector* modePercent) {
  const std::vector<PointMatrix> shapes = readParticleSet(worldFiles, 3);
  const Eigen::Index rows = shapes[0].size();
  Matrix Y(rows, Eigen::Index(shapes.size()));
  for (std::size_t s = 0; s < shapes.size(); ++s) Y.col(Eigen::Index(s)) = Eigen::Map<const Vector>(shapes[s].data(), rows);
  const PcaResult p = computePca(Y);
  if (modePercent) *modePercent = 100 * p.eigenvalues.head(std::min<Eigen::Index>(5, p.eigenvalues.size())) / p.totalVariance;
  return 1 - (p.eigenvalues[0] + p.eigenvalues[1]) / p.totalVariance;
}

double spacingCV(const std::vector<std::string>& localFiles) {
  double sum = 0;
  for (const auto& f : localFiles) {
    const std::vector<double> nn = nearestNeighbourDistances(readParticles(f));
    double m = 0, m2 = 0;
    for (double d : nn) m += d, m2 += d * d;
    m /= double(nn.size());
    sum += std::sqrt(std::max(0.0, m2 / double(nn.size()) - m * m)) / m;
  }
  return sum / double(localFiles.size());
}

double meanAbsDT(const std::vector<std::string>& localFiles, const std::vector<std::string>& dts) {
  double sum = 0;
  long count = 0;
  for (std::size_t s = 0; s < localFiles.size(); ++s)
    for (double v : sampleImageLinear(dts[s], readParticles(localFiles[s]))) sum += std::abs(v), ++count;
  return sum / double(count);
}

}  // namespace pssm::test
