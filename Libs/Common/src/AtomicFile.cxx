#include "pssm/Common/AtomicFile.h"

#include <sys/stat.h>
#include <unistd.h>

#include <array>
#include <atomic>
#include <csignal>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <algorithm>
#include <fstream>
#include <locale>

#include "pssm/Common/Exceptions.h"

namespace fs = std::filesystem;

namespace pssm {

static std::atomic<unsigned> g_counter{0};

// ---- temporaries removed on a signal --------------------------------------------------------
// A fixed table of C strings, so that the signal handler only reads pointers and calls unlink
// (async-signal-safe). A slot is claimed with a compare-and-swap; a name's memory is released
// only after its slot has been cleared.
namespace {
constexpr std::size_t kTemporarySlots = 4096;
std::array<std::atomic<char*>, kTemporarySlots> g_temporaries{};

void registerTemporary(const std::string& path) {
  char* copy = ::strdup(path.c_str());
  if (!copy) return;
  for (auto& slot : g_temporaries) {
    char* expected = nullptr;
    if (slot.compare_exchange_strong(expected, copy)) return;
  }
  std::free(copy);  // table full: this one is not removed on a signal
}

extern "C" void removeTemporariesAndDie(int sig) {
  for (auto& slot : g_temporaries)
    if (char* p = slot.load()) ::unlink(p);
  std::signal(sig, SIG_DFL);
  std::raise(sig);
}
}  // namespace

void forgetTemporary(const std::string& tmp) {
  for (auto& slot : g_temporaries) {
    char* p = slot.load();
    if (p && tmp == p) {
      char* expected = p;
      if (slot.compare_exchange_strong(expected, nullptr)) {
        std::free(p);
        return;
      }
    }
  }
}

void installTemporaryCleanup() {
  for (int sig : {SIGINT, SIGTERM, SIGHUP}) {
    struct sigaction sa;
    std::memset(&sa, 0, sizeof sa);
    sa.sa_handler = removeTemporariesAndDie;
    sigemptyset(&sa.sa_mask);
    ::sigaction(sig, &sa, nullptr);
  }
}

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
  std::string tmp = (p.parent_path() / name).string();
  registerTemporary(tmp);
  return tmp;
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
    forgetTemporary(tmp);
    throw IOError("cannot rename temporary file to '" + path + "'");
  }
  forgetTemporary(tmp);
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
    forgetTemporary(tmp);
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
    forgetTemporary(tmp);
    throw;
  }
  if (!fs::exists(tmp)) {
    forgetTemporary(tmp);
    throw IOError("writer produced no file for '" + path + "'");
  }
  commit(tmp, path);
}

namespace {

// The path with symbolic links and ".", ".." resolved as far as it exists.
fs::path resolved(const std::string& p) {
  std::error_code ec;
  fs::path a = fs::weakly_canonical(fs::absolute(p), ec);
  return ec ? fs::absolute(p).lexically_normal() : a;
}

bool sameFile(const std::string& a, const std::string& b) {
  struct stat sa, sb;
  if (::stat(a.c_str(), &sa) == 0 && ::stat(b.c_str(), &sb) == 0)
    return sa.st_dev == sb.st_dev && sa.st_ino == sb.st_ino;
  return resolved(a) == resolved(b);
}

std::string named(const FileRole& f) { return f.role.empty() ? "'" + f.path + "'" : f.role + " '" + f.path + "'"; }

}  // namespace

void ensureOutputsSafe(const std::vector<FileRole>& outputs, const std::vector<FileRole>& inputs) {
  for (std::size_t i = 0; i < outputs.size(); ++i) {
    const FileRole& out = outputs[i];
    if (out.path.empty()) continue;
    for (const auto& in : inputs)
      if (!in.path.empty() && sameFile(out.path, in.path))
        throw InvalidArgument("output " + named(out) + " would overwrite input " + named(in));
    for (std::size_t j = 0; j < i; ++j)
      if (!outputs[j].path.empty() && sameFile(out.path, outputs[j].path))
        throw InvalidArgument("output " + named(out) + " is the same file as output " + named(outputs[j]));
    struct stat st;
    if (::stat(out.path.c_str(), &st) == 0 && !S_ISREG(st.st_mode))
      throw InvalidArgument("output " + named(out) + " exists and is not a regular file (" +
                            (S_ISDIR(st.st_mode)   ? "a directory"
                             : S_ISCHR(st.st_mode) ? "a character device"
                             : S_ISBLK(st.st_mode) ? "a block device"
                             : S_ISFIFO(st.st_mode) ? "a FIFO"
                                                    : "a special file") +
                            "); it would be replaced");
  }
}

void ensureOutputDirectorySafe(const FileRole& dir, const std::vector<FileRole>& inputs) {
  if (dir.path.empty()) return;
  std::error_code ec;
  if (fs::exists(dir.path, ec) && !fs::is_directory(dir.path, ec))
    throw InvalidArgument("output directory " + named(dir) + " exists and is not a directory");
  const fs::path d = resolved(dir.path);
  for (const auto& in : inputs) {
    if (in.path.empty()) continue;
    const fs::path p = resolved(in.path);
    auto mismatch = std::mismatch(d.begin(), d.end(), p.begin(), p.end());
    if (mismatch.first == d.end() && mismatch.second != p.end())
      throw InvalidArgument("output directory " + named(dir) + " holds input " + named(in) +
                            ": its outputs could overwrite it; choose a directory that holds no input");
  }
}

void ensureNotOverwritingInput(const std::string& output, const std::string& input) {
  std::error_code ec;
  fs::path a = fs::weakly_canonical(fs::absolute(output), ec);
  fs::path b = fs::weakly_canonical(fs::absolute(input), ec);
  if (a == b) throw InvalidArgument("output '" + output + "' would overwrite input '" + input + "'");
}

}  // namespace pssm
