// pssm-optimize params.xml: initialize (split) if needed, then optimize correspondences.
#include "OptimizeTool.h"

int main(int argc, char** argv) {
  return pssm::tool::optimizeToolMain(argc, argv, "pssm-optimize",
                                      "Place corresponding particles on distance transforms: split initialization "
                                      "(unless point_files), adaptivity, then ensemble-entropy optimization.",
                                      /*initializeOnly=*/false);
}
