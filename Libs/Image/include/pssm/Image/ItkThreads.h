#pragma once
// While alive, ITK filters use `n` threads each (restores the previous default afterwards). Used when
// subjects are processed in parallel, so that per-subject filters do not oversubscribe the cores.
namespace pssm {

class ScopedItkThreads {
public:
  explicit ScopedItkThreads(int n);
  ~ScopedItkThreads();
  ScopedItkThreads(const ScopedItkThreads&) = delete;
  ScopedItkThreads& operator=(const ScopedItkThreads&) = delete;

private:
  int previous_;
};

}  // namespace pssm
