#include "pssm/Common/AtomicFile.h"

#include <filesystem>
#include <fstream>
#include <locale>

#include <gtest/gtest.h>

#include "TempDir.h"
#include "pssm/Common/Exceptions.h"

namespace pssm {

using test::readAll;
using test::TempDir;

TEST(AtomicFile, WritesAndLeavesNoTemporary) {
  TempDir dir;
  writeFileAtomically(dir.file("out.txt"), [](std::ostream& o) { o << "hello\n"; });
  EXPECT_EQ(readAll(dir.file("out.txt")), "hello\n");
  EXPECT_EQ(dir.entries(), std::vector<std::string>{"out.txt"});
}

TEST(AtomicFile, ReplacesAnExistingFile) {
  TempDir dir;
  dir.write("out.txt", "old");
  writeFileAtomically(dir.file("out.txt"), [](std::ostream& o) { o << "new"; });
  EXPECT_EQ(readAll(dir.file("out.txt")), "new");
  EXPECT_EQ(dir.entries(), std::vector<std::string>{"out.txt"});
}

TEST(AtomicFile, ThrowingWriterKeepsOldFileAndRemovesTemporary) {
  TempDir dir;
  dir.write("out.txt", "old content");
  EXPECT_THROW(writeFileAtomically(dir.file("out.txt"),
                                   [](std::ostream& o) {
                                     o << "half of the new con";
                                     throw NumericalError("diverged");
                                   }),
               NumericalError);
  EXPECT_EQ(readAll(dir.file("out.txt")), "old content");
  EXPECT_EQ(dir.entries(), std::vector<std::string>{"out.txt"});
}

TEST(AtomicFile, ThrowingWriterCreatesNothingWhenNoOldFile) {
  TempDir dir;
  EXPECT_THROW(writeFileAtomically(dir.file("out.txt"), [](std::ostream&) { throw IOError("x"); }), IOError);
  EXPECT_TRUE(dir.entries().empty());
}

TEST(AtomicFile, BinaryModeKeepsBytes) {
  TempDir dir;
  const std::string bytes("a\0b\r\n\xff", 6);
  writeFileAtomically(dir.file("b.bin"), [&](std::ostream& o) { o.write(bytes.data(), bytes.size()); }, true);
  EXPECT_EQ(readAll(dir.file("b.bin")), bytes);
}

TEST(AtomicFile, CreatesMissingParentFolders) {
  TempDir dir;
  writeFileAtomically(dir.file("a/b/c.txt"), [](std::ostream& o) { o << "x"; });
  EXPECT_EQ(readAll(dir.file("a/b/c.txt")), "x");
}

TEST(AtomicFile, NumbersIgnoreTheGlobalLocale) {
  // A locale that groups thousands with '.' and uses ',' as decimal point, as de_DE does.
  struct GermanNumbers : std::numpunct<char> {
    char do_decimal_point() const override { return ','; }
    char do_thousands_sep() const override { return '.'; }
    std::string do_grouping() const override { return "\3"; }
  };
  TempDir dir;
  std::locale previous = std::locale::global(std::locale(std::locale::classic(), new GermanNumbers));
  writeFileAtomically(dir.file("n.txt"), [](std::ostream& o) { o << 1234567 << " " << 0.5; });
  std::locale::global(previous);
  EXPECT_EQ(readAll(dir.file("n.txt")), "1234567 0.5");
}

TEST(AtomicFile, ViaTemporaryKeepsExtensionAndRenames) {
  TempDir dir;
  std::string seen;
  writeViaTemporary(dir.file("img.nii.gz"), [&](const std::string& tmp) {
    seen = tmp;
    std::ofstream(tmp) << "data";
  });
  EXPECT_EQ(seen.substr(seen.size() - 7), ".nii.gz");
  EXPECT_NE(seen, dir.file("img.nii.gz"));
  EXPECT_EQ(std::filesystem::path(seen).parent_path(), std::filesystem::path(dir.path()));
  EXPECT_EQ(readAll(dir.file("img.nii.gz")), "data");
  EXPECT_EQ(dir.entries(), std::vector<std::string>{"img.nii.gz"});
}

TEST(AtomicFile, ViaTemporaryThrowingWriterKeepsOldFile) {
  TempDir dir;
  dir.write("m.vtk", "old");
  EXPECT_THROW(writeViaTemporary(dir.file("m.vtk"),
                                 [](const std::string& tmp) {
                                   std::ofstream(tmp) << "partial";
                                   throw IOError("disk full");
                                 }),
               IOError);
  EXPECT_EQ(readAll(dir.file("m.vtk")), "old");
  EXPECT_EQ(dir.entries(), std::vector<std::string>{"m.vtk"});
}

TEST(AtomicFile, ViaTemporaryWriterThatWritesNothingIsAnError) {
  TempDir dir;
  EXPECT_THROW(writeViaTemporary(dir.file("m.vtk"), [](const std::string&) {}), IOError);
  EXPECT_TRUE(dir.entries().empty());
}

TEST(AtomicFile, TemporarySiblingsAreDistinctAndHidden) {
  std::string a = temporarySibling("/x/y/shape.particles"), b = temporarySibling("/x/y/shape.particles");
  EXPECT_NE(a, b);
  EXPECT_EQ(std::filesystem::path(a).parent_path(), "/x/y");
  EXPECT_EQ(std::filesystem::path(a).filename().string().front(), '.');
  EXPECT_EQ(std::filesystem::path(a).extension(), ".particles");
}

TEST(AtomicFile, RefusesToOverwriteInput) {
  TempDir dir;
  dir.write("in.nrrd", "x");
  std::filesystem::create_directories(dir.file("sub"));
  EXPECT_THROW(ensureNotOverwritingInput(dir.file("sub/../in.nrrd"), dir.file("in.nrrd")), InvalidArgument);
  EXPECT_THROW(ensureNotOverwritingInput(dir.file("in.nrrd"), dir.file("./in.nrrd")), InvalidArgument);
  EXPECT_NO_THROW(ensureNotOverwritingInput(dir.file("out.nrrd"), dir.file("in.nrrd")));
}

}  // namespace pssm
