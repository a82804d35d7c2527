"""Benchmark: decoupling.identify.frf against a per-pair scipy.signal.csd path.

Run with ``make bench`` (or ``.venv/bin/python benchmarks/bench_identify.py``).
python-control has no estimator of frequency responses from time records,
so the reference is the direct way with SciPy: one ``scipy.signal.csd`` call
per pair of channels (m (m + p) calls), then one ``numpy.linalg.solve`` per
frequency for ``G = S_yu S_uu^-1`` and the multiple coherence. Both are
timed side by side in one run with ``time.perf_counter``, repeats
interleaved (A, B, A, B, ...), and the medians and their ratio printed,
with the largest difference between the two results.

Also timed, for information: one cold call in a fresh interpreter
(``import decoupling``, then the first ``frf``, which imports python-control
and scipy.signal once per session).

Target (issue 16): 6 inputs x 6 outputs x 1e5 samples in under 2 s (the
median of warm calls); every case must also agree with the reference to
1e-9.
Both methods run with one BLAS thread (set below before numpy is imported,
unless already set).
"""
import os

for _var in ("OPENBLAS_NUM_THREADS", "OMP_NUM_THREADS", "MKL_NUM_THREADS"):
    os.environ.setdefault(_var, "1")

import argparse  # noqa: E402
import platform  # noqa: E402
import subprocess  # noqa: E402
import sys  # noqa: E402
import time  # noqa: E402

import numpy as np  # noqa: E402
import scipy  # noqa: E402
import scipy.signal as ss  # noqa: E402

import decoupling  # noqa: E402
from decoupling import identify  # noqa: E402

TARGET_S = 2.0


def records(T, m, p, seed=0):
    """Uncorrelated white inputs through a random 8-tap FIR mixing, plus
    output noise."""
    rng = np.random.default_rng(seed)
    u = rng.standard_normal((T, m))
    y = np.zeros((T, p))
    for lag in range(8):
        y[lag:] += u[:T - lag] @ rng.standard_normal((m, p))
    return u, y + 0.1 * rng.standard_normal((T, p))


def scipy_reference(u, y, fs, nperseg):
    """(N, p, m) H1 estimate and (N, p) coherence, pair by pair and
    frequency by frequency."""
    m, p = u.shape[1], y.shape[1]
    kw = dict(fs=fs, nperseg=nperseg)
    f, _ = ss.csd(u[:, 0], u[:, 0], **kw)
    Suu = np.empty((f.size, m, m), complex)
    Syu = np.empty((f.size, p, m), complex)
    Syy = np.empty((f.size, p))
    for j in range(m):
        for k in range(m):
            Suu[:, k, j] = ss.csd(u[:, j], u[:, k], **kw)[1]
        for i in range(p):
            Syu[:, i, j] = ss.csd(u[:, j], y[:, i], **kw)[1]
    for i in range(p):
        Syy[:, i] = ss.welch(y[:, i], **kw)[1]
    G = np.empty((f.size - 1, p, m), complex)
    coh = np.empty((f.size - 1, p))
    for q in range(1, f.size):
        G[q - 1] = np.linalg.solve(Suu[q].T, Syu[q].T).T
        for i in range(p):
            row = Syu[q, i]
            coh[q - 1, i] = (row @ np.linalg.solve(Suu[q], row.conj())
                             ).real / Syy[q, i]
    return G, coh


def interleaved(funcs, repeats):
    """Median wall time [s] of each callable, repeats interleaved."""
    times = {name: [] for name in funcs}
    out = {}
    for _ in range(repeats):
        for name, fn in funcs.items():
            t0 = time.perf_counter()
            out[name] = fn()
            times[name].append(time.perf_counter() - t0)
    return {k: float(np.median(v)) for k, v in times.items()}, out


def case(T, m, p, nperseg, repeats, fs=1000.0):
    u, y = records(T, m, p)
    t, out = interleaved({
        "ours": lambda: identify.frf(u, y, fs, nperseg=nperseg),
        "scipy": lambda: scipy_reference(u, y, fs, nperseg)}, repeats)
    G, coh = out["ours"]
    Gr, cr = out["scipy"]
    err = float(np.abs(np.moveaxis(G.frdata, -1, 0) - Gr).max()
                / np.abs(Gr).max())
    cerr = float(np.abs(coh - cr).max())
    target = (m, p, T) == (6, 6, 100_000)
    ok = (t["ours"] < TARGET_S or not target) and err < 1e-9 and cerr < 1e-9
    print(f"{m:2d}x{p:<2d} {T:>8d} {nperseg:>7d} {G.omega.size:>6d} "
          f"{t['scipy'] * 1e3:11.1f} {t['ours'] * 1e3:10.1f} "
          f"{t['scipy'] / t['ours']:7.1f}x {err:9.1e} {cerr:9.1e}  "
          f"{'PASS' if ok else 'FAIL'}"
          + (f" (target < {TARGET_S:g} s)" if target else " (accuracy)"))
    return ok


COLD = """
import time
t0 = time.perf_counter()
import numpy as np
from decoupling import identify
t1 = time.perf_counter()
rng = np.random.default_rng(0)
u = rng.standard_normal((100_000, 6))
y = u @ rng.standard_normal((6, 6)) + 0.1 * rng.standard_normal((100_000, 6))
t2 = time.perf_counter()
identify.frf(u, y, 1000.0, nperseg={nperseg})
t3 = time.perf_counter()
print(t1 - t0, t3 - t2)
"""


def cold(nperseg):
    """Import time and first-call time [s] in a fresh interpreter."""
    out = subprocess.run([sys.executable, "-c", COLD.format(nperseg=nperseg)],
                         capture_output=True, text=True, check=True)
    return tuple(float(v) for v in out.stdout.split())


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--quick", action="store_true", help="fewer repeats")
    args = ap.parse_args(argv)
    rep = 3 if args.quick else 5
    print(f"python {platform.python_version()}, numpy {np.__version__}, "
          f"scipy {scipy.__version__}, decoupling {decoupling.__version__}")
    threads = os.environ["OPENBLAS_NUM_THREADS"]
    print(f"BLAS threads: OPENBLAS_NUM_THREADS={threads}; "
          f"{os.cpu_count()} CPUs; medians of {rep} interleaved repeats\n")
    print("identify.frf against scipy.signal.csd per pair + a solve per "
          "frequency (fs = 1 kHz)")
    print(f"{'mxp':5s} {'T':>8s} {'nperseg':>7s} {'N':>6s} {'scipy [ms]':>11s} "
          f"{'ours [ms]':>10s} {'ratio':>8s} {'G err':>9s} {'coh err':>9s}")
    ok = []
    for nperseg in (256, 1024, 8192):
        ok.append(case(100_000, 6, 6, nperseg, rep))
    ok.append(case(100_000, 2, 2, 1024, rep))
    ok.append(case(1_000_000, 6, 6, 4096, 1))
    imp, first = cold(256)
    print(f"\ncold, fresh interpreter, 6x6 x 1e5, nperseg 256: import "
          f"decoupling {imp * 1e3:.0f} ms, first frf call {first * 1e3:.0f} ms "
          "(once per session: it imports python-control and scipy.signal)")
    print(f"\n{sum(ok)}/{len(ok)} PASS")
    return 0 if all(ok) else 1


if __name__ == "__main__":
    sys.exit(main())
