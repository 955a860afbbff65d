#!/usr/bin/python3
"""Make the mixed-effects fixtures of TimeShapeModelsTest once (see README.md here).

Data: synthetic longitudinal coordinates drawn from y_i = X_i (alpha + b_i) + e_i with X_i = [1, t],
b_i ~ N(0, D), e_i ~ N(0, sigma^2 I) (dissertation Ch. 4 eq. 6). Each coordinate (row) is fitted
independently by statsmodels' MixedLM with a random intercept and slope per subject, by maximum
likelihood (reml=False), which is what the EM of Ch. 4 §3.2 estimates.

Run from this folder with Debian's python3-statsmodels: /usr/bin/python3 make_fixtures.py
"""
import sys
import warnings

import numpy as np
import scipy
import statsmodels
import statsmodels.api as sm


def fmt(v):
    return repr(float(v))


def make_case(rng, subject_visits, shuffle, rows):
    subjects, ts = [], []
    for i, k in enumerate(subject_visits):
        t = np.sort(rng.uniform(2.0, 10.0, size=k))
        subjects += ["s%02d" % i] * k
        ts += list(t)
    subjects, ts = np.array(subjects), np.array(ts)
    order = rng.permutation(len(ts)) if shuffle else np.arange(len(ts))
    subjects, ts = subjects[order], ts[order]
    ys = []
    for (a0, a1, sigma, d0, d1, rho) in rows:
        D = np.array([[d0 * d0, rho * d0 * d1], [rho * d0 * d1, d1 * d1]])
        L = np.linalg.cholesky(D)
        b = {s: L @ rng.standard_normal(2) for s in np.unique(subjects)}
        y = np.array([a0 + a1 * t + b[s][0] + b[s][1] * t + sigma * rng.standard_normal()
                      for s, t in zip(subjects, ts)])
        ys.append(y)
    return subjects, ts, ys


def marginal_loglike(y, X, groups, alpha, s2, D):
    """The ML log-likelihood, written out here to confirm what statsmodels' numbers mean."""
    ll = 0.0
    for g in np.unique(groups):
        idx = groups == g
        Xi, yi = X[idx], y[idx]
        V = s2 * np.eye(len(yi)) + Xi @ D @ Xi.T
        r = yi - Xi @ alpha
        sign, logdet = np.linalg.slogdet(V)
        ll += -0.5 * (len(yi) * np.log(2 * np.pi) + logdet + r @ np.linalg.solve(V, r))
    return ll


def fit_row(y, X, groups):
    model = sm.MixedLM(y, X, groups=groups, exog_re=X)
    # Two of statsmodels' optimizers with tight settings (its bfgs, cg and nm stop early on these
    # flat likelihoods); the fixture is the fit with the higher log-likelihood, and the
    # relative difference of their sigma^2 is recorded as the package's precision.
    settings = {"lbfgs": dict(pgtol=1e-14, factr=1.0), "powell": dict(xtol=1e-12, ftol=1e-14)}
    fits = []
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        for method, kw in settings.items():
            fits.append(model.fit(reml=False, method=method, maxiter=50000, **kw))
    assert any(f.converged for f in fits), "statsmodels did not converge"
    # L-BFGS at factr=1 may end with a line-search warning at machine precision: accept it when
    # the two optimizers agree on the log-likelihood.
    assert abs(fits[0].llf - fits[1].llf) < 1e-8, [f.llf for f in fits]
    best = max(fits, key=lambda f: f.llf)
    alpha = np.asarray(best.fe_params)
    s2 = float(best.scale)
    D = np.asarray(best.cov_re)
    # statsmodels' cov_re is the random-effects covariance itself (scaled by sigma^2): check that
    # its llf is the log-likelihood of (alpha, s2, cov_re), computed independently above.
    ll = marginal_loglike(y, X, groups, alpha, s2, D)
    assert abs(ll - best.llf) < 1e-8 * max(1.0, abs(ll)), (ll, best.llf)
    # random effects: the empirical Bayes (BLUP) D Z^T V^-1 (y - X alpha), checked against statsmodels
    re = {}
    for g in np.unique(groups):
        idx = groups == g
        Xi, yi = X[idx], y[idx]
        V = s2 * np.eye(len(yi)) + Xi @ D @ Xi.T
        re[g] = D @ Xi.T @ np.linalg.solve(V, yi - Xi @ alpha)
        assert np.allclose(re[g], np.asarray(best.random_effects[g]), rtol=1e-6, atol=1e-9)
    spread = max(abs(f.scale - s2) / s2 for f in fits)
    return alpha, s2, D, re, best.llf, spread


def write_case(name, subjects, ts, ys):
    X = np.column_stack([np.ones_like(ts), ts])
    with open(name + "_data.csv", "w") as f:
        f.write("subject,t," + ",".join("y%d" % r for r in range(len(ys))) + "\n")
        for n in range(len(ts)):
            f.write(subjects[n] + "," + fmt(ts[n]) + "," + ",".join(fmt(y[n]) for y in ys) + "\n")
    with open(name + "_fit.csv", "w") as f, open(name + "_random.csv", "w") as fr:
        f.write("row,intercept,slope,sigma2,d_intercept,d_cross,d_slope,loglike,optimizer_sigma2_spread\n")
        fr.write("row,subject,intercept,slope\n")
        for r, y in enumerate(ys):
            alpha, s2, D, re, llf, spread = fit_row(y, X, subjects)
            f.write(",".join([str(r), fmt(alpha[0]), fmt(alpha[1]), fmt(s2), fmt(D[0, 0]), fmt(D[0, 1]),
                              fmt(D[1, 1]), fmt(llf), fmt(spread)]) + "\n")
            for g in sorted(re):
                fr.write(",".join([str(r), g, fmt(re[g][0]), fmt(re[g][1])]) + "\n")
            print("%s row %d: alpha %s sigma2 %.6g D %s llf %.10g (optimizers: sigma2 within %.2g)"
                  % (name, r, alpha, s2, D.ravel(), llf, spread))


def main():
    print("python", sys.version.split()[0], "numpy", np.__version__, "scipy", scipy.__version__,
          "statsmodels", statsmodels.__version__)
    rng = np.random.default_rng(20240611)
    # (intercept, slope, sigma, sd(b0), sd(b1), corr(b0, b1)) per coordinate
    rows = [(30.0, 2.0, 0.5, 1.5, 0.4, 0.3),
            (15.0, -1.0, 0.3, 2.0, 0.25, -0.5),
            (0.0, 0.5, 0.4, 2.0, 0.6, 0.0),
            (-4.0, 0.0, 0.2, 0.8, 0.3, 0.6)]
    # balanced: 11 individuals x 3 time points, individual-major (the reference's layout)
    write_case("balanced", *make_case(rng, [3] * 11, False, rows))
    # unequal: 14 individuals with 1 to 5 visits, the shapes in shuffled order
    write_case("unequal", *make_case(rng, [2, 5, 3, 1, 4, 2, 3, 5, 1, 2, 4, 3, 2, 3], True, rows))


if __name__ == "__main__":
    main()
