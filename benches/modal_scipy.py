"""scipy's eigsh (ARPACK, shift-invert) on the matrices stayrail exported, for comparison.

Usage: python3 benches/modal_scipy.py DIR COUNT [SIGMA_HZ]

DIR holds K.mtx and M.mtx (Matrix Market, from stayrail's export_matrices) and, if
present, stayrail_modes.csv (stayrail's frequencies, compared mode by mode). The lowest
COUNT eigenpairs of K x = w^2 M x are computed with sigma = (2 pi SIGMA_HZ)^2 (default 0:
the eigenvalues nearest zero, i.e. the lowest, since K is positive definite).
"""
import csv
import os
import sys
import time

import numpy as np
import scipy.io
import scipy.sparse.linalg as sla


def main():
    d, k = sys.argv[1], int(sys.argv[2])
    sigma = (2 * np.pi * float(sys.argv[3])) ** 2 if len(sys.argv) > 3 else 0.0
    K = scipy.io.mmread(os.path.join(d, "K.mtx")).tocsc()
    M = scipy.io.mmread(os.path.join(d, "M.mtx")).tocsc()
    t0 = time.perf_counter()
    vals = sla.eigsh(K, k=k, M=M, sigma=sigma, which="LM", return_eigenvectors=True)[0]
    t = time.perf_counter() - t0
    f = np.sort(np.sqrt(np.maximum(vals, 0.0)) / (2 * np.pi))
    print(f"scipy eigsh: {k} modes of {K.shape[0]} DOFs, f1 = {f[0]:.5f} Hz, f{k} = {f[-1]:.5f} Hz")
    print(f"scipy seconds: {t:.3f}")
    ours = os.path.join(d, "stayrail_modes.csv")
    if os.path.exists(ours):
        with open(ours) as fh:
            fs = np.array([float(r["freq_hz"]) for r in csv.DictReader(fh)])
        n = min(len(fs), len(f))
        diff = np.max(np.abs(fs[:n] - f[:n]) / f[:n])
        print(f"max relative difference of the {n} frequencies, stayrail vs scipy: {diff:.2e}")


if __name__ == "__main__":
    main()
