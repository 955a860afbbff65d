#include "pssm/Common/AtomicFile.h"

#include <unistd.h>

#include <atomic>
#include <filesystem>
#include <fstream>
#include <locale>

#include "pssm/Common/Exceptions.h"

namespace fs = std::filesystem;

namespace pssm {

static std::atomic<unsigned> g_counter{0};

std::string temporarySibling(const std::string& path) {
  fs::path p(path);
  std::string ext = p.extension().string();
  std::string stem = p.stem().string();
  // keep double extensions such as .nii.gz recognisable
  if (ext == ".gz") {
    fs::path inner(stem);
    ext = inner.extension().string() + ext;
    stem = inner.stem().string();
  }
  std::string name = "." + stem + ".tmp" + std::to_string(::getpid()) + "_" + std::to_string(g_counter++) + ext;
  return (p.parent_path() / name).string();
}

static void ensureParent(const std::string& path) {
  fs::path parent = fs::path(path).parent_path();
  if (!parent.empty()) {
    std::error_code ec;
    fs::create_directories(parent, ec);
    if (ec) throw IOError("cannot create directory '" + parent.string() + "': " + ec.message());
  }
}

static void commit(const std::string& tmp, const std::string& path) {
  std::error_code ec;
  fs::rename(tmp, path, ec);
  if (ec) {
    fs::remove(tmp, ec);
    throw IOError("cannot rename temporary file to '" + path + "'");
  }
}

void writeFileAtomically(const std::string& path, const std::function<void(std::ostream&)>& writer, bool binary) {
  ensureParent(path);
  const std::string tmp = temporarySibling(path);
  try {
    std::ofstream out(tmp, binary ? std::ios::binary : std::ios::out);
    if (!out) throw IOError("cannot open '" + path + "' for writing");
    out.imbue(std::locale::classic());  // numbers never depend on the user's locale
    writer(out);
    out.flush();
    if (!out) throw IOError("write failed for '" + path + "'");
  } catch (...) {
    std::error_code ec;
    fs::remove(tmp, ec);
    throw;
  }
  commit(tmp, path);
}

void writeViaTemporary(const std::string& path, const std::function<void(const std::string&)>& writer) {
  ensureParent(path);
  const std::string tmp = temporarySibling(path);
  try {
    writer(tmp);
  } catch (...) {
    std::error_code ec;
    fs::remove(tmp, ec);
    throw;
  }
  if (!fs::exists(tmp)) throw IOError("writer produced no file for '" + path + "'");
  commit(tmp, path);
}

void ensureNotOverwritingInput(const std::string& output, const std::string& input) {
  std::error_code ec;
  fs::path a = fs::weakly_canonical(fs::absolute(output), ec);
  fs::path b = fs::weakly_canonical(fs::absolute(input), ec);
  if (a == b) throw InvalidArgument("output '" + output + "' would overwrite input '" + input + "'");
}

}  // namespace pssm
