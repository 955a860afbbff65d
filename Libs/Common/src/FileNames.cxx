#include "pssm/Common/FileNames.h"

#include <filesystem>

namespace pssm {

std::string subjectStem(const std::string& path) {
  const std::string name = std::filesystem::path(path).filename().string();
  for (const std::string e : {".nii.gz", ".vtk.gz"})  // the two-part extensions
    if (name.size() > e.size() && name.compare(name.size() - e.size(), e.size(), e) == 0)
      return name.substr(0, name.size() - e.size());
  return std::filesystem::path(name).stem().string();
}

}  // namespace pssm
