#!/usr/bin/python3
"""Reference epsilon-SVR for tests/retarget_svr_reference_test.cpp: scikit-learn's libsvm.

Usage: svr_reference.py IN.json OUT.json

IN.json:  {"cases": [{"K": [[...] l rows], "y": [l], "K_test": [[...] m rows of l],
                      "C": c, "epsilon": e, "tol": t}, ...]}
OUT.json: {"cases": [{"coef": [l, zeros off the support], "bias": b,
                      "train": [l predictions], "test": [m predictions]}, ...],
           "sklearn": version}
Exit status 3 when NumPy or scikit-learn cannot be imported (the test skips on it).
"""
import json
import sys


def main():
    if len(sys.argv) != 3:
        sys.stderr.write("usage: svr_reference.py IN.json OUT.json\n")
        return 1
    try:
        import numpy as np
        import sklearn
        from sklearn.svm import SVR
    except ImportError as e:  # reported to the test, which skips
        sys.stderr.write("svr_reference.py: cannot import: %s\n" % e)
        return 3
    with open(sys.argv[1]) as f:
        spec = json.load(f)
    out = []
    for case in spec["cases"]:
        K = np.asarray(case["K"], dtype=float)
        y = np.asarray(case["y"], dtype=float)
        K_test = np.asarray(case["K_test"], dtype=float).reshape(-1, K.shape[0])
        model = SVR(kernel="precomputed", C=case["C"], epsilon=case["epsilon"],
                    tol=case["tol"], max_iter=-1)
        model.fit(K, y)
        coef = np.zeros(K.shape[0])
        coef[model.support_] = model.dual_coef_[0]
        out.append({
            "coef": coef.tolist(),
            "bias": float(model.intercept_[0]),
            "train": model.predict(K).tolist(),
            "test": model.predict(K_test).tolist() if K_test.shape[0] else [],
        })
    with open(sys.argv[2], "w") as f:
        json.dump({"cases": out, "sklearn": sklearn.__version__}, f)
    return 0


if __name__ == "__main__":
    sys.exit(main())
