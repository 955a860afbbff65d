pssm_add_gtest(NAME pssmGenerateTests
  SOURCES GenerateTest.cxx GeometryTest.cxx FingersTest.cxx
  LIBS ParticleSSM::Generate ParticleSSM::IO
  LABEL unit)
pssm_add_gtest(NAME pssmGenerateCliTests
  SOURCES GenerateCliTest.cxx
  LIBS ParticleSSM::IO ParticleSSM::ImageIO ParticleSSM::MeshIO
  LABEL integration)
add_dependencies(pssmGenerateCliTests pssm-generate)
