#include "pssm/Common/FileNames.h"
#include "pssm/Groom/GroomConfig.h"

#include <fnmatch.h>
#include <tinyxml2.h>

#include <algorithm>
#include <filesystem>
#include <map>

#include "pssm/Common/Exceptions.h"
#include "pssm/Groom/StepCatalog.h"
#include "pssm/IO/Parameters.h"

namespace fs = std::filesystem;

namespace pssm::groom {

const ParameterTable& groomTable() {
  static const ParameterTable t = [] {
    ParameterTable t("groom",
                     "Job of a native groom file (<groom> root): where the segmentations are and where the groomed "
                     "outputs go. The <steps> element lists the steps in order (see groom_<step> pages).");
    t.addNoDefault("input_dir", ParamType::Path, "Folder holding the input segmentations (with input_glob).");
    t.add("input_glob", ParamType::String, "*.nrrd", "File-name pattern of the inputs in input_dir (sorted by name).");
    t.addNoDefault("inputs", ParamType::PathList, "Explicit list of input segmentations (instead of input_dir).").input();
    t.addNoDefault("outputs", ParamType::PathList, "Explicit output paths, one per input (default: from output_dir).");
    t.add("output_dir", ParamType::Path, "groomed", "Folder of the outputs.");
    t.add("output_suffix", ParamType::String, "_DT", "Output name = subject name + suffix + extension.");
    t.add("output_extension", ParamType::String, ".nrrd", "Image format of the outputs.");
    t.add("report", ParamType::Path, "", "Cohort report CSV (default: output_dir/groom_report.csv).");
    t.add("transform_file", ParamType::Path, "", "Optional: all groomed-to-original transforms in the reference binary format.");
    t.add("write_transforms", ParamType::Bool, "true", "Write <output base>.transform.txt per subject.");
    t.addCheck([](const Parameters& p, std::vector<ParseIssue>& issues) {
      if (p.given("input_dir") == p.given("inputs"))
        issues.push_back(p.issue("inputs", "give exactly one of <input_dir> and <inputs>"));
      if (p.given("outputs") && p.given("inputs") && p.getPathList("outputs").size() != p.getPathList("inputs").size())
        issues.push_back(p.issue("outputs", "<inputs> has " + std::to_string(p.getPathList("inputs").size()) +
                                                " files but <outputs> has " +
                                                std::to_string(p.getPathList("outputs").size())));
      if (p.given("outputs") && p.given("input_dir"))
        issues.push_back(p.issue("outputs", "<outputs> needs <inputs>; with <input_dir> outputs come from <output_dir>"));
    });
    return t;
  }();
  return t;
}

const ParameterTable& groomV14Table() {
  static const ParameterTable t = [] {
    ParameterTable t("groom_v14",
                     "The reference system's v1.4 groom files (ShapeWorksGroom params.xml tool1 tool2 ...), read "
                     "unchanged. Tools run in command-line order on inputs and the last writes outputs.");
    t.addNoDefault("inputs", ParamType::PathList, "Input segmentations.").requiredTag().input();
    t.addNoDefault("outputs", ParamType::PathList, "Output files, one per input.").requiredTag();
    t.add("background", ParamType::Double, "0",
          "Background value. The reference code defaults to 1 (with foreground 0), which looks inverted; "
          "ParticleSSM follows its example files: background 0.");
    t.add("foreground", ParamType::Double, "1", "Foreground value (see background).");
    t.add("pad", ParamType::Int, "0", "Voxels of padding around the common box (auto_crop) and for auto_pad.")
        .range(0, 10000);
    t.addNoDefault("transform_file", ParamType::Path,
                   "Cohort transforms written by center (reference binary format: count, then 16 doubles each).");
    t.add("antialias_iterations", ParamType::Int, "50", "Antialias iterations (maximum RMS error 0).").range(1, 100000);
    t.add("blur_sigma", ParamType::Double, "1", "Blur sigma in voxels.").range(1e-6, 1000);
    t.add("fastmarching_isovalue", ParamType::Double, "0", "Isovalue of the distance transform (fastmarching).");
    t.add("verbose", ParamType::Int, "0", "1 = progress details.").range(0, 10);
    for (const char* k : {"individual_transform", "icp_iterations", "flip_info", "center_size", "surface_isovalue",
                          "isocontour_distance_isovalue", "length_file", "scale_length_file", "scale_transform_file"})
      t.addIgnored(k, ParamType::String, "v1.4 tag of a tool ParticleSSM does not run; accepted with a warning.");
    t.addCheck([](const Parameters& p, std::vector<ParseIssue>& issues) {
      if (p.has("inputs") && p.has("outputs") && p.getPathList("inputs").size() != p.getPathList("outputs").size())
        issues.push_back(p.issue("outputs", "<inputs> has " + std::to_string(p.getPathList("inputs").size()) +
                                                " files but <outputs> has " +
                                                std::to_string(p.getPathList("outputs").size())));
    });
    return t;
  }();
  return t;
}

const std::vector<std::string>& v14Tools() {
  static const std::vector<std::string> tools = {"isolate",   "hole_fill",    "center", "auto_crop", "antialias",
                                                 "fastmarching", "blur", "isotropic", "auto_pad"};
  return tools;
}

// ---- native -------------------------------------------------------------------------------------
namespace {
std::string parentDir(const std::string& path) { return fs::path(path).parent_path().string(); }

struct XmlDoc {
  tinyxml2::XMLDocument doc;
  explicit XmlDoc(const std::string& path) {
    const std::string text = readParameterFileText(path, "groom file");
    if (doc.Parse(text.data(), text.size()) != tinyxml2::XML_SUCCESS)
      throw ParseError(path, doc.ErrorLineNum(), "", std::string("malformed XML: ") + doc.ErrorStr());
  }
};

/// Attributes, which no element of a groom file takes.
void checkNoAttributes(const tinyxml2::XMLElement* e, const std::string& file, const std::string& context,
                       std::vector<ParseIssue>& issues) {
  if (const auto* a = e->FirstAttribute())
    issues.push_back({file, e->GetLineNum(), e->Name(),
                      context + "<" + e->Name() + "> has attribute '" + a->Name() + "'; groom file elements take no attributes"});
}

/// Parameters of `table` from the child elements of `parent` (skipping `skip`), with file:line issues.
Parameters fromElement(const tinyxml2::XMLElement* parent, const ParameterTable& table, const std::string& file,
                       const std::string& context, std::vector<ParseIssue>& issues, const char* skip = nullptr) {
  Parameters p(table, parentDir(file));
  std::map<std::string, int> lines;
  for (auto* e = parent->FirstChildElement(); e; e = e->NextSiblingElement()) {
    const std::string key = e->Name();
    if (skip && key == skip) continue;
    if (lines.count(key)) {
      issues.push_back({file, e->GetLineNum(), key, context + "<" + key + "> is given twice"});
      continue;
    }
    lines[key] = e->GetLineNum();
    checkNoAttributes(e, file, context, issues);
    if (e->FirstChildElement()) {
      issues.push_back({file, e->GetLineNum(), key, context + "<" + key + "> must hold text, not nested elements"});
      continue;
    }
    try {
      p.set(key, e->GetText() ? e->GetText() : "");
    } catch (const ParseError& err) {
      issues.push_back({file, e->GetLineNum(), key, context + err.issues().front().message});
    }
  }
  std::vector<ParseIssue> more;
  p.validate(more, {});
  for (auto& i : more) {
    i.file = file;
    if (i.line == 0) i.line = lines.count(i.key) ? lines[i.key] : parent->GetLineNum();
    i.message = context + i.message;
    issues.push_back(i);
  }
  return p;
}

std::vector<std::string> globInputs(const std::string& dir, const std::string& pattern) {
  std::error_code ec;
  if (!fs::is_directory(dir, ec)) throw IOError("input_dir '" + dir + "' is not a folder");
  std::vector<std::string> out;
  for (const auto& entry : fs::directory_iterator(dir, ec))
    if (entry.is_regular_file() && fnmatch(pattern.c_str(), entry.path().filename().c_str(), 0) == 0)
      out.push_back(entry.path().string());
  std::sort(out.begin(), out.end());
  return out;
}
}  // namespace

bool isNativeGroomFile(const std::string& path) {
  tinyxml2::XMLDocument doc;
  const std::string text = readParameterFileText(path, "groom file");
  if (doc.Parse(text.data(), text.size()) != tinyxml2::XML_SUCCESS) return false;
  const auto* root = doc.FirstChildElement("groom");
  return root && root->FirstChildElement("steps");
}

GroomSetup loadNativeGroom(const std::string& path) {
  XmlDoc x(path);
  const auto* root = x.doc.FirstChildElement("groom");
  if (!root || !root->FirstChildElement("steps"))
    throw ParseError(path, 1, "groom", "a native groom file has a <groom> root element with a <steps> child");
  std::vector<ParseIssue> issues;
  for (const auto* other = x.doc.FirstChildElement(); other; other = other->NextSiblingElement())
    if (other != root)
      issues.push_back({path, other->GetLineNum(), other->Name(),
                        std::string("a second root element <") + other->Name() + "> (line " +
                            std::to_string(root->GetLineNum()) + " opened <groom>; a groom file has one root element)"});
  for (const auto* n = x.doc.FirstChild(); n; n = n->NextSibling())
    if (const auto* t = n->ToText())
      issues.push_back({path, t->GetLineNum(), "", "text outside the <groom> element"});
  checkNoAttributes(root, path, "", issues);
  Parameters job = fromElement(root, groomTable(), path, "", issues, "steps");
  GroomSetup setup;
  const auto* steps = root->FirstChildElement("steps");
  checkNoAttributes(steps, path, "", issues);
  if (steps->NextSiblingElement("steps")) issues.push_back({path, steps->NextSiblingElement("steps")->GetLineNum(), "steps", "<steps> is given twice"});
  for (auto* e = steps->FirstChildElement(); e; e = e->NextSiblingElement()) {
    const StepInfo* info = findStep(e->Name());
    if (!info) {
      std::string known;
      for (const auto& s : stepCatalog()) known += " " + s.name;
      issues.push_back({path, e->GetLineNum(), e->Name(), std::string("unknown groom step <") + e->Name() + "> (steps:" + known + ")"});
      continue;
    }
    std::vector<ParseIssue> stepIssues;
    checkNoAttributes(e, path, "step <" + info->name + ">: ", stepIssues);
    Parameters p = fromElement(e, info->table(), path, "step <" + info->name + ">: ", stepIssues);
    if (!stepIssues.empty()) {
      issues.insert(issues.end(), stepIssues.begin(), stepIssues.end());
      continue;
    }
    setup.pipeline.add(info->make(p));
  }
  if (!issues.empty()) throw ParseError(issues);
  if (!steps->FirstChildElement()) throw ParseError(path, steps->GetLineNum(), "steps", "<steps> lists no step");
  try {
    setup.pipeline.check();
  } catch (const InvalidArgument& e) {
    throw ParseError(path, steps->GetLineNum(), "steps", e.what());
  }

  if (job.given("inputs")) {
    setup.job.inputs = job.getPathList("inputs");
  } else {
    setup.job.inputs = globInputs(job.getPath("input_dir"), job.getString("input_glob"));
    if (setup.job.inputs.empty())
      throw ParseError(path, 0, "input_glob", "no file in '" + job.getPath("input_dir") + "' matches '" +
                                                  job.getString("input_glob") + "'");
  }
  const std::string outDir = job.getPath("output_dir");
  if (job.given("outputs")) {
    setup.job.outputs = job.getPathList("outputs");
  } else {
    for (const auto& in : setup.job.inputs)
      setup.job.outputs.push_back(
          (fs::path(outDir) / (subjectStem(in) + job.getString("output_suffix") + job.getString("output_extension"))).string());
  }
  setup.job.reportPath = job.getString("report").empty() ? (fs::path(outDir) / "groom_report.csv").string() : job.getPath("report");
  if (!job.getString("transform_file").empty()) setup.job.cohortTransformFile = job.getPath("transform_file");
  setup.job.writeTransforms = job.getBool("write_transforms");
  setup.job.parameterFile = path;
  return setup;
}

// ---- v1.4 ---------------------------------------------------------------------------------------
namespace {
std::unique_ptr<Step> stepWith(const std::string& name, const std::map<std::string, std::string>& values) {
  const StepInfo* info = findStep(name);
  Parameters p(info->table());
  for (const auto& [k, v] : values) p.set(k, v);
  return info->make(p);
}
}  // namespace

GroomSetup loadV14Groom(const std::string& path, const std::vector<std::string>& tools) {
  Parameters p = parseParameterFile(path, groomV14Table());
  if (tools.empty())
    throw InvalidArgument(path + ": a v1.4 groom file needs the tools on the command line, e.g. isolate hole_fill "
                                 "center auto_crop antialias fastmarching blur");
  GroomSetup setup;
  setup.pipeline.add(stepWith("binarize", {{"label", p.text("foreground")}, {"background", p.text("background")}, {"strict", "true"}}));
  const std::string pad = p.text("pad");
  for (const auto& tool : tools) {
    if (tool == "isolate") setup.pipeline.add(stepWith("isolate", {}));
    else if (tool == "hole_fill") setup.pipeline.add(stepWith("fill_holes", {}));
    else if (tool == "center") {
      if (!p.given("transform_file"))
        throw ParseError(path, 0, "transform_file", "tool 'center' needs <transform_file> (as in the reference system)");
      setup.pipeline.add(stepWith("center", {{"method", "com"}}));
    } else if (tool == "auto_crop") setup.pipeline.add(stepWith("crop", {{"pad", pad}}));
    else if (tool == "auto_pad") setup.pipeline.add(stepWith("pad", {{"voxels", pad}}));
    else if (tool == "antialias")
      setup.pipeline.add(stepWith(
          "antialias", {{"iterations", p.text("antialias_iterations")}, {"max_rms", "0"}, {"preserve_volume", "false"}}));
    else if (tool == "fastmarching") setup.pipeline.add(stepWith("distance", {{"isovalue", p.text("fastmarching_isovalue")}}));
    else if (tool == "blur") setup.pipeline.add(stepWith("blur", {{"sigma", p.text("blur_sigma")}, {"sigma_in_voxels", "true"}}));
    else if (tool == "isotropic") setup.pipeline.add(stepWith("resample", {{"spacing", "0"}, {"max_spacing", "1"}}));
    else {
      std::string known;
      for (const auto& t : v14Tools()) known += " " + t;
      throw InvalidArgument("v1.4 tool '" + tool + "' is not supported by pssm-groom (supported:" + known + ")");
    }
  }
  try {
    setup.pipeline.check();
  } catch (const InvalidArgument& e) {
    throw InvalidArgument(path + ": tools in this order cannot run: " + e.what());
  }
  setup.job.inputs = p.getPathList("inputs");
  setup.job.outputs = p.getPathList("outputs");
  if (p.given("transform_file")) setup.job.cohortTransformFile = p.getPath("transform_file");
  if (!setup.job.outputs.empty())
    setup.job.reportPath = (fs::path(setup.job.outputs.front()).parent_path() / "groom_report.csv").string();
  if (p.given("verbose")) setup.verbose = p.getInt("verbose");
  setup.job.parameterFile = path;
  return setup;
}

}  // namespace pssm::groom
