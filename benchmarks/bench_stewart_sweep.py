"""Benchmark: the Stewart-platform geometry sweep, in memory and on dask.

Run with ``make bench`` (or ``.venv/bin/python benchmarks/bench_stewart_sweep.py``;
``--quick`` for smaller grids). Prints

1. geometries per second per core: :func:`decoupling.sweep.stewart_map` in
   memory (numpy, one process, one BLAS thread), 100 frequencies per
   geometry, medians of repeats;
2. 1e5 geometries x 100 frequencies with dask's local threaded scheduler
   (``chunks=``), wall time and rate;
3. the scaling from 1 to 2 workers of a ``distributed.LocalCluster`` (one
   process per worker, one thread each): wall times after a warm-up call,
   speed-up, parallel efficiency, and a check that both runs give bitwise
   equal results.

Every run uses one BLAS thread per process (``OPENBLAS_NUM_THREADS=1``
etc., set below before numpy is imported, unless already set), so that a
core is a core. The machine's load average is printed before and after:
on a machine shared with other work the rates and the scaling move
between runs.
"""
import os

for _var in ("OPENBLAS_NUM_THREADS", "OMP_NUM_THREADS", "MKL_NUM_THREADS"):
    os.environ.setdefault(_var, "1")

import argparse  # noqa: E402
import logging  # noqa: E402
import platform  # noqa: E402
import time  # noqa: E402

import numpy as np  # noqa: E402

import decoupling  # noqa: E402
from decoupling import sweep  # noqa: E402

FIELDS = ("J", "K", "center", "coupling", "gershgorin_M", "gershgorin_K",
          "gershgorin_svd", "rga_svd", "rga_jacobian", "natural_frequencies",
          "jacobian_cond", "valid")


def grid(n_sb, n_st, n_zt):
    """A grid of n_sb * n_st * n_zt valid geometries (no masked ones)."""
    return dict(spread_base=np.linspace(5.0, 55.0, n_sb),
                spread_top=np.linspace(5.0, 55.0, n_st),
                z_top=np.linspace(-0.01, 0.01, n_zt))


def size(g):
    return int(np.prod([len(v) for v in g.values()]))


def timed(fn, repeats=1):
    """(median wall time [s], last result)."""
    times, out = [], None
    for _ in range(repeats):
        t0 = time.perf_counter()
        out = fn()
        times.append(time.perf_counter() - t0)
    return float(np.median(times)), out


def same(m1, m2):
    return all(np.array_equal(np.ma.getdata(getattr(m1, k)),
                              np.ma.getdata(getattr(m2, k))) for k in FIELDS) \
        and m1.reasons == m2.reasons


def load():
    try:
        return "load average %.2f %.2f %.2f" % os.getloadavg()
    except OSError:  # pragma: no cover
        return "load average unknown"


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--quick", action="store_true", help="smaller grids")
    args = ap.parse_args(argv)
    import dask
    import distributed

    logging.getLogger("distributed").setLevel(logging.ERROR)

    print(f"python {platform.python_version()}, numpy {np.__version__}, "
          f"dask {dask.__version__}, distributed {distributed.__version__}, "
          f"decoupling {decoupling.__version__}")
    print(f"{os.cpu_count()} CPUs (shared with other work); BLAS threads "
          f"OPENBLAS_NUM_THREADS={os.environ['OPENBLAS_NUM_THREADS']}; {load()}")
    n_f = 100
    print(f"every geometry: J, K, stiffness centre, natural frequencies, the SVD "
          f"at f_svd and {n_f} band frequencies + fc for 3 decoupled plants\n")

    # 1. per core ------------------------------------------------------
    g1 = grid(20, 20, 5) if args.quick else grid(40, 40, 4)
    sweep.stewart_map(**grid(2, 2, 1), n=n_f)                 # warm-up
    r1 = 1 if args.quick else 3
    c0 = time.process_time()
    t1, m1 = timed(lambda: sweep.stewart_map(**g1, n=n_f), r1)
    cpu1 = (time.process_time() - c0) / r1
    assert m1.valid.all()
    rate = size(g1) / t1
    print("1. In memory (numpy, one process, one thread)")
    print(f"   {size(g1)} geometries in {t1:.2f} s (median of {r1}): "
          f"{rate:,.0f} geometries per second per core (wall); "
          f"{size(g1) / cpu1:,.0f} per CPU second (mean), the figure that "
          f"does not depend on the machine's load")

    # 2. 1e5 geometries, dask threaded --------------------------------
    g2 = grid(25, 20, 10) if args.quick else grid(50, 50, 40)
    n2 = size(g2)
    chunks = 2500
    with dask.config.set(scheduler="threads"):
        c0 = time.process_time()
        t2, m2 = timed(lambda: sweep.stewart_map(**g2, n=n_f, chunks=chunks))
        cpu2 = time.process_time() - c0
    assert m2.valid.all()
    print(f"\n2. dask local threaded scheduler ({dask.system.CPU_COUNT} threads, "
          f"chunks of {chunks} geometries)")
    print(f"   {n2:,} geometries x {n_f} frequencies in {t2:.1f} s: "
          f"{n2 / t2:,.0f} geometries/s ({n2 / t2 / rate:.2f}x the one-core "
          f"rate of 1.); CPU time {cpu2:.1f} s ({n2 / cpu2:,.0f} geometries "
          f"per CPU second), i.e. {cpu2 / t2:.2f} cores busy on average")

    # 3. LocalCluster, 1 and 2 workers --------------------------------
    g3 = grid(20, 20, 5) if args.quick else grid(25, 40, 10)
    n3 = size(g3)
    rep = 1 if args.quick else 3
    print(f"\n3. distributed.LocalCluster, one process and one thread per "
          f"worker, {n3:,} geometries, chunks of 500; medians of {rep} runs, "
          f"1 and 2 workers interleaved")
    clusters = {w: distributed.LocalCluster(n_workers=w, threads_per_worker=1,
                                            dashboard_address=":0",
                                            processes=True,
                                            silence_logs=logging.ERROR)
                for w in (1, 2)}
    clients = {w: distributed.Client(c, set_as_default=False)
               for w, c in clusters.items()}
    times = {1: [], 2: []}
    cpus = {1: [], 2: []}
    res = {}
    try:
        for w, cl in clients.items():                         # warm-up
            with cl.as_current():
                sweep.stewart_map(**grid(2, 2, 1), n=n_f, chunks=2)
        for _ in range(rep):
            for w, cl in clients.items():
                before = cl.run(time.process_time)
                with cl.as_current():
                    t, res[w] = timed(lambda: sweep.stewart_map(**g3, n=n_f,
                                                                chunks=500))
                after = cl.run(time.process_time)
                times[w].append(t)
                cpus[w].append([after[k] - before[k] for k in sorted(after)])
    finally:
        for w in (1, 2):
            clients[w].close()
            clusters[w].close()
    for w in (1, 2):
        t = float(np.median(times[w]))
        per = np.median(np.array(cpus[w]), axis=0)
        print(f"   {w} worker{'s' if w > 1 else ' '}: {t:6.1f} s wall, "
              f"{n3 / t:,.0f} geometries/s; CPU s per worker "
              + ", ".join(f"{c:.1f}" for c in per))
    speedup = float(np.median(times[1]) / np.median(times[2]))
    print(f"   scaling 1 -> 2 workers: {speedup:.2f}x (parallel efficiency "
          f"{speedup / 2:.0%}); results bitwise equal: {same(res[1], res[2])}")
    print(f"\n{load()}")


if __name__ == "__main__":
    main()
