#include "pssm/Optimize/PermutationTest.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <map>
#include <set>
#include <sstream>

#include <nlohmann/json.hpp>

#include "RunOutputs.h"
#include "RunSetup.h"
#include "pssm/Common/AtomicFile.h"
#include "pssm/Common/Exceptions.h"
#include "pssm/Common/Logger.h"
#include "pssm/Common/Progress.h"
#include "pssm/Optimize/Schedule.h"
#include "pssm/Optimize/TimeModelOutputs.h"
#include "pssm/Optimize/TimeShapeModels.h"
#include "pssm/Statistics/Hotelling.h"
#include "pssm/Statistics/ModeRegression.h"
#include "pssm/Statistics/PCA.h"
#include "pssm/Statistics/Random.h"

namespace fs = std::filesystem;
using nlohmann::json;

namespace pssm {

std::string permutationTestName(PermutationTestKind kind) {
  switch (kind) {
    case PermutationTestKind::Regression: return "regression";
    case PermutationTestKind::RandomEffects: return "random-effects";
    case PermutationTestKind::GroupTrend: return "group-trend";
  }
  return "?";
}

PermutationTestKind permutationTestKind(const std::string& name) {
  for (auto k : {PermutationTestKind::Regression, PermutationTestKind::RandomEffects, PermutationTestKind::GroupTrend})
    if (permutationTestName(k) == name) return k;
  throw InvalidArgument("--test '" + name + "' is not a permutation test (known: regression, random-effects, group-trend)");
}

void validatePermutationTestOptions(const PermutationTestOptions& o) {
  if (o.permutations < 1) throw InvalidArgument("--permutations must be >= 1, got " + std::to_string(o.permutations));
  if (o.modes < 1) throw InvalidArgument("--modes must be >= 1, got " + std::to_string(o.modes));
  if (o.shards < 1 || o.shard < 0 || o.shard >= o.shards)
    throw InvalidArgument("--shard " + std::to_string(o.shard + 1) + "/" + std::to_string(o.shards) +
                          ": the shard must be in 1.." + std::to_string(std::max(o.shards, 1)));
}

namespace {

/// The statistics of one permutation, by name, in a fixed order.
struct Statistics {
  std::vector<std::pair<std::string, double>> values;
  json extra = json::object();  ///< other figures of the fit (R^2, parametric p, ...)
};

/// Whether a permuted value at least as extreme as the observed one is larger (true) or smaller.
bool largerIsExtreme(PermutationTestKind kind) { return kind != PermutationTestKind::RandomEffects; }

std::string statisticDefinition(PermutationTestKind kind, int modes) {
  const std::string m = std::to_string(modes);
  switch (kind) {
    case PermutationTestKind::Regression:
      return "F = (R^2 / (m - 1)) / ((1 - R^2) / (n - m)), m = 2, of the least-squares regression on t of the scores "
             "on the leading " + m + " PCA modes of the re-optimized correspondences (Ch. 3 eq. 6)";
    case PermutationTestKind::RandomEffects:
      return "V_epsilon: the mean over shapes of the squared norm (world units) of the shape's residual after the "
             "fixed and random effects of the re-optimized mixed-effects model (Ch. 4 sec. 3.3)";
    case PermutationTestKind::GroupTrend:
      return "Hotelling T^2 between the two groups of the individuals' slopes (fixed + random) and, separately, of "
             "their intercepts, each on the leading " + m + " PCA modes of those vectors (Ch. 4 sec. 3.4 eq. 7)";
  }
  return "";
}

std::string pValueDefinition(PermutationTestKind kind) {
  return std::string("(B + 1) / (P + 1), B = the permutations k = 1..P whose statistic is ") +
         (largerIsExtreme(kind) ? ">=" : "<=") + " the unpermuted one (relative tolerance 1e-10)";
}

/// What the permutation test is about, as a canonical string; its hash tags every file. Not P:
/// permutation k does not depend on it, so a run can be extended to more permutations.
std::string configurationText(const Parameters& params, const PermutationTestOptions& o) {
  std::ostringstream s;
  s << "test=" << permutationTestName(o.test) << "\nmodes=" << o.modes
    << "\nseed=" << o.seed << "\ngroups=";
  for (const auto& g : o.groups) s << g << '\x1f';
  s << "\nparameters=" << params.toXml();
  return s.str();
}

std::string fnv1a(const std::string& text) {
  std::uint64_t h = 1469598103934665603ULL;
  for (unsigned char c : text) {
    h ^= c;
    h *= 1099511628211ULL;
  }
  char buf[17];
  std::snprintf(buf, sizeof buf, "%016llx", static_cast<unsigned long long>(h));
  return buf;
}

std::string permFileName(int k) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "perm_%06d.json", k);
  return buf;
}

