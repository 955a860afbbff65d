#include "pssm/Mesh/GeodesicTable.h"

#include <algorithm>
#include <cmath>
#include <string>

#include "pssm/Common/Exceptions.h"

namespace pssm {

uint16_t GeodesicTable::encode(double d) const {
  const double q = std::round(d / maxDistance_ * 65535.0);
  return static_cast<uint16_t>(std::clamp(q, 0.0, 65535.0));
}

void GeodesicTable::appendRow(int i, std::vector<std::pair<int, uint16_t>>& entries, std::vector<uint16_t>& out) const {
  std::sort(entries.begin(), entries.end(), [](const auto& a, const auto& b) { return a.first > b.first; });
  int prev = i;
  for (const auto& [j, q] : entries) {
    const int delta = prev - j;
    if (delta < 0xFFFF) {
      out.push_back(static_cast<uint16_t>(delta));
    } else {
      out.push_back(0xFFFF);
      out.push_back(static_cast<uint16_t>(delta >> 16));
      out.push_back(static_cast<uint16_t>(delta & 0xFFFF));
    }
    out.push_back(q);
    prev = j;
  }
}

GeodesicTable GeodesicTable::build(const MeshFIM& fim, double maxDistance, const FimOptions& options) {
  if (!(maxDistance > 0) || !std::isfinite(maxDistance))
    throw InvalidArgument("geodesic table: d_max must be finite and > 0 (got " + std::to_string(maxDistance) + ")");
  GeodesicTable t;
  t.maxDistance_ = maxDistance;
  const int n = fim.numVertices();
  FimOptions o = options;
  o.stopDistance = maxDistance;
  // Rows are encoded in parallel into per-block buffers, concatenated in order afterwards.
  const int blockSize = 1024;
  const int nBlocks = (n + blockSize - 1) / blockSize;
  std::vector<std::vector<uint16_t>> blockWords(nBlocks);
  std::vector<std::vector<uint64_t>> blockRowLen(nBlocks);
  std::vector<size_t> blockPairs(nBlocks, 0);
  std::vector<int> blockUnconverged(nBlocks, 0);
#pragma omp parallel
  {
    MeshFIM::Workspace ws;
    std::vector<std::pair<int, uint16_t>> entries;
#pragma omp for schedule(dynamic, 1)
    for (int b = 0; b < nBlocks; ++b) {
      auto& words = blockWords[b];
      auto& lens = blockRowLen[b];
      for (int i = b * blockSize; i < std::min(n, (b + 1) * blockSize); ++i) {
        entries.clear();
        FimStatistics st;
        fim.solveSparse(
            GeodesicSources::vertex(i), o, ws, [&](int j, double d) {
              if (j < i) entries.emplace_back(j, t.encode(d));
            },
            &st);
        blockUnconverged[b] += st.converged ? 0 : 1;
        const size_t before = words.size();
        t.appendRow(i, entries, words);
        lens.push_back(words.size() - before);
        blockPairs[b] += entries.size();
      }
    }
  }
  size_t total = 0;
  for (const auto& w : blockWords) total += w.size();
  t.words_.reserve(total);
  t.rowStart_.reserve(n + 1);
  for (int b = 0; b < nBlocks; ++b) {
    t.words_.insert(t.words_.end(), blockWords[b].begin(), blockWords[b].end());
    for (uint64_t len : blockRowLen[b]) t.rowStart_.push_back(t.rowStart_.back() + len);
    t.numPairs_ += blockPairs[b];
    t.unconvergedRows_ += blockUnconverged[b];
    std::vector<uint16_t>().swap(blockWords[b]);
  }
  return t;
}

GeodesicTable GeodesicTable::fromRows(const std::vector<std::vector<std::pair<int, double>>>& rows,
                                      double maxDistance) {
  if (!(maxDistance > 0) || !std::isfinite(maxDistance))
    throw InvalidArgument("geodesic table: d_max must be finite and > 0");
  GeodesicTable t;
  t.maxDistance_ = maxDistance;
  std::vector<std::pair<int, uint16_t>> entries;
  for (int i = 0; i < static_cast<int>(rows.size()); ++i) {
    entries.clear();
    for (const auto& [j, d] : rows[i]) {
      if (j < 0 || j >= i)
        throw InvalidArgument("geodesic table: row " + std::to_string(i) + " holds column " + std::to_string(j) +
                              " (columns must be in [0, row))");
      if (!(d >= 0 && d <= maxDistance))
        throw InvalidArgument("geodesic table: distance " + std::to_string(d) + " of pair (" + std::to_string(i) +
                              ", " + std::to_string(j) + ") is outside [0, d_max]");
      entries.emplace_back(j, t.encode(d));
    }
    t.appendRow(i, entries, t.words_);
    t.rowStart_.push_back(t.words_.size());
    t.numPairs_ += entries.size();
  }
  return t;
}

double GeodesicTable::distance(int i, int j) const {
  const int n = numVertices();
  if (i < 0 || j < 0 || i >= n || j >= n)
    throw InvalidArgument("geodesic table: vertex pair (" + std::to_string(i) + ", " + std::to_string(j) +
                          ") is out of range (" + std::to_string(n) + " vertices)");
  if (i == j) return 0.0;
  if (i < j) std::swap(i, j);
  const uint16_t* w = words_.data() + rowStart_[i];
  const uint16_t* end = words_.data() + rowStart_[i + 1];
  int col = i;
  while (w < end) {
    col -= decodeDelta(w);
    if (col == j) return decode(*w);
    if (col < j) break;
    ++w;
  }
  return std::numeric_limits<double>::infinity();
}

}  // namespace pssm
