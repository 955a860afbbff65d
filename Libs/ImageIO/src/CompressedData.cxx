// Integrity of gzip-compressed image data, checked before ITK reads the voxels. ITK's NRRD
// reader (teem) and its NIfTI reader (znzlib) stop inflating once they have the bytes the header
// asks for, so the gzip trailer (CRC-32 and length of the uncompressed data) is never compared
// and a corrupted file can be read as valid voxels. Here the whole stream is inflated and
// discarded: zlib checks every member's CRC and length.
#include "CompressedData.h"

#include <zlib.h>

#include <algorithm>
#include <cctype>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "pssm/Common/Exceptions.h"

namespace fs = std::filesystem;

namespace pssm::detail {

namespace {

std::string lower(std::string s) {
  std::transform(s.begin(), s.end(), s.begin(), [](unsigned char c) { return char(std::tolower(c)); });
  return s;
}

bool endsWith(const std::string& s, const std::string& tail) {
  return s.size() >= tail.size() && s.compare(s.size() - tail.size(), std::string::npos, tail) == 0;
}

std::string trim(const std::string& s) {
  const auto b = s.find_first_not_of(" \t\r");
  if (b == std::string::npos) return "";
  return s.substr(b, s.find_last_not_of(" \t\r") - b + 1);
}

// Inflates every gzip member from `offset` to the end of `file`; returns the uncompressed size.
// `what` names the data in messages (the image path, and the data file when detached).
std::uint64_t inflateAll(const std::string& file, std::uint64_t offset, const std::string& what) {
  std::ifstream in(file, std::ios::binary);
  if (!in) throw IOError(what + ": cannot read compressed image data");
  in.seekg(std::streamoff(offset));
  z_stream z{};
  if (inflateInit2(&z, 15 + 16) != Z_OK) throw IOError(what + ": cannot start decompressing");
  std::vector<unsigned char> inBuf(1 << 16), outBuf(1 << 18);
  std::uint64_t total = 0;
  int ret = Z_OK;
  bool member = true;  // inside a gzip member
  bool any = false;
  auto fail = [&](const std::string& m) {
    inflateEnd(&z);
    throw IOError(what + ": corrupted gzip data (" + m + ")");
  };
  for (;;) {
    if (z.avail_in == 0) {
      in.read(reinterpret_cast<char*>(inBuf.data()), std::streamsize(inBuf.size()));
      z.avail_in = uInt(in.gcount());
      z.next_in = inBuf.data();
      if (z.avail_in == 0) break;
    }
    if (!member) {
      // after a member: another one (gzip magic) or the end; anything else is garbage
      if (z.next_in[0] != 0x1f) fail("bytes after the end of the compressed stream");
      inflateReset(&z);
      member = true;
    }
    z.next_out = outBuf.data();
    z.avail_out = uInt(outBuf.size());
    ret = inflate(&z, Z_NO_FLUSH);
    total += outBuf.size() - z.avail_out;
    any = true;
    if (ret == Z_STREAM_END) {
      member = false;
      continue;
    }
    if (ret == Z_BUF_ERROR && z.avail_in == 0) continue;  // needs more input
    if (ret != Z_OK) fail(z.msg ? z.msg : "error " + std::to_string(ret));
  }
  inflateEnd(&z);
  if (!any) throw IOError(what + ": no compressed image data");
  if (member) throw IOError(what + ": corrupted gzip data (truncated: the stream ends before its CRC and length)");
  return total;
}

struct NrrdHeader {
  bool gzip = false;
  std::string dataFile;     ///< detached data ("" = after the header)
  std::uint64_t dataOffset = 0;
};

NrrdHeader readNrrdHeader(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  NrrdHeader h;
  std::string line;
  std::uint64_t pos = 0;
  bool first = true;
  while (std::getline(in, line)) {
    pos += line.size() + 1;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    if (first) {
      first = false;
      continue;  // NRRD000X magic
    }
    if (line.empty()) break;  // end of the header: attached data follows
    if (line[0] == '#') continue;
    const auto colon = line.find(':');
    if (colon == std::string::npos) continue;
    const std::string key = lower(trim(line.substr(0, colon)));
    std::string value = line.substr(colon + 1);
    if (!value.empty() && value[0] == '=') continue;  // key/value pair, not a field
    value = trim(value);
    if (key == "encoding") h.gzip = lower(value) == "gzip" || lower(value) == "gz";
    if (key == "data file" || key == "datafile") h.dataFile = value;
  }
  h.dataOffset = pos;
  return h;
}

}  // namespace

void checkCompressedImageData(const std::string& path, std::uint64_t expectedBytes) {
  const std::string ext = lower(path);
  std::string dataFile;
  std::uint64_t offset = 0;
  std::uint64_t least = expectedBytes;
  if (endsWith(ext, ".nii.gz")) {
    dataFile = path;
    least += 348;  // the NIfTI-1 header is inside the stream
  } else if (endsWith(ext, ".nrrd") || endsWith(ext, ".nhdr")) {
    const NrrdHeader h = readNrrdHeader(path);
    if (!h.gzip) return;
    if (h.dataFile.empty()) {
      dataFile = path;
      offset = h.dataOffset;
    } else {
      // "LIST" and printf-style multi-file data are left to ITK
      if (h.dataFile.find(' ') != std::string::npos || h.dataFile == "LIST" || h.dataFile.find('%') != std::string::npos)
        return;
      fs::path d(h.dataFile);
      dataFile = (d.is_absolute() ? d : fs::path(path).parent_path() / d).string();
      std::error_code ec;
      if (!fs::is_regular_file(dataFile, ec)) throw IOError(path + ": data file '" + dataFile + "' does not exist");
    }
  } else {
    return;
  }
  const std::string what = dataFile == path ? path : path + " (data file " + dataFile + ")";
  const std::uint64_t got = inflateAll(dataFile, offset, what);
  if (got < least)
    throw IOError(what + ": truncated image data: it decompresses to " + std::to_string(got) +
                  " bytes but the header declares " + std::to_string(least) + " bytes");
}

}  // namespace pssm::detail
