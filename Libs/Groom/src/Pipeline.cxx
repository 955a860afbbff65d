#include "pssm/Common/FileNames.h"
#include "pssm/Groom/Pipeline.h"

#include <algorithm>
#include <chrono>
#include <filesystem>
#include <map>
#include <set>

#include "pssm/Common/AtomicFile.h"
#include "pssm/Common/Exceptions.h"
#include "pssm/Common/Logger.h"
#include "pssm/Common/Progress.h"
#include "pssm/Common/Threads.h"
#include "pssm/Groom/Outline.h"
#include "pssm/Groom/StepCatalog.h"
#include "pssm/IO/MeshIO.h"
#include "pssm/IO/ParticleFile.h"
#include "pssm/Image/Binary.h"
#include "pssm/Image/Geometry.h"
#include "pssm/Image/ItkThreads.h"
#include "pssm/Image/LevelSet.h"

namespace fs = std::filesystem;

namespace pssm::groom {

std::size_t GroomResult::failed() const {
  std::size_t n = 0;
  for (const auto& s : subjects) n += !s.ok;
  return n;
}

Pipeline::Pipeline() = default;
Pipeline::~Pipeline() = default;
Pipeline::Pipeline(Pipeline&&) noexcept = default;
Pipeline& Pipeline::operator=(Pipeline&&) noexcept = default;

void Pipeline::add(std::unique_ptr<Step> step) {
  if (steps_.empty() && step->name() != "binarize") steps_.push_back(makeDefaultStep("binarize"));
  steps_.push_back(std::move(step));
}

std::vector<std::string> Pipeline::stepNames() const {
  std::vector<std::string> n;
  for (const auto& s : steps_) n.push_back(s->name());
  return n;
}

void Pipeline::check() const {
  if (steps_.empty()) throw InvalidArgument("the groom pipeline has no steps");
  ImageKind kind = ImageKind::Raw;
  for (std::size_t i = 0; i < steps_.size(); ++i) {
    const Step& s = *steps_[i];
    if (!s.accepts(kind))
      throw InvalidArgument("groom step " + std::to_string(i + 1) + " '" + s.name() + "' cannot take a " +
                            kindName(kind) + (i ? " (made by step '" + steps_[i - 1]->name() + "')" : ""));
    if (s.name() == "binarize" && i != 0) throw InvalidArgument("groom step 'binarize' must come first");
    if (s.name() == "surface" && i + 1 != steps_.size())
      throw InvalidArgument("groom step 'surface' must be the last step");
    kind = s.produces(kind);
  }
}

unsigned cohortDimension(const std::vector<unsigned>& dimensions) {
  const auto twos = std::count(dimensions.begin(), dimensions.end(), 2u);
  const auto threes = std::count(dimensions.begin(), dimensions.end(), 3u);
  return twos > threes ? 2u : 3u;
}

std::string companionPath(const std::string& output, const std::string& suffix) {
  const std::string dir = fs::path(output).parent_path().string();
  const std::string base = subjectStem(output) + suffix;
  return dir.empty() ? base : (fs::path(dir) / base).string();
}

namespace {
struct Failure {
  std::string message;
  int code = 0;
};

struct PendingFile {
  std::string tmp, final;
};

std::string describe(const std::string& name, const std::string& input, const std::string& message) {
  return "subject " + name + " (" + input + "): " + message;
}

[[noreturn]] void throwFailures(const std::vector<Failure>& failures, const std::vector<std::string>& names,
                                const std::vector<std::string>& inputs, const std::string& when) {
  std::string msg;
  std::size_t n = 0;
  bool allRuntime = true;
  for (std::size_t i = 0; i < failures.size(); ++i) {
    if (failures[i].message.empty()) continue;
    ++n;
    allRuntime = allRuntime && failures[i].code == 1;
    msg += "\n" + describe(names[i], inputs[i], failures[i].message);
  }
  msg = "groom failed for " + std::to_string(n) + " of " + std::to_string(failures.size()) + " subjects " + when +
        "; nothing was written (--keep-going grooms the others)" + msg;
  if (allRuntime) throw NumericalError(msg);
  throw InvalidArgument(msg);
}

/// Volume (area), bounding box and grid of the groomed image, into the report's fields.
template <unsigned D>
void describeGroomed(SubjectState& s, SubjectResult& r) {
  const FloatImage<D>* image = s.imageOf<D>().GetPointer();
  auto ls = insideLevelSet<D>(s);
  if (s.kind == ImageKind::Binary) {
    r.outputVolume = double(countForeground<D>(image));
    for (unsigned d = 0; d < D; ++d) r.outputVolume *= image->GetSpacing()[d];
  } else {
    r.outputVolume = interiorVolume<D>(ls.GetPointer());
  }
  PhysVec<D> lo{}, hi{};
  if (boundingBoxBelow<D>(ls.GetPointer(), 0.0f, lo, hi)) {
    std::copy(lo.begin(), lo.end(), r.bboxLo.begin());
    std::copy(hi.begin(), hi.end(), r.bboxHi.begin());
  } else {
    s.warnings.push_back("the groomed shape is empty");
  }
  const ImageGrid<D> g = gridOf<D>(image);
  std::copy(g.spacing.begin(), g.spacing.end(), r.spacing.begin());
  std::copy(g.origin.begin(), g.origin.end(), r.origin.begin());
  std::copy(g.size.begin(), g.size.end(), r.size.begin());
}

/// Subject names of the inputs; a repeated name gets "#<position>".
std::vector<std::string> subjectNames(const std::vector<std::string>& inputs) {
  std::vector<std::string> names(inputs.size());
  std::map<std::string, int> seen;
  for (std::size_t i = 0; i < inputs.size(); ++i) {
    names[i] = subjectStem(inputs[i]);
    if (seen[names[i]]++) names[i] += "#" + std::to_string(i + 1);
  }
  return names;
}

void removeAll(const std::vector<std::vector<PendingFile>>& pending) {
  for (const auto& list : pending)
    for (const auto& f : list) {
      std::error_code ec;
      fs::remove(f.tmp, ec);
      forgetTemporary(f.tmp);
    }
}
}  // namespace

unsigned Pipeline::checkHeaders(const GroomJob& job, std::vector<std::pair<std::string, int>>& failures) const {
  // Every subject is a readable image of the cohort's dimension (the more common one), and every
  // step can run in that dimension.
  const std::size_t n = job.inputs.size();
  failures.resize(n);
  auto fail = [&](std::size_t i, const std::exception& e) { failures[i] = {e.what(), exitCodeFor(e)}; };
  std::vector<unsigned> dims(n, 0);
  for (std::size_t i = 0; i < n; ++i) {
    try {
      dims[i] = readImageInfo(job.inputs[i]).dimension;
    } catch (const std::exception& e) {
      fail(i, e);
    }
  }
  const unsigned dim = cohortDimension(dims);
  std::string refusal;
  for (std::size_t k = 0; k < steps_.size() && refusal.empty(); ++k) {
    const std::string why = steps_[k]->refuses(dim);
    if (!why.empty())
      refusal = "groom step " + std::to_string(k + 1) + " '" + steps_[k]->name() + "' cannot run on this " +
                std::to_string(dim) + "D image: " + why;
  }
  for (std::size_t i = 0; i < n; ++i) {
    if (!failures[i].first.empty()) continue;
    try {
      if (dims[i] != dim)
        throw InvalidArgument("image is " + std::to_string(dims[i]) + "D but this cohort is groomed in " +
                              std::to_string(dim) + "D");
      if (!refusal.empty()) throw InvalidArgument(refusal);
    } catch (const std::exception& e) {
      fail(i, e);
    }
  }
  return dim;
}

void Pipeline::checkOutputs(const GroomJob& job, const std::vector<std::string>& names) const {
  // Outputs must be distinct, must not overwrite any input or the parameter file, and must be
  // regular files where they exist: all checked before anything is read or written.
  std::set<std::string> outs;
  std::vector<FileRole> inputs;
  for (const auto& in : job.inputs) inputs.push_back({in, "image"});
  if (!job.parameterFile.empty()) inputs.push_back({job.parameterFile, "parameter file"});
  for (std::size_t i = 0; i < job.inputs.size() && i < job.outputs.size(); ++i) {
    const std::string canon = fs::weakly_canonical(fs::absolute(job.outputs[i])).string();
    if (!outs.insert(canon).second)
      throw InvalidArgument(describe(names[i], job.inputs[i], "output '" + job.outputs[i] + "' is also the output of another subject"));
  }
  std::vector<FileRole> outputs;
  for (std::size_t i = 0; i < job.inputs.size() && i < job.outputs.size(); ++i) {
    outputs.push_back({job.outputs[i], "distance transform of subject " + names[i]});
    if (job.writeTransforms)
      outputs.push_back({companionPath(job.outputs[i], ".transform.txt"), "transform of subject " + names[i]});
  }
  outputs.push_back({job.reportPath, "report"});
  outputs.push_back({job.cohortTransformFile, "transform_file"});
  ensureOutputsSafe(outputs, inputs);
}

void Pipeline::checkInputs(const GroomJob& job) const {
  check();
  checkOutputs(job, subjectNames(job.inputs));
  std::vector<std::pair<std::string, int>> failures;
  checkHeaders(job, failures);
  const std::vector<std::string> names = subjectNames(job.inputs);
  std::string msg;
  std::size_t count = 0;
  for (std::size_t i = 0; i < failures.size(); ++i)
    if (!failures[i].first.empty()) {
      ++count;
      msg += "\n" + describe(names[i], job.inputs[i], failures[i].first);
    }
  if (count)
    throw InvalidArgument("groom cannot run on " + std::to_string(count) + " of " + std::to_string(failures.size()) +
                          " subjects" + msg);
}

GroomResult Pipeline::run(const GroomJob& job) {
  check();
  const std::size_t n = job.inputs.size();
  if (n == 0) throw InvalidArgument("groom: no input subjects");
  if (job.outputs.size() != n)
    throw InvalidArgument("groom: " + std::to_string(n) + " inputs but " + std::to_string(job.outputs.size()) +
                          " outputs; give one output per input");

  GroomResult result;
  result.subjects.resize(n);
  const std::vector<std::string> names = subjectNames(job.inputs);
  for (std::size_t i = 0; i < n; ++i) {
    auto& r = result.subjects[i];
    r.name = names[i];
    r.input = job.inputs[i];
    r.output = job.outputs[i];
    if (job.writeTransforms) r.transformPath = companionPath(r.output, ".transform.txt");
  }
  checkOutputs(job, names);

  for (const auto& s : steps_) s->checkSubjects(names);

  std::vector<Failure> failures(n);
  auto alive = [&](std::size_t i) { return failures[i].message.empty(); };
  auto fail = [&](std::size_t i, const std::exception& e) { failures[i] = {e.what(), exitCodeFor(e)}; };
  auto stopIfFailed = [&](const std::string& when) {
    bool any = false;
    for (std::size_t i = 0; i < n; ++i) any = any || !alive(i);
    if (any && !job.keepGoing) throwFailures(failures, names, job.inputs, when);
  };

  std::vector<std::pair<std::string, int>> headerFailures;
  const unsigned dim = checkHeaders(job, headerFailures);
  for (std::size_t i = 0; i < n; ++i)
    if (!headerFailures[i].first.empty()) failures[i] = {headerFailures[i].first, headerFailures[i].second};
  stopIfFailed("while reading headers");

  const int threads = threadCount();
  ScopedItkThreads itkThreads(threads > 1 && n > 1 ? 1 : threads);
  auto runUpTo = [&](std::size_t i, std::size_t upto) {
    SubjectState s;
    s.index = i;
    s.name = names[i];
    s.dimension = dim;
    if (dim == 2) s.image2 = readImage<2>(job.inputs[i]);
    else s.image = readImage<3>(job.inputs[i]);
    for (std::size_t k = 0; k < upto; ++k) {
      const auto t0 = std::chrono::steady_clock::now();
      steps_[k]->apply(s);
      if (Logger::instance().enabled(LogLevel::Debug))
        log::debug("subject " + s.name + ": " + steps_[k]->name() + " " +
                   std::to_string(std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count()) + " s");
    }
    return s;
  };

  // Summarizing passes, one per cohort step; the first also validates every subject. Without
  // cohort steps, a validation pass runs the first step (label selection) on everyone.
  std::vector<std::size_t> cohortSteps;
  for (std::size_t k = 0; k < steps_.size(); ++k)
    if (steps_[k]->needsCohort()) cohortSteps.push_back(k);
  const bool validationPass = cohortSteps.empty() || cohortSteps.front() > 1;
  if (validationPass) {
    Progress progress("groom: validate", n);
#pragma omp parallel for schedule(dynamic, 1) num_threads(threads)
    for (long i = 0; i < long(n); ++i) {
      try {
        runUpTo(std::size_t(i), 1);
      } catch (const std::exception& e) {
        fail(std::size_t(i), e);
      }
      progress.increment();
    }
    progress.finish();
    stopIfFailed("while validating inputs");
  }
  for (std::size_t c : cohortSteps) {
    std::vector<CohortSummary> sums(n);
    Progress progress("groom: " + steps_[c]->name() + " (cohort pass)", n);
#pragma omp parallel for schedule(dynamic, 1) num_threads(threads)
    for (long i = 0; i < long(n); ++i) {
      if (!alive(std::size_t(i))) continue;
      try {
        SubjectState s = runUpTo(std::size_t(i), c);
        sums[std::size_t(i)] = steps_[c]->summarize(s);
      } catch (const std::exception& e) {
        fail(std::size_t(i), e);
      }
      progress.increment();
    }
    progress.finish();
    stopIfFailed("before step '" + steps_[c]->name() + "'");
    std::vector<CohortSummary> kept;
    std::vector<std::string> keptNames;
    for (std::size_t i = 0; i < n; ++i)
      if (alive(i)) {
        kept.push_back(std::move(sums[i]));
        keptNames.push_back(names[i]);
      }
    steps_[c]->prepare(kept, keptNames);
  }

  // Final pass: groom and write everything under temporary names.
  std::vector<std::vector<PendingFile>> pending(n);
  {
    Progress progress("groom", n);
#pragma omp parallel for schedule(dynamic, 1) num_threads(threads)
    for (long li = 0; li < long(n); ++li) {
      const std::size_t i = std::size_t(li);
      if (!alive(i)) continue;
      auto& r = result.subjects[i];
      try {
        SubjectState s = runUpTo(i, steps_.size());
        auto stage = [&](const std::string& final) {
          pending[i].push_back({temporarySibling(final), final});
          return pending[i].back().tmp;
        };
        if (dim == 2) writeImage<2>(stage(r.output), s.image2.GetPointer());
        else writeImage<3>(stage(r.output), s.image.GetPointer());
        if (!r.transformPath.empty()) writeTransformText(stage(r.transformPath), s.toOriginal);
        if (s.hasMesh) {
          r.meshPath = companionPath(r.output, s.meshExtension);
          writeMesh(stage(r.meshPath), s.mesh);
        }
        if (s.hasOutline) {
          r.meshPath = companionPath(r.output, s.meshExtension);
          writeOutline(stage(r.meshPath), s.outline);
        }
        if (s.hasAlignment) {
          r.alignmentPath = companionPath(r.output, ".alignment.txt");
          writeTransformText(stage(r.alignmentPath), s.alignment);
        }
        r.inputVolume = s.inputVolume;
        r.dimension = dim;
        if (dim == 2) describeGroomed<2>(s, r);
        else describeGroomed<3>(s, r);
        r.toOriginal = s.toOriginal;
        r.warnings = s.warnings;
        r.ok = true;
      } catch (const std::exception& e) {
        fail(i, e);
      }
      progress.increment();
    }
    progress.finish();
  }
  bool anyFailed = false;
  for (std::size_t i = 0; i < n; ++i) anyFailed = anyFailed || !alive(i);
  if (anyFailed && !job.keepGoing) {
    removeAll(pending);
    throwFailures(failures, names, job.inputs, "while grooming");
  }
  for (std::size_t i = 0; i < n; ++i) {
    auto& r = result.subjects[i];
    if (!alive(i)) {
      r.ok = false;
      r.error = failures[i].message;
      r.errorCode = failures[i].code;
      for (const auto& f : pending[i]) {
        std::error_code ec;
        fs::remove(f.tmp, ec);
        forgetTemporary(f.tmp);
      }
      log::error(describe(names[i], job.inputs[i], failures[i].message));
      continue;
    }
    for (const auto& f : pending[i]) {
      std::error_code ec;
      fs::rename(f.tmp, f.final, ec);
      if (ec) throw IOError("cannot rename temporary file to '" + f.final + "': " + ec.message());
      forgetTemporary(f.tmp);
    }
    for (const auto& w : r.warnings) log::warning("subject " + r.name + ": " + w);
  }
  if (!job.reportPath.empty()) writeGroomReport(job.reportPath, result);
  if (!job.cohortTransformFile.empty()) {
    if (anyFailed) {
      log::warning("transform file " + job.cohortTransformFile + " not written: some subjects failed");
    } else {
      std::vector<Matrix4> all;
      for (const auto& r : result.subjects) all.push_back(r.toOriginal);
      writeTransformFile(job.cohortTransformFile, all);
    }
  }
  return result;
}

}  // namespace pssm::groom