/// Permutation k of 0..n-1 (identity for k = 0).
std::vector<int> permutationOf(int n, std::uint64_t seed, int k) {
  std::vector<int> idx(static_cast<std::size_t>(n));
  for (int i = 0; i < n; ++i) idx[std::size_t(i)] = i;
  if (k == 0) return idx;
  return permutedLabels(idx, seed, k);
}

/// The leading `modes` PCA scores of the columns of X, as a modes x n matrix (fewer rows when X
/// has lower rank).
Matrix leadingScores(const Matrix& X, int modes) {
  PcaOptions po;
  po.maxModes = modes;
  const PcaResult pca = computePca(X, po);
  return pca.scores.transpose();
}

struct GroupTrendData {
  Matrix slopeScores, interceptScores;  ///< modes x individuals
  std::vector<int> group;               ///< 0/1 per individual
  std::vector<std::string> labels;      ///< the two labels, in order of first appearance
};

GroupTrendData groupTrendData(const MixedEffectsShapeModel& model, const std::vector<std::string>& shapeGroups,
                              int modes) {
  const auto& subjects = model.subjects();
  const auto& ofShape = model.subjectOfShape();
  if (shapeGroups.size() != ofShape.size())
    throw InvalidArgument("group-trend: " + std::to_string(shapeGroups.size()) + " group labels for " +
                          std::to_string(ofShape.size()) + " shapes");
  GroupTrendData d;
  std::vector<std::string> groupOfSubject(subjects.size());
  for (std::size_t n = 0; n < ofShape.size(); ++n) {
    std::string& g = groupOfSubject[std::size_t(ofShape[n])];
    if (g.empty()) g = shapeGroups[n];
    else if (g != shapeGroups[n])
      throw InvalidArgument("group-trend: individual '" + subjects[std::size_t(ofShape[n])] + "' is in group '" + g +
                            "' and in group '" + shapeGroups[n] + "' (shape " + std::to_string(n + 1) + ")");
  }
  for (const auto& g : groupOfSubject)
    if (std::find(d.labels.begin(), d.labels.end(), g) == d.labels.end()) d.labels.push_back(g);
  if (d.labels.size() != 2)
    throw InvalidArgument("group-trend needs exactly two groups of individuals, found " + std::to_string(d.labels.size()));
  for (const auto& g : groupOfSubject) d.group.push_back(g == d.labels[0] ? 0 : 1);
  const Eigen::Index m = Eigen::Index(subjects.size());
  Matrix slopes = model.randomSlopes(), intercepts = model.randomIntercepts();
  for (Eigen::Index i = 0; i < m; ++i) {
    slopes.col(i) += model.fixedSlope();
    intercepts.col(i) += model.fixedIntercept();
  }
  d.slopeScores = leadingScores(slopes, modes);
  d.interceptScores = leadingScores(intercepts, modes);
  return d;
}

/// Hotelling T^2 of the scores, 0 when they are degenerate (no spread at all).
double t2Of(const Matrix& scores, const std::vector<int>& group) {
  if (scores.rows() == 0) return 0.0;
  return hotellingT2(scores, group);
}

template <unsigned D>
class PermutationRunner {
public:
  PermutationRunner(const OptimizeSettings& s, const Parameters& p, const PermutationTestOptions& o, std::string dir)
      : s_(s), params_(p), o_(o), dir_(std::move(dir)) {}

  PermutationShardSummary run();

private:
  void setupShared();
  Statistics compute(int k, std::vector<int>& permutation);
  void writePermFile(int k, const Statistics& st, const std::vector<int>& permutation) const;
  bool havePermFile(int k) const;

  const OptimizeSettings& s_;
  const Parameters& params_;
  const PermutationTestOptions& o_;
  std::string dir_, config_;
  std::unique_ptr<ParticleSystem<D>> system_;
  typename FeatureShapeMatrix<D>::FeatureList features_;  // built once: every permutation reuses them
  ScheduleOptions options_;
  int modelPhase_ = -1;
  std::vector<PositionsD<D>> sharedPositions_;
  std::vector<TransformD<D>> sharedTransforms_;
  OptimizerState sharedState_;
  ScheduleProgress sharedProgress_;
  std::vector<PlannedPhase> sharedPlan_;
  std::vector<std::vector<PointD<D>>> samples_;
  std::vector<std::string> names_;  ///< per domain, for log messages
  bool sharedReady_ = false;
  double sharedSeconds_ = 0;
  // group-trend: the one optimization's trends
  bool haveTrends_ = false;
  GroupTrendData trends_;
};

