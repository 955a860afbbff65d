// Tori: the cross-sectional regression cohort of Chapter 3 and the longitudinal mixed-effects
// cohort of Chapter 4 (see docs/algorithms/synthetic-cohorts.md for the formulas).
#include <algorithm>
#include <cmath>

#include "FamilyInternal.h"
#include "pssm/Generate/FDistribution.h"

namespace pssm::generate {

using detail::centerOf;
using detail::groupValue;
using detail::num;

namespace {

// Fixed (theta, phi) lattice on the torus: theta_k = 2 pi (k + 1/2) / n, phi_k = 2 pi frac(k g),
// g = (sqrt(5) - 1) / 2. The same parameter values on every torus.
PointMatrix torusPoints(const Torus& t, int n) {
  PointMatrix p(n, 3);
  const double g = 0.5 * (std::sqrt(5.0) - 1.0);
  for (int k = 0; k < n; ++k) {
    const double theta = 2.0 * M_PI * (k + 0.5) / n;
    const double frac = k * g - std::floor(k * g);
    p.row(k) = t.point(theta, 2.0 * M_PI * frac).transpose();
  }
  return p;
}

void addTorus(Cohort& c, ShapeRecord r, const Vector3& center, double R, double rr, int points) {
  if (!(rr > 0) || !(rr < R))
    throw InvalidArgument("shape " + r.name + ": drawn radii R=" + num(R) + ", r=" + num(rr) +
                          " do not make a torus (need 0 < r < R); change the radii, noise or seed");
  auto torus = std::make_shared<Torus>(center, R, rr);
  r.points = torusPoints(*torus, points);
  r.shape3 = torus;
  c.shapes.push_back(std::move(r));
}

double centredSquares(const std::vector<double>& v) {
  double mean = 0, s = 0;
  for (double x : v) mean += x;
  mean /= static_cast<double>(v.size());
  for (double x : v) s += (x - mean) * (x - mean);
  return s;
}

// Residual sum of squares of y regressed on t (with intercept).
double residualSquares(const std::vector<double>& t, const std::vector<double>& y) {
  const size_t n = t.size();
  double mt = 0, my = 0;
  for (size_t i = 0; i < n; ++i) {
    mt += t[i];
    my += y[i];
  }
  mt /= n;
  my /= n;
  double stt = 0, sty = 0, syy = 0;
  for (size_t i = 0; i < n; ++i) {
    stt += (t[i] - mt) * (t[i] - mt);
    sty += (t[i] - mt) * (y[i] - my);
    syy += (y[i] - my) * (y[i] - my);
  }
  return stt > 0 ? syy - sty * sty / stt : syy;
}

double crossCentred(const std::vector<double>& a, const std::vector<double>& b) {
  double ma = 0, mb = 0, s = 0;
  for (size_t i = 0; i < a.size(); ++i) {
    ma += a[i];
    mb += b[i];
  }
  ma /= a.size();
  mb /= b.size();
  for (size_t i = 0; i < a.size(); ++i) s += (a[i] - ma) * (b[i] - mb);
  return s;
}

}  // namespace

/// Combined R^2 of equation (7): 1 - (SSerr_R + SSerr_r) / (SStot_R + SStot_r).
double combinedR2(const std::vector<double>& t, const std::vector<double>& R, const std::vector<double>& r) {
  const double err = residualSquares(t, R) + residualSquares(t, r);
  const double tot = centredSquares(R) + centredSquares(r);
  return tot > 0 ? 1.0 - err / tot : 0.0;
}

void drawTori(const GenerateOptions& o, Random& rng, Cohort& c) {
  const int n = o.count;
  const std::string prefix = o.prefix.empty() ? familyName(o.family) : o.prefix;
  const double target = targetR2ForPValue(o.pValue, n, 2);
  if (!(target * (n - 1) > 1.0))
    throw InvalidArgument("torus: the target R^2 " + num(target) + " for p = " + num(o.pValue) + " with " +
                          std::to_string(n) + " shapes is below 1/(n-1), the expected R^2 of pure noise");
  std::vector<double> t(static_cast<size_t>(n)), zR(t.size()), zr(t.size());
  for (auto& x : t) x = detail::uniform(rng, o.tMin, o.tMax);
  for (size_t k = 0; k < t.size(); ++k) {
    zR[k] = detail::normal(rng, 0, 1);
    zr[k] = detail::normal(rng, 0, 1);
  }
  // Noise variance that makes E[SSreg] / E[SStot] the target, given the drawn t:
  // sigma_k^2 = slope_k^2 S_tt (1 - R^2) / (R^2 (n - 1) - 1); proportional to each slope^2, so R
  // and r share the same expected R^2 and equation (7) has it too.
  const double stt = centredSquares(t);
  const double factor = stt * (1.0 - target) / (target * (n - 1) - 1.0);
  const double sdR = std::fabs(o.RSlope) * std::sqrt(factor), sdr = std::fabs(o.rSlope) * std::sqrt(factor);
  std::vector<double> eR(t.size()), er(t.size());
  for (size_t k = 0; k < t.size(); ++k) {
    eR[k] = sdR * zR[k];
    er[k] = sdr * zr[k];
  }
  double scale = 1.0;
  if (o.exactR2) {
    // scale s of the noise with 1 - s^2 E / (A + 2 s B + s^2 C) = target exactly
    std::vector<double> trendR(t.size()), trendr(t.size());
    for (size_t k = 0; k < t.size(); ++k) {
      trendR[k] = o.RSlope * t[k];
      trendr[k] = o.rSlope * t[k];
    }
    const double A = centredSquares(trendR) + centredSquares(trendr);
    const double B = crossCentred(trendR, eR) + crossCentred(trendr, er);
    const double C = centredSquares(eR) + centredSquares(er);
    const double E = residualSquares(t, eR) + residualSquares(t, er);
    const double q = 1.0 - target;
    const double a2 = E - q * C, a1 = -2.0 * q * B, a0 = -q * A;
    if (!(a2 > 0) || !(A > 0))
      throw NumericalError("torus: the drawn noise cannot reach the target R^2 exactly (seed " +
                           std::to_string(o.seed) + "); use another seed or <torus_exact_r2>0</torus_exact_r2>");
    scale = (-a1 + std::sqrt(a1 * a1 - 4.0 * a2 * a0)) / (2.0 * a2);
  }
  std::vector<double> R(t.size()), r(t.size());
  for (size_t k = 0; k < t.size(); ++k) {
    R[k] = o.RIntercept + o.RSlope * t[k] + scale * eR[k];
    r[k] = o.rIntercept + o.rSlope * t[k] + scale * er[k];
  }
  const double realized = combinedR2(t, R, r);
  const double T = realized / ((1.0 - realized) / (n - 2));
  c.summary = {{"target_r2", num(target)},
               {"f_critical", num(fQuantile(1.0 - o.pValue, 1, n - 2))},
               {"noise_sd_R", num(scale * sdR)},
               {"noise_sd_r", num(scale * sdr)},
               {"realized_r2", num(realized)},
               {"realized_f", num(T)},
               {"realized_p_value", num(1.0 - fCdf(T, 1, n - 2))}};
  c.valueColumns = {"t", "R", "r"};
  const Vector3 center = centerOf<3>(o);
  for (int k = 0; k < n; ++k) {
    ShapeRecord s;
    s.name = shapeName(prefix, k, n);
    s.group = groupOf(k, n, o.groups);
    s.values = {t[k], R[k], r[k]};
    addTorus(c, std::move(s), center, R[k], r[k], o.groundTruthPoints);
  }
}

void drawLongitudinalTori(const GenerateOptions& o, Random& rng, Cohort& c) {
  const int m = o.count;
  const std::string prefix = o.prefix.empty() ? familyName(o.family) : o.prefix;
  const Vector3 center = centerOf<3>(o);
  c.longitudinal = true;
  c.valueColumns = {"R", "r", "b_R_slope", "b_R_intercept", "b_r_slope", "b_r_intercept"};
  const int width = std::max(2, static_cast<int>(std::to_string(std::max(0, m - 1)).size()));
  int redrawn = 0;
  for (int i = 0; i < m; ++i) {
    const int g = groupOf(i, m, o.groups);
    const double aRs = groupValue(o.fixedR, g, 2, 0), aRi = groupValue(o.fixedR, g, 2, 1);
    const double ars = groupValue(o.fixedr, g, 2, 0), ari = groupValue(o.fixedr, g, 2, 1);
    std::string sid = std::to_string(i);
    sid = std::string(static_cast<size_t>(std::max(0, width - static_cast<int>(sid.size()))), '0') + sid;
    // An individual whose draws give an invalid torus (r <= 0 or r >= R) at any time point is
    // drawn again as a whole: the model is truncated to valid tori.
    std::vector<ShapeRecord> rows;
    for (int attempt = 0;; ++attempt) {
      if (attempt == 1000)
        throw InvalidArgument("individual " + std::to_string(i) +
                              ": no valid torus trajectory in 1000 draws; change the fixed effects, sds or times");
      int ni;
      if (o.timePointsRange.size() == 2) ni = detail::uniformInt(rng, o.timePointsRange[0], o.timePointsRange[1]);
      else ni = o.timePoints.size() == 1 ? o.timePoints[0] : o.timePoints[static_cast<size_t>(i)];
      std::vector<double> times(static_cast<size_t>(ni));
      for (int j = 0; j < ni; ++j)
        times[j] = o.timeValues.empty() ? detail::uniform(rng, o.timeMin, o.timeMax) : o.timeValues[static_cast<size_t>(j)];
      std::sort(times.begin(), times.end());
      const double bRs = detail::normal(rng, 0, o.randomEffectSd), bRi = detail::normal(rng, 0, o.randomEffectSd);
      const double brs = detail::normal(rng, 0, o.randomEffectSd), bri = detail::normal(rng, 0, o.randomEffectSd);
      rows.clear();
      bool valid = true;
      for (int j = 0; j < ni; ++j) {
        const double tij = times[static_cast<size_t>(j)];
        const double R = (aRs + bRs) * tij + (aRi + bRi) + detail::normal(rng, 0, o.errorSd);
        const double r = (ars + brs) * tij + (ari + bri) + detail::normal(rng, 0, o.errorSd);
        valid = valid && r > 0 && r < R;
        ShapeRecord s;
        s.name = prefix + "_s" + sid + "_t" + std::to_string(j);
        s.group = g;
        s.subject = i;
        s.time = tij;
        s.values = {R, r, bRs, bRi, brs, bri};
        rows.push_back(std::move(s));
      }
      if (valid) break;
      ++redrawn;
    }
    for (auto& s : rows) {
      const double R = s.values[0], r = s.values[1];
      addTorus(c, std::move(s), center, R, r, o.groundTruthPoints);
    }
  }
  c.summary = {{"redrawn_individuals", std::to_string(redrawn)}};
}

}  // namespace pssm::generate
