// pssm-initialize params.xml: the split initialization only.
#include "OptimizeTool.h"

int main(int argc, char** argv) {
  return pssm::tool::optimizeToolMain(argc, argv, "pssm-initialize",
                                      "Initialize particles by hierarchical splitting (no optimization phase).",
                                      /*initializeOnly=*/true);
}