template <unsigned D>
void PermutationRunner<D>::setupShared() {
  const auto t0 = std::chrono::steady_clock::now();
  system_ = detail::buildParticleSystem<D>(s_);
  features_ = detail::correspondenceFeatures<D>(s_, *system_);
  options_ = detail::scheduleOptionsOf(s_);
  const std::string model = options_.shapeModel;
  const bool wantRegression = o_.test == PermutationTestKind::Regression;
  if (wantRegression && model != "regression")
    throw InvalidArgument(s_.parameterFile + ": the regression test needs the regression shape model (one "
                          "<explanatory_variable> per shape), but the file's shape model is '" + model + "'");
  if (!wantRegression && model != "mixed_effects")
    throw InvalidArgument(s_.parameterFile + ": the " + permutationTestName(o_.test) +
                          " test needs the mixed_effects shape model (<explanatory_variable> with "
                          "<timepts_per_subject> > 1, or subjects), but the file's shape model is '" + model + "'");
  Schedule<D> schedule(*system_, options_, /*initializeOnly=*/false, features_);
  names_ = detail::domainNames(s_);
  schedule.setDomainNames(names_);
  detail::markFixedLandmarks(*system_, s_);
  modelPhase_ = schedule.shapeModelPhase();
  if (modelPhase_ < 0)
    throw InvalidArgument(s_.parameterFile + ": the schedule has no optimize_" + model +
                          " phase (processing_mode, optimization_iterations and the regularization decay decide it)");
  log::info("permute: shared phases (" + std::to_string(modelPhase_) + " of " +
            std::to_string(schedule.phases().size()) + ")");
  schedule.run({}, modelPhase_);
  for (int dom = 0; dom < system_->numDomains(); ++dom) sharedPositions_.push_back(system_->localPositions(dom));
  for (int sh = 0; sh < system_->numShapes(); ++sh) sharedTransforms_.push_back(system_->procrustesTransform(sh));
  sharedState_ = schedule.optimizer().state();
  sharedProgress_ = schedule.progress();
  sharedPlan_ = schedule.phases();
  samples_ = schedule.surfaceSamples();
  sharedReady_ = true;
  sharedSeconds_ = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

template <unsigned D>
Statistics PermutationRunner<D>::compute(int k, std::vector<int>& permutation) {
  if (!sharedReady_) setupShared();
  const int N = system_->numShapes();
  Statistics st;
  if (o_.test == PermutationTestKind::GroupTrend && haveTrends_) {
    // the correspondences do not depend on the group labels: permute the labels only
    permutation = k == 0 ? trends_.group : permutedLabels(trends_.group, o_.seed, k);
    st.values = {{"slope", t2Of(trends_.slopeScores, permutation)},
                 {"intercept", t2Of(trends_.interceptScores, permutation)}};
    return st;
  }
  ScheduleOptions ok = options_;
  const ShapeModelInput& in = options_.shapeModelInput;
  if (o_.test == PermutationTestKind::Regression) {
    permutation = permutationOf(N, o_.seed, k);
    for (int n = 0; n < N; ++n) ok.shapeModelInput.explanatory[std::size_t(n)] = in.explanatory[std::size_t(permutation[std::size_t(n)])];
  } else if (o_.test == PermutationTestKind::RandomEffects) {
    permutation = permutationOf(N, o_.seed, k);
    for (int n = 0; n < N; ++n) ok.shapeModelInput.subjects[std::size_t(n)] = in.subjects[std::size_t(permutation[std::size_t(n)])];
  } else {
    permutation = permutationOf(N, o_.seed, 0);
  }
  system_->setAllLocalPositions(sharedPositions_, /*project=*/false);
  for (int sh = 0; sh < N; ++sh) system_->setProcrustesTransform(sh, sharedTransforms_[std::size_t(sh)]);
  Schedule<D> schedule(*system_, ok, /*initializeOnly=*/false, features_);
  schedule.setDomainNames(names_);
  schedule.setSurfaceSamples(samples_);
  // this schedule starts with the final particle counts: its plan has no split rounds, so its
  // shape-model phase has another index than in the shared run
  ScheduleProgress progress;
  progress.phaseIndex = schedule.shapeModelPhase();
  progress.totalIterations = sharedProgress_.totalIterations;
  if (progress.phaseIndex < 0 || schedule.phases()[std::size_t(progress.phaseIndex)].settings.iterations !=
                                     sharedPlan_[std::size_t(modelPhase_)].settings.iterations)
    throw Error("permute: the permutation's schedule differs from the shared run's");
  schedule.restore(progress, sharedState_);
  schedule.run();
  if (o_.keepParticles)
    detail::writeParticleFiles<D>(*system_, s_.inputs, (fs::path(dir_) / "particles" / fs::path(permFileName(k)).stem()).string(), "");
  const FittedShapeModel fit = schedule.fitShapeModel();
  const double unit = schedule.shapeSpaceUnit();
  if (k == 0) {  // the model of the data as given, as pssm-optimize would write it
    const std::string out = (fs::path(dir_) / "unpermuted").string();
    std::vector<std::string> local, world;
    detail::writeParticleFiles<D>(*system_, s_.inputs, out, "", &local, &world);
    writeTimeModelOutputs(fit, detail::timeModelOutputInfo(*system_, s_, out, "", unit));
  }
  if (o_.test == PermutationTestKind::Regression) {
    Vector t(N);
    for (int n = 0; n < N; ++n) t(n) = ok.shapeModelInput.explanatory[std::size_t(n)];
    const ModeRegressionResult r = modeRegression(fit.shapes, t, o_.modes);
    st.values = {{"F", r.fStatistic}};
    st.extra = {{"r_squared", r.rSquared}, {"p_parametric", r.pParametric}, {"modes_used", r.modes}};
    return st;
  }
  const auto* lme = dynamic_cast<const MixedEffectsShapeModel*>(fit.model.get());
  if (!lme) throw Error("permute: the fitted shape model is not the mixed-effects model");
  if (o_.test == PermutationTestKind::RandomEffects) {
    st.values = {{"v_epsilon", lme->vEpsilon() * unit * unit}};
    return st;
  }
  trends_ = groupTrendData(*lme, o_.groups, o_.modes);
  haveTrends_ = true;
  permutation = trends_.group;
  st.values = {{"slope", t2Of(trends_.slopeScores, trends_.group)},
               {"intercept", t2Of(trends_.interceptScores, trends_.group)}};
  st.extra = {{"groups", trends_.labels}, {"individuals", trends_.group.size()}};
  return st;
}

json readJsonFile(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw IOError("cannot read " + path);
  try {
    return json::parse(in);
  } catch (const json::exception& e) {
    throw ParseError(path, 0, "", std::string("not a permutation result file: ") + e.what());
  }
}

template <unsigned D>
bool PermutationRunner<D>::havePermFile(int k) const {
  const fs::path p = fs::path(dir_) / "permutations" / permFileName(k);
  if (!fs::exists(p)) return false;
  const json j = readJsonFile(p.string());
  if (j.value("configuration", std::string()) != config_)
    throw InvalidArgument(p.string() + " was written by another configuration (parameters, test, modes, seed or "
                          "groups differ): use another --output-dir");
  return true;
}

json statisticsJson(const Statistics& st) {
  json v = json::object();
  for (const auto& [name, value] : st.values) v[name] = value;
  return v;
}

template <unsigned D>
void PermutationRunner<D>::writePermFile(int k, const Statistics& st, const std::vector<int>& permutation) const {
  json j = {{"configuration", config_}, {"test", permutationTestName(o_.test)}, {"k", k},
            {"statistics", statisticsJson(st)}, {"permutation", permutation}};
  if (!st.extra.empty()) j["extra"] = st.extra;
  const fs::path dir = fs::path(dir_) / "permutations";
  fs::create_directories(dir);
  writeFileAtomically((dir / permFileName(k)).string(), [&](std::ostream& out) { out << j.dump(1) << '\n'; });
}

template <unsigned D>
PermutationShardSummary PermutationRunner<D>::run() {
  config_ = fnv1a(configurationText(params_, o_));
  fs::create_directories(dir_);
  std::vector<int> todo;
  PermutationShardSummary sum;
  for (int k = o_.shard; k <= o_.permutations; k += o_.shards) {
    if (havePermFile(k)) ++sum.reused;
    else todo.push_back(k);
  }
  // group-trend reuses permutation 0's optimization: compute it first when it is ours
  if (o_.test == PermutationTestKind::GroupTrend && !todo.empty() && todo.front() != 0) todo.insert(todo.begin(), -1);
  const json cfg = {{"configuration", config_}, {"test", permutationTestName(o_.test)},
                    {"permutations", o_.permutations}, {"modes", o_.modes}, {"seed", o_.seed},
                    {"parameter_file", s_.parameterFile}, {"shapes", s_.numberOfShapes()},
                    {"shard", std::to_string(o_.shard + 1) + "/" + std::to_string(o_.shards)}};
  writeFileAtomically((fs::path(dir_) / "permute_config.json").string(),
                      [&](std::ostream& out) { out << cfg.dump(1) << '\n'; });
  if (sum.reused > 0) log::info("permute: " + std::to_string(sum.reused) + " permutations found in " + dir_ + " (resumed)");
  Progress progress("permute", todo.size(), o_.showProgress ? Progress::Style::Auto : Progress::Style::Silent);
  std::vector<double> seconds;
  std::size_t done = 0;
  for (int k : todo) {
    const auto t0 = std::chrono::steady_clock::now();
    const bool first = !sharedReady_;
    std::vector<int> permutation;
    const Statistics st = compute(std::max(k, 0), permutation);
    if (k >= 0) {
      writePermFile(k, st, permutation);
      ++sum.computed;
    }
    // the permutation's own time (the shared phases run inside the first call)
    const double sec = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count() -
                       (first ? sharedSeconds_ : 0.0);
    seconds.push_back(sec);
    std::string detail = "k " + std::to_string(std::max(k, 0));
    for (const auto& [name, v] : st.values) detail += " " + name + " " + formatDouble(v);
    progress.update(++done, detail);
  }
  progress.finish();
  double total = 0;
  for (double x : seconds) total += x;
  sum.sharedSeconds = sharedSeconds_;
  sum.secondsPerPermutation = seconds.empty() ? 0.0 : total / double(seconds.size());
  const json timing = {{"shared_seconds", sum.sharedSeconds}, {"computed", sum.computed}, {"reused", sum.reused},
                       {"seconds_per_permutation", sum.secondsPerPermutation}, {"seconds", seconds}};
  const std::string timingName =
      o_.shards == 1 ? "permute_timing.json"
                     : "permute_timing_" + std::to_string(o_.shard + 1) + "-of-" + std::to_string(o_.shards) + ".json";
  writeFileAtomically((fs::path(dir_) / timingName).string(),
                      [&](std::ostream& out) { out << timing.dump(1) << '\n'; });
  // complete when every k is in this directory (one shard, or shards writing into one directory)
  bool all = o_.mergeWhenComplete;
  for (int k = 0; k <= o_.permutations && all; ++k) all = fs::exists(fs::path(dir_) / "permutations" / permFileName(k));
  if (all) {
    mergePermutationShards({dir_}, dir_);
    sum.complete = true;
  }
  return sum;
}

json resultBlock(const std::vector<double>& values, bool largerExtreme) {
  const double observed = values[0];
  int exceed = 0;
  double lo = std::numeric_limits<double>::infinity(), hi = -lo;
  const double tol = 1e-10 * std::max(std::abs(observed), 1e-300);
  for (std::size_t k = 1; k < values.size(); ++k) {
    const double v = values[k];
    lo = std::min(lo, v);
    hi = std::max(hi, v);
    if (largerExtreme ? v >= observed - tol : v <= observed + tol) ++exceed;
  }
  const int P = int(values.size()) - 1;
  return {{"statistic", observed}, {"p_value", permutationPValue(exceed, P)}, {"permutations", P},
          {"as_extreme", exceed}, {"null_min", lo}, {"null_max", hi}};
}

}  // namespace

