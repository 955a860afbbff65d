#pragma once
// The grooming pipeline: an ordered list of steps run over a cohort of subjects, in parallel over
// subjects, holding one image per thread. Cohort steps (crop, resample to the finest spacing, align)
// get one summarizing pass each before the final pass; subjects are recomputed instead of being kept.
// Nothing is written until every subject has been groomed: outputs go to temporary names and are
// renamed at the end, or removed when a subject failed (unless keepGoing).
#include <array>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "pssm/Common/Types.h"
#include "pssm/Groom/Step.h"

namespace pssm::groom {

struct GroomJob {
  std::vector<std::string> inputs, outputs;  ///< same length; outputs are the distance transforms
  std::string reportPath;                    ///< cohort CSV report ("" = none)
  std::string cohortTransformFile;           ///< all groomed->original transforms, reference binary format ("" = none)
  bool keepGoing = false;                    ///< groom the other subjects when one fails
  bool writeTransforms = true;               ///< <output base>.transform.txt per subject
  std::string parameterFile;                 ///< the groom file: no output may overwrite it ("" = none)
};

struct SubjectResult {
  std::string name, input, output, transformPath, meshPath, alignmentPath;
  unsigned dimension = 3;  ///< 2D cohorts fill the first two entries of spacing, origin, bbox and size
  bool ok = false;
  std::string error;
  int errorCode = 0;
  double inputVolume = 0, outputVolume = 0;
  std::array<double, 3> spacing{}, origin{}, bboxLo{}, bboxHi{};
  std::array<std::size_t, 3> size{};
  Matrix4 toOriginal = Matrix4::Identity();
  std::vector<std::string> warnings;
};

struct GroomResult {
  std::vector<SubjectResult> subjects;
  std::size_t failed() const;
};

class Pipeline {
public:
  Pipeline();
  ~Pipeline();
  Pipeline(Pipeline&&) noexcept;
  Pipeline& operator=(Pipeline&&) noexcept;

  /// Append a step. A pipeline not starting with binarize gets a default one in front.
  void add(std::unique_ptr<Step> step);
  std::vector<std::string> stepNames() const;
  /// Check that every step accepts what its predecessor produces; throws InvalidArgument naming
  /// the step and its position.
  void check() const;
  /// What run() checks before any work, without grooming: check(), every input's header is readable
  /// and of the cohort's dimension, and every step can run in that dimension. Throws InvalidArgument
  /// listing each failing subject as `subject NAME (path): message`.
  void checkInputs(const GroomJob& job) const;
  GroomResult run(const GroomJob& job);

private:
  /// Fills failures[i] (message, exit code; empty message = fine) and returns the cohort's dimension.
  void checkOutputs(const GroomJob& job, const std::vector<std::string>& names) const;
  unsigned checkHeaders(const GroomJob& job, std::vector<std::pair<std::string, int>>& failures) const;

  std::vector<std::unique_ptr<Step>> steps_;
};

/// Dimension a cohort is groomed in, from the dimensions of its images: the more common one, 3 on
/// a tie (the images of the other dimension are then reported as the odd ones).
unsigned cohortDimension(const std::vector<unsigned>& dimensions);
/// `output` without its image extension, plus `suffix` (".transform.txt", ".vtk", ...).
std::string companionPath(const std::string& output, const std::string& suffix);
/// Cohort report as CSV (one row per subject).
void writeGroomReport(const std::string& path, const GroomResult& result);

}  // namespace pssm::groom
