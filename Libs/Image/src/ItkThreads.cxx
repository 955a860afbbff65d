#include "pssm/Image/ItkThreads.h"

#include <itkMultiThreaderBase.h>

namespace pssm {

ScopedItkThreads::ScopedItkThreads(int n)
    : previous_(int(itk::MultiThreaderBase::GetGlobalDefaultNumberOfThreads())) {
  itk::MultiThreaderBase::SetGlobalDefaultNumberOfThreads(itk::ThreadIdType(n > 0 ? n : 1));
}

ScopedItkThreads::~ScopedItkThreads() {
  itk::MultiThreaderBase::SetGlobalDefaultNumberOfThreads(itk::ThreadIdType(previous_));
}

}  // namespace pssm
