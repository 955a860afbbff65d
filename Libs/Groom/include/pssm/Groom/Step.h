#pragma once
// One grooming step and the per-subject state it transforms. Steps are small: each has its own
// parameter table (StepCatalog.h), checks which kind of image it accepts when the pipeline is built,
// and applies itself to one subject at a time. Steps that need the whole cohort (common crop box,
// finest spacing, alignment reference) first summarize every subject, then prepare() once.
// A cohort is groomed in 2D or in 3D (the dimension of its images); every step runs in both unless
// refuses() names why it cannot run in that dimension.
#include <cstddef>
#include <string>
#include <vector>

#include "pssm/Common/TriangleMesh.h"
#include "pssm/Common/Types.h"
#include "pssm/Groom/Outline.h"
#include "pssm/IO/ImageIO.h"

namespace pssm::groom {

/// What the current image holds. Raw: the input as read; Binary: 0/1; LevelSet: a smooth function,
/// negative inside, zero on the surface (antialias output, voxel units); Distance: signed distance in
/// physical units, negative inside.
enum class ImageKind { Raw, Binary, LevelSet, Distance };
const char* kindName(ImageKind k);

struct SubjectState {
  std::size_t index = 0;
  std::string name;
  unsigned dimension = 3;        ///< 2 or 3: which of image2 / image holds the current image
  FloatImage3::Pointer image;    ///< the current image of a 3D cohort
  FloatImage2::Pointer image2;   ///< the current image of a 2D cohort
  ImageKind kind = ImageKind::Raw;
  /// Maps a point of the current (groomed) physical space to the input image's physical space.
  /// 2D cohorts use the same 4x4 form: z row and column are the identity, a point is [x y 0 1].
  Matrix4 toOriginal = Matrix4::Identity();
  /// A computed alignment not applied to the image (groomed -> aligned), when hasAlignment.
  Matrix4 alignment = Matrix4::Identity();
  bool hasAlignment = false;
  bool hasMesh = false;
  TriangleMesh mesh;
  std::string meshExtension;  ///< e.g. ".vtk", set by the surface step
  bool hasOutline = false;    ///< 2D: the surface step made `outline` (written with meshExtension)
  Outline outline;
  double inputVolume = 0;  ///< segmentation volume after label selection (physical units^3)
  std::vector<std::string> warnings;

  template <unsigned D>
  typename FloatImage<D>::Pointer& imageOf() {
    if constexpr (D == 2) return image2;
    else return image;
  }
  template <unsigned D>
  const typename FloatImage<D>::Pointer& imageOf() const {
    if constexpr (D == 2) return image2;
    else return image;
  }
};

/// What a cohort step learns from one subject (small: numbers and at most a decimated mesh or outline).
struct CohortSummary {
  std::vector<double> numbers;
  TriangleMesh mesh;
  Outline outline;  ///< 2D: the outline (in place of the mesh)
  unsigned dimension = 3;  ///< of the subject it summarizes
};

class Step {
public:
  virtual ~Step() = default;
  virtual std::string name() const = 0;
  virtual bool accepts(ImageKind k) const = 0;
  virtual ImageKind produces(ImageKind in) const { return in; }
  virtual bool needsCohort() const { return false; }
  /// Why this step, with its parameters, cannot run on images of `dimension` (2 or 3); empty when it can.
  virtual std::string refuses(unsigned dimension) const { return {}; }
  virtual CohortSummary summarize(const SubjectState& s) const { return {}; }
  /// Called once with the summaries of every subject still in the cohort (same order as `names`).
  virtual void prepare(const std::vector<CohortSummary>& summaries, const std::vector<std::string>& names) {}
  /// Called once before any work with every subject's name; throws InvalidArgument when the step's
  /// parameters name a subject that is not in the cohort.
  virtual void checkSubjects(const std::vector<std::string>& names) const {}
  /// Thread-safe: called concurrently for different subjects.
  virtual void apply(SubjectState& s) const = 0;
};

/// Value below which a voxel counts as inside for `kind` (binaries hold 1 inside).
bool insideIsBelow(ImageKind kind);
/// The current image as a negative-inside level set (binaries: 0.5 - b; others: the image itself).
template <unsigned D>
typename FloatImage<D>::Pointer insideLevelSet(const SubjectState& s);

}  // namespace pssm::groom
