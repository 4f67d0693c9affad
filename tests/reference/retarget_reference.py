#!/usr/bin/python3
"""Independent NumPy / scikit-learn reference for the retargeting math (retarget/README.md).

Usage: retarget_reference.py IN_DIR OUT_DIR
IN_DIR holds X.txt (N x D), labelled.txt (l 0-based rows), Y.txt (l x n) and params.txt
("name value" lines: alpha, beta, neighbors, C, epsilon, tol, degree, coef0, landmarks_small).
OUT_DIR receives W_laplacian.txt, W_lle.txt and F_<method>.txt for the 18 methods (m = N for the
kernels), F_<method>_untruncated.txt for rls rbf (dense formula on the untruncated K), and
F_rls-none-rbf-m<landmarks_small>.txt (Nystroem on farthest-point landmarks).
Written in NumPy from the contract's text only; shares no code with the C++.
"""
import sys

import numpy as np
from sklearn.svm import SVR


def sq_dists(A, B):
    # Sums of squared differences, as the contract says (no |a|^2 + |b|^2 - 2ab).
    return ((A[:, None, :] - B[None, :, :]) ** 2).sum(axis=2)


def knn(X, k):
    D2 = sq_dists(X, X)
    N = X.shape[0]
    idx = np.zeros((N, k), dtype=int)
    for i in range(N):
        d = D2[i].copy()
        d[i] = np.inf  # self excluded by index
        order = np.argsort(d, kind="stable")  # ties: lower index first
        idx[i] = order[:k]
    return idx, D2


def heat_W(X, k):
    idx, D2 = knn(X, k)
    N = X.shape[0]
    dists = np.array([np.sqrt(D2[i, j]) for i in range(N) for j in idx[i]])
    t = dists.mean()
    if t == 0:
        t = 1.0
    W = np.zeros((N, N))
    for i in range(N):
        for j in idx[i]:
            W[i, j] = np.exp(-D2[i, j] / (2 * t * t))
    return np.maximum(W, W.T)


def lle_W(X, k, reg):
    idx, _ = knn(X, k)
    N = X.shape[0]
    W = np.zeros((N, N))
    for i in range(N):
        C = X[idx[i]] - X[i]
        G = C @ C.T
        tr = np.trace(G)
        if tr > 0:
            w = np.linalg.solve(G + reg * tr * np.eye(k), np.ones(k))
        else:
            w = np.full(k, 1.0 / k)
        W[i, idx[i]] = w / w.sum()
    return W


def kernel(A, B, kind, gamma, coef0, degree):
    if kind == "linear":
        return A @ B.T
    if kind == "rbf":
        return np.exp(-gamma * sq_dists(A, B))
    return (gamma * (A @ B.T) + coef0) ** degree


def truncated_eig(K):
    lam, U = np.linalg.eigh((K + K.T) / 2)
    keep = lam > 1e-10 * lam.max()
    return lam[keep], U[:, keep]


def fps(X, selected, count):
    selected = list(selected)
    mind = np.min(sq_dists(X, X[selected]), axis=1)
    while len(selected) < count:
        j = int(np.argmax(mind))  # first maximum: ties to the lower index
        selected.append(j)
        mind = np.minimum(mind, sq_dists(X, X[[j]])[:, 0])
    return selected