PermutationShardSummary runPermutationShard(const OptimizeSettings& settings, const Parameters& params,
                                            const PermutationTestOptions& options, const std::string& outputDir) {
  validatePermutationTestOptions(options);
  if (detail::runDimension(settings) == 2) return PermutationRunner<2>(settings, params, options, outputDir).run();
  return PermutationRunner<3>(settings, params, options, outputDir).run();
}

void mergePermutationShards(const std::vector<std::string>& shardDirs, const std::string& outputDir) {
  if (shardDirs.empty()) throw InvalidArgument("merge: no shard directories");
  std::map<int, json> byK;
  std::map<int, std::string> fileOfK;
  std::string config, test;
  int permutations = -1, modes = 0;
  for (const auto& dir : shardDirs) {
    const fs::path cfgPath = fs::path(dir) / "permute_config.json";
    if (!fs::exists(cfgPath)) throw InvalidArgument(dir + ": not a pssm-permute output directory (no permute_config.json)");
    const json cfg = readJsonFile(cfgPath.string());
    if (config.empty()) {
      config = cfg.at("configuration").get<std::string>();
      test = cfg.at("test").get<std::string>();
      permutations = cfg.at("permutations").get<int>();
      modes = cfg.at("modes").get<int>();
    } else if (cfg.at("configuration").get<std::string>() != config) {
      throw InvalidArgument(cfgPath.string() + ": another configuration than " + shardDirs.front() +
                            " (parameters, test, modes, seed or groups differ)");
    } else if (cfg.at("permutations").get<int>() != permutations) {
      throw InvalidArgument(cfgPath.string() + ": " + std::to_string(cfg.at("permutations").get<int>()) +
                            " permutations, " + shardDirs.front() + " has " + std::to_string(permutations));
    }
    const fs::path pdir = fs::path(dir) / "permutations";
    if (!fs::exists(pdir)) continue;
    std::vector<fs::path> files;
    for (const auto& e : fs::directory_iterator(pdir))
      if (e.path().extension() == ".json" && e.path().filename().string().rfind("perm_", 0) == 0) files.push_back(e.path());
    std::sort(files.begin(), files.end());
    for (const auto& f : files) {
      json j = readJsonFile(f.string());
      if (j.value("configuration", std::string()) != config)
        throw InvalidArgument(f.string() + ": another configuration than " + shardDirs.front());
      const int k = j.at("k").get<int>();
      if (k > permutations) continue;  // from a run with more permutations
      auto it = byK.find(k);
      if (it != byK.end()) {
        if (it->second.at("statistics") != j.at("statistics"))
          throw InvalidArgument(f.string() + " and " + fileOfK[k] + " disagree on permutation " + std::to_string(k));
        continue;
      }
      fileOfK[k] = f.string();
      byK.emplace(k, std::move(j));
    }
  }
  std::vector<int> missing;
  for (int k = 0; k <= permutations; ++k)
    if (!byK.count(k)) missing.push_back(k);
  if (!missing.empty()) {
    std::string list;
    for (std::size_t i = 0; i < std::min<std::size_t>(missing.size(), 10); ++i) list += (i ? ", " : "") + std::to_string(missing[i]);
    if (missing.size() > 10) list += ", ...";
    throw InvalidArgument("merge: " + std::to_string(missing.size()) + " of the " + std::to_string(permutations + 1) +
                          " permutations are missing (k = " + list + "); run the shards that hold them (or --resume)");
  }
  const PermutationTestKind kind = permutationTestKind(test);
  const json& first = byK.at(0);
  std::vector<std::string> names;
  for (const auto& [name, v] : first.at("statistics").items()) names.push_back(name);
  // statistics are written in a fixed order by one program; keep that order (items() sorts)
  if (kind == PermutationTestKind::GroupTrend) names = {"slope", "intercept"};
  json result = {{"test", test}, {"permutations", permutations}, {"modes", modes},
                 {"statistic_definition", statisticDefinition(kind, modes)}, {"p_value_definition", pValueDefinition(kind)}};
  std::ostringstream csv;
  csv << "k";
  for (const auto& n : names) csv << ',' << n;
  csv << '\n';
  for (int k = 0; k <= permutations; ++k) {
    csv << k;
    for (const auto& n : names) csv << ',' << formatDouble17(byK.at(k).at("statistics").at(n).get<double>());
    csv << '\n';
  }
  for (const auto& n : names) {
    std::vector<double> values;
    for (int k = 0; k <= permutations; ++k) values.push_back(byK.at(k).at("statistics").at(n).get<double>());
    json block = resultBlock(values, largerIsExtreme(kind));
    if (kind == PermutationTestKind::GroupTrend) result[n] = block;
    else {
      result["statistic_name"] = n;
      for (auto& [key, v] : block.items()) result[key] = v;
    }
  }
  if (first.contains("extra")) result["unpermuted"] = first.at("extra");
  fs::create_directories(outputDir);
  writeFileAtomically((fs::path(outputDir) / "permutation_test.json").string(),
                      [&](std::ostream& out) { out << result.dump(1) << '\n'; });
  writeFileAtomically((fs::path(outputDir) / "null_distribution.csv").string(),
                      [&](std::ostream& out) { out << csv.str(); });
}

}  // namespace pssm
