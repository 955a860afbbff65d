#include "pssm/Common/AtomicFile.h"

#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <csignal>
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

// Issue 15: the one output check every tool runs before any work.
TEST(AtomicFile, OutputsSafeRefusesAnOutputThatIsAnInputByAnyName) {
  TempDir dir;
  dir.write("in.nrrd", "x");
  std::filesystem::create_directories(dir.file("sub"));
  std::filesystem::create_hard_link(dir.file("in.nrrd"), dir.file("hard.nrrd"));
  std::filesystem::create_symlink(dir.file("sub"), dir.file("link"));
  dir.write("sub/p.xml", "<a>1</a>");
  const std::vector<FileRole> inputs{{dir.file("in.nrrd"), "tag <inputs>"}, {dir.file("sub/p.xml"), "parameter file"}};
  auto message = [&](const std::string& out) {
    try {
      ensureOutputsSafe({{out, "--report"}}, inputs);
    } catch (const InvalidArgument& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  EXPECT_EQ(message(dir.file("hard.nrrd")), "output --report '" + dir.file("hard.nrrd") +
                                                "' would overwrite input tag <inputs> '" + dir.file("in.nrrd") + "'");
  EXPECT_EQ(message(dir.file("link/p.xml")), "output --report '" + dir.file("link/p.xml") +
                                                 "' would overwrite input parameter file '" + dir.file("sub/p.xml") + "'");
  EXPECT_NE(message(dir.file("sub/../in.nrrd")), "");
  EXPECT_EQ(message(dir.file("out.csv")), "");  // a new file
  EXPECT_EQ(message(""), "");                    // no output
  EXPECT_EQ(readAll(dir.file("in.nrrd")), "x");
}

TEST(AtomicFile, OutputsSafeRefusesOutputsThatAreNotRegularFiles) {
  TempDir dir;
  std::filesystem::create_directories(dir.file("d"));
  ASSERT_EQ(::mkfifo(dir.file("fifo").c_str(), 0600), 0);
  EXPECT_THROW(ensureOutputsSafe({{dir.file("d"), "transform"}}, {}), InvalidArgument);
  try {
    ensureOutputsSafe({{dir.file("fifo"), "--csv"}}, {});
    ADD_FAILURE();
  } catch (const InvalidArgument& e) {
    EXPECT_EQ(std::string(e.what()), "output --csv '" + dir.file("fifo") +
                                         "' exists and is not a regular file (a FIFO); it would be replaced");
  }
  // a character device (never written: the check runs before anything)
  try {
    ensureOutputsSafe({{"/dev/null", "--csv"}}, {});
    ADD_FAILURE();
  } catch (const InvalidArgument& e) {
    EXPECT_NE(std::string(e.what()).find("(a character device)"), std::string::npos) << e.what();
  }
  // two outputs naming one file
  EXPECT_THROW(ensureOutputsSafe({{dir.file("a.txt"), "x"}, {dir.file("./a.txt"), "y"}}, {}), InvalidArgument);
}

TEST(AtomicFile, OutputDirectoryHoldingAnInputIsRefused) {
  TempDir dir;
  std::filesystem::create_directories(dir.file("sub"));
  dir.write("sub/x.particles", "1 2 3\n");
  const std::vector<FileRole> inputs{{dir.file("sub/x.particles"), "tag <point_files>"}};
  EXPECT_THROW(ensureOutputDirectorySafe({dir.file("sub"), "output_dir"}, inputs), InvalidArgument);
  EXPECT_THROW(ensureOutputDirectorySafe({dir.path(), "output_dir"}, inputs), InvalidArgument);
  EXPECT_NO_THROW(ensureOutputDirectorySafe({dir.file("out"), "output_dir"}, inputs));
  EXPECT_NO_THROW(ensureOutputDirectorySafe({dir.file("su"), "output_dir"}, inputs));  // a prefix of the name only
  EXPECT_THROW(ensureOutputDirectorySafe({dir.file("sub/x.particles"), "output_dir"}, {}), InvalidArgument);
}

// SIGINT/SIGTERM while a temporary is being written: the handler removes it and the process
// dies of the signal (checked in a child process).
TEST(AtomicFile, SignalRemovesTheTemporaryBeingWritten) {
  for (int sig : {SIGINT, SIGTERM}) {
    TempDir dir;
    dir.write("out.txt", "old");
    const pid_t child = ::fork();
    ASSERT_GE(child, 0);
    if (child == 0) {
      installTemporaryCleanup();
      writeFileAtomically(dir.file("out.txt"), [&](std::ostream& o) {
        o << "half" << std::flush;
        ::raise(sig);
      });
      ::_exit(0);  // not reached
    }
    int status = 0;
    ASSERT_EQ(::waitpid(child, &status, 0), child);
    EXPECT_TRUE(WIFSIGNALED(status)) << status;
    if (WIFSIGNALED(status)) {
      EXPECT_EQ(WTERMSIG(status), sig);
    }
    EXPECT_EQ(dir.entries(), std::vector<std::string>{"out.txt"});  // no temporary left
    EXPECT_EQ(readAll(dir.file("out.txt")), "old");
  }
}

}  // namespace pssm