def main():
    src, out = sys.argv[1], sys.argv[2]
    X = np.loadtxt(f"{src}/X.txt", ndmin=2)
    L = np.loadtxt(f"{src}/labelled.txt", dtype=int, ndmin=1)
    Y = np.loadtxt(f"{src}/Y.txt", ndmin=2)
    p = {}
    for line in open(f"{src}/params.txt"):
        name, value = line.split()
        p[name] = float(value)
    N, D = X.shape
    l = len(L)
    k = int(p["neighbors"])
    alpha, beta = p["alpha"], p["beta"]
    var = X.var()
    gamma = 1.0 / (D * var) if var > 0 else 1.0
    coef0, degree = p["coef0"], int(p["degree"])

    Wl = heat_W(X, k)
    Lap = np.diag(Wl.sum(axis=1)) - Wl
    Wlle = lle_W(X, k, 1e-3)
    IW = np.eye(N) - Wlle
    H = IW.T @ IW
    np.savetxt(f"{out}/W_laplacian.txt", Wl, fmt="%.17g")
    np.savetxt(f"{out}/W_lle.txt", Wlle, fmt="%.17g")
    Ms = {"none": np.zeros((N, N)), "laplacian": Lap, "lle": H}
    J = np.zeros((N, N))
    J[L, L] = 1.0
    YN = np.zeros((N, Y.shape[1]))
    YN[L] = Y

    def dense_kernel_rls(K, M, b_eff):
        # [J K + alpha I + beta' M K, J 1; 1^T J K, l] [a; b] = [J Y; 1^T J Y]
        A = np.zeros((N + 1, N + 1))
        A[:N, :N] = J @ K + alpha * np.eye(N) + b_eff * M @ K
        A[:N, N] = J @ np.ones(N)
        A[N, :N] = np.ones(N) @ J @ K
        A[N, N] = l
        rhs = np.vstack([J @ YN, np.ones(N) @ J @ YN])
        s = np.linalg.solve(A, rhs)
        return K @ s[:N] + s[N]

    for reg, M in Ms.items():
        b_eff = 0.0 if reg == "none" else beta * l / N
        r = b_eff / alpha
        for kind in ["linear", "rbf", "poly"]:
            # Features with K ~= Phi Phi^T (linear: X itself).
            if kind == "linear":
                Phi = X
            else:
                K = kernel(X, X, kind, gamma, coef0, degree)
                lam, U = truncated_eig(K)
                Phi = U * np.sqrt(lam)  # rows phi(x_i), Phi Phi^T = U_r Lam_r U_r^T
            # rls
            if kind == "linear":
                Z = np.hstack([X, np.ones((N, 1))])
                A = Z[L].T @ Z[L] + b_eff * Z.T @ M @ Z
                A[:D, :D] += alpha * np.eye(D)
                s = np.linalg.solve(A, Z[L].T @ Y)
                F = Z @ s
            else:
                F = dense_kernel_rls(Phi @ Phi.T, M, b_eff)
                if kind == "rbf":
                    np.savetxt(f"{out}/F_rls-{reg}-{kind}_untruncated.txt",
                               dense_kernel_rls(K, M, b_eff), fmt="%.17g")
            np.savetxt(f"{out}/F_rls-{reg}-{kind}.txt", F, fmt="%.17g")
            # svr on the deformed kernel kt = phi^T (I + r Phi^T M Phi)^{-1} phi
            m = Phi.shape[1]
            Minv = np.linalg.inv(np.eye(m) + r * Phi.T @ M @ Phi)
            Kt = Phi @ Minv @ Phi.T
            Kt = (Kt + Kt.T) / 2
            F = np.zeros((N, Y.shape[1]))
            for j in range(Y.shape[1]):
                svr = SVR(kernel="precomputed", C=p["C"], epsilon=p["epsilon"], tol=p["tol"])
                svr.fit(Kt[np.ix_(L, L)], Y[:, j])
                F[:, j] = svr.predict(Kt[:, L])
            np.savetxt(f"{out}/F_svr-{reg}-{kind}.txt", F, fmt="%.17g")

    # Nystroem on m < N landmarks: labelled first, then farthest-point sampling.
    m = int(p["landmarks_small"])
    S = fps(X, list(L), m)
    Kss = kernel(X[S], X[S], "rbf", gamma, coef0, degree)
    lam, U = truncated_eig(Kss)
    Phi = kernel(X, X[S], "rbf", gamma, coef0, degree) @ U / np.sqrt(lam)
    Z = np.hstack([Phi, np.ones((N, 1))])
    A = Z[L].T @ Z[L]
    A[:-1, :-1] += alpha * np.eye(Phi.shape[1])
    s = np.linalg.solve(A, Z[L].T @ Y)
    np.savetxt(f"{out}/F_rls-none-rbf-m{m}.txt", Z @ s, fmt="%.17g")
    np.savetxt(f"{out}/landmarks_m{m}.txt", np.array(S), fmt="%d")


if __name__ == "__main__":
    main()
