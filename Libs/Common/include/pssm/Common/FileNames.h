#pragma once
// Names derived from input paths, shared by every stage so that a subject is called the same in
// groom outputs, particle files and reports.
#include <string>

namespace pssm {

/// A subject's name from its input path: the file name without the directory and without its
/// image or mesh extension (.nii.gz counts as one; any other last extension is dropped too):
/// "/data/femur_01.nii.gz" -> "femur_01", "a/b.c.nrrd" -> "b.c".
std::string subjectStem(const std::string& path);

}  // namespace pssm
