#!/usr/bin/python3
"""Independent scikit-learn reference for the sparse linear fits (retarget/sparse.h).

Usage: sparse_reference.py IN_DIR OUT_DIR
IN_DIR holds, for each problem NAME listed in problems.txt ("NAME l1_ratio positive" lines),
NAME_X.txt (l x D), NAME_y.txt (l values, one a line) and NAME_lambdas.txt (K penalties).
OUT_DIR receives NAME_W.txt (K x D coefficients), NAME_b.txt (K biases), NAME_F.txt (K x l
fitted values on the rows) and NAME_loo.txt (l x K: y_i minus the prediction at row i of the fit
without row i, refitted from scratch by scikit-learn).
scikit-learn's Lasso (l1_ratio 1) and ElasticNet minimize
  1/(2l) |y - X w - b|^2 + alpha (l1_ratio |w|_1 + (1 - l1_ratio)/2 |w|^2)
with fit_intercept=True; shares no code with the C++.
"""
import sys
import warnings

import numpy as np
from sklearn.exceptions import ConvergenceWarning
from sklearn.linear_model import ElasticNet, Lasso


def fit(X, y, lam, l1_ratio, positive):
    kw = dict(alpha=lam, fit_intercept=True, tol=1e-14, max_iter=10**7, positive=positive)
    if l1_ratio == 1.0:
        m = Lasso(**kw)
    else:
        m = ElasticNet(l1_ratio=l1_ratio, **kw)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", ConvergenceWarning)
        m.fit(X, y)
    return m


def main():
    src, out = sys.argv[1], sys.argv[2]
    with open(f"{src}/problems.txt") as f:
        problems = [line.split() for line in f if line.strip()]
    for name, l1, pos in problems:
        l1_ratio, positive = float(l1), pos == "1"
        X = np.loadtxt(f"{src}/{name}_X.txt", ndmin=2)
        y = np.loadtxt(f"{src}/{name}_y.txt", ndmin=1)
        lambdas = np.loadtxt(f"{src}/{name}_lambdas.txt", ndmin=1)
        W, b, F = [], [], []
        for lam in lambdas:
            m = fit(X, y, lam, l1_ratio, positive)
            W.append(m.coef_)
            b.append(m.intercept_)
            F.append(m.predict(X))
        loo = np.zeros((X.shape[0], len(lambdas)))
        for i in range(X.shape[0]):
            keep = np.arange(X.shape[0]) != i
            for k, lam in enumerate(lambdas):
                m = fit(X[keep], y[keep], lam, l1_ratio, positive)
                loo[i, k] = y[i] - m.predict(X[i:i + 1])[0]
        np.savetxt(f"{out}/{name}_W.txt", np.array(W), fmt="%.17g")
        np.savetxt(f"{out}/{name}_b.txt", np.array(b), fmt="%.17g")
        np.savetxt(f"{out}/{name}_F.txt", np.array(F), fmt="%.17g")
        np.savetxt(f"{out}/{name}_loo.txt", loo, fmt="%.17g")


if __name__ == "__main__":
    main()
