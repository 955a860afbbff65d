#include <sstream>

#include "pssm/Common/AtomicFile.h"
#include "pssm/Groom/Pipeline.h"
#include "pssm/IO/Parameters.h"

namespace pssm::groom {

static std::string csvField(const std::string& s) {
  if (s.find_first_of(",\"\n") == std::string::npos) return s;
  std::string o = "\"";
  for (char c : s) o += c == '"' ? std::string("\"\"") : std::string(1, c);
  return o + "\"";
}

void writeGroomReport(const std::string& path, const GroomResult& result) {
  std::ostringstream o;
  o << "subject,input,output,status,input_volume,output_volume,volume_ratio,spacing_x,spacing_y,spacing_z,"
       "size_x,size_y,size_z,origin_x,origin_y,origin_z,bbox_min_x,bbox_min_y,bbox_min_z,bbox_max_x,bbox_max_y,"
       "bbox_max_z,transform_to_original,mesh,warnings\n";
  for (const auto& r : result.subjects) {
    o << csvField(r.name) << "," << csvField(r.input) << "," << csvField(r.output) << ",";
    if (!r.ok) {
      o << "failed,,,,,,,,,,,,,,,,,,,,," << csvField(r.error) << "\n";
      continue;
    }
    o << "ok," << formatDouble(r.inputVolume) << "," << formatDouble(r.outputVolume) << ","
      << (r.inputVolume > 0 ? formatDouble(r.outputVolume / r.inputVolume) : std::string()) << ",";
    // 2D subjects leave the z fields empty
    auto fields = [&](const auto& values, auto format) {
      for (unsigned d = 0; d < 3; ++d) o << (d < r.dimension ? format(values[d]) : std::string()) << ",";
    };
    auto number = [](double v) { return formatDouble(v); };
    fields(r.spacing, number);
    fields(r.size, [](std::size_t v) { return std::to_string(v); });
    fields(r.origin, number);
    fields(r.bboxLo, number);
    fields(r.bboxHi, number);
    std::string t;
    for (int i = 0; i < 4; ++i)
      for (int j = 0; j < 4; ++j) t += (t.empty() ? "" : " ") + formatDouble17(r.toOriginal(i, j));
    o << t << "," << csvField(r.meshPath) << ",";
    std::string w;
    for (const auto& s : r.warnings) w += (w.empty() ? "" : "; ") + s;
    o << csvField(w) << "\n";
  }
  const std::string text = o.str();
  writeFileAtomically(path, [&](std::ostream& out) { out << text; });
}

}  // namespace pssm::groom
