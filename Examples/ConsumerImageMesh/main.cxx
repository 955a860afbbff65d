// Round-trips a small image through ParticleSSM::ImageIO (itk::Image in its interface) and a
// mesh with a point-data array through ParticleSSM::MeshIO (TriangleMesh in, TriangleMesh out;
// VTK stays inside the library). Exit code 0 when both read back, 1 otherwise.
#include <filesystem>
#include <iostream>

#include "pssm/Common/Exceptions.h"
#include "pssm/Common/Version.h"
#include "pssm/IO/ImageIO.h"
#include "pssm/IO/MeshIO.h"

int main(int argc, char** argv) {
  if (argc != 2) {
    std::cerr << "usage: consumer-image-mesh <work-folder>\n";
    return 2;
  }
  const std::filesystem::path dir = argv[1];
  try {
    auto image = pssm::FloatImage3::New();
    pssm::FloatImage3::SizeType size = {{4, 3, 2}};
    image->SetRegions(size);
    image->Allocate();
    image->FillBuffer(1.5f);
    const double spacing[3] = {0.5, 1.0, 2.0};
    image->SetSpacing(spacing);
    pssm::writeImage<3>((dir / "block.nrrd").string(), image);
    auto read = pssm::readImage<3>((dir / "block.nrrd").string());
    if (read->GetSpacing()[2] != 2.0 || read->GetPixel({{3, 2, 1}}) != 1.5f) {
      std::cerr << "consumer-image-mesh: image did not read back\n";
      return 1;
    }

    pssm::TriangleMesh tetra;
    tetra.V.resize(4, 3);
    tetra.V << 0, 0, 0, 1.0 / 3.0, 0, 0, 0, 1, 0, 0, 0, 1;
    tetra.F.resize(4, 3);
    tetra.F << 0, 2, 1, 0, 1, 3, 0, 3, 2, 1, 2, 3;
    tetra.pointData["distance"] = Eigen::MatrixXd::Constant(4, 1, 0.25);
    pssm::writeMesh((dir / "tetra.vtk").string(), tetra);
    const pssm::TriangleMesh back = pssm::readMesh((dir / "tetra.vtk").string());
    if (back.numFaces() != 4 || back.V != tetra.V || back.pointData.count("distance") != 1 ||
        back.pointData.at("distance")(3, 0) != 0.25) {
      std::cerr << "consumer-image-mesh: mesh did not read back\n";
      return 1;
    }
    std::cout << "consumer-image-mesh: ParticleSSM " << PSSM_VERSION_STRING
              << ": image and mesh read back identically\n";
    return 0;
  } catch (const std::exception& e) {
    std::cerr << "consumer-image-mesh: error: " << e.what() << "\n";
    return pssm::exitCodeFor(e);
  }
}
