#!/usr/bin/python3
"""rk4_compare.py — spurdyn against a specialised fixed-step RK4 program
(bench/peers/rk4_rect.c) on the case it was written for: rectangular
stiffness, no impact, no friction, a 21-value omega sweep with state
continuation (omega 0.8..1.4, 100 transient + 20 recorded periods a value).

Both are whole processes here, measured the same way: CPU (user + sys) of
the process, best of REPS runs, and the instruction count under callgrind
(deterministic: the numbers to trust on a shared machine). spurdyn's count
includes building the pair for each value (the potential-energy stiffness
that fixes the physical scale, the friction tables), the sweep's output
files and the period detection; the peer's includes nothing but the
integration. The error is the max over all recorded Poincare points of
|x - x_ref|, |v - v_ref|, the reference spurdyn dop853 at tol 1e-13
(integrated, not the closed form).

A second comparison counts the computation alone on both sides: the
peer's sweep loop (the CPU seconds it prints, callgrind
--toggle-collect=sweep*) against the library's sd_sweep_run called by
bench/rk4_case.c (no process start, checks or output files; its CPU
seconds, callgrind --toggle-collect=sd_sweep_run), as the SciPy comparison
does (bench/scipy_compare.py).

spurdyn runs with and without --points-only: the peer computes the
Poincare points only, the sweep without it also the extremes and RMS of
x and F from 64 uniform samples a period.

Usage: rk4_compare.py SPURDYN PEER_BINARY [RK4_CASE]  -> Markdown tables and
the ratios at equal accuracy."""
import os
import re
import resource
import shutil
import subprocess
import sys
import tempfile

BIN, PEER = sys.argv[1], sys.argv[2]
CASE = sys.argv[3] if len(sys.argv) > 3 else None
REPS = int(os.environ.get("BENCH_REPS", "5"))
W0, W1, POINTS, TRANSIENT, RECORD = 0.8, 1.4, 21, 100, 20
SETS = ["stiffness.model=rectangular", "stiffness.ratio=1.6", "friction.model=none", "model.load=0.14",
        "model.damping=0.2", "model.ste=0.14", "initial.x=0", "initial.v=0", f"solver.transient={TRANSIENT}",
        f"solver.periods={RECORD}", "output.samples_per_period=0", "output.spectrum_periods=0"]
VALGRIND = shutil.which("valgrind")


def spurdyn_cmd(d, extra):
    args = [BIN, "sweep", "-q", "--param", "model.omega", "--from", str(W0), "--to", str(W1), "--points",
            str(POINTS), "--impact", "off", "--threads", "1", "-o", d]
    for s in SETS + extra:
        args += [s] if s.startswith("--") else ["--set", s]
    return args


def cpu_of(args):
    best = None
    for _ in range(REPS):
        r0 = resource.getrusage(resource.RUSAGE_CHILDREN)
        subprocess.run(args, check=True, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
        r1 = resource.getrusage(resource.RUSAGE_CHILDREN)
        c = (r1.ru_utime - r0.ru_utime) + (r1.ru_stime - r0.ru_stime)
        best = c if best is None else min(best, c)
    return best


def instructions(args, toggle=None):
    if not VALGRIND:
        return None
    with tempfile.TemporaryDirectory() as d:
        opts = [f"--toggle-collect={toggle}"] if toggle else []
        out = subprocess.run([VALGRIND, "--tool=callgrind", f"--callgrind-out-file={d}/cg"] + opts + args,
                             check=True, capture_output=True, text=True)
        m = re.search(r"refs:\s+([\d,]+)", out.stderr)
        return int(m.group(1).replace(",", "")) if m else None


def read_spurdyn(d):
    pts = []
    for line in open(os.path.join(d, "bifurcation.csv")):
        if line.startswith("#") or line.startswith("value"):
            continue
        f = line.strip().split(",")
        pts.append((float(f[0]), float(f[3]), float(f[4])))
    return pts


def spurdyn(extra):
    with tempfile.TemporaryDirectory() as d:
        args = spurdyn_cmd(d, extra)
        cpu = cpu_of(args)
        return cpu, instructions(args), read_spurdyn(d)


def stderr_cpu(args):
    """Best of REPS of the CPU seconds the program prints on stderr, and its stdout."""
    best, out = None, None
    for _ in range(REPS):
        r = subprocess.run(args, check=True, capture_output=True, text=True)
        c = float(r.stderr.strip().split("\n")[-1])
        best = c if best is None else min(best, c)
        out = r.stdout
    return best, [tuple(map(float, l.split())) for l in out.strip().split("\n")]


def peer(n, compute_only=False):
    args = [PEER, str(n), str(W0), str(W1), str(POINTS), str(TRANSIENT), str(RECORD)]
    if compute_only:
        cpu, pts = stderr_cpu(args)
        return cpu, instructions(args, "sweep*"), pts
    with tempfile.TemporaryFile(mode="w+") as f:
        cpu = cpu_of(args)
        subprocess.run(args, check=True, stdout=f, stderr=subprocess.DEVNULL)
        f.seek(0)
        pts = [tuple(map(float, l.split())) for l in f]
    return cpu, instructions(args), pts


def spurdyn_compute(extra):
    args = [CASE, str(W0), str(W1), str(POINTS)] + SETS + extra
    cpu, pts = stderr_cpu(args)
    return cpu, instructions(args, "sd_sweep_run"), pts


def err(a, b):
    assert len(a) == len(b), (len(a), len(b))
    return max(max(abs(p[1] - q[1]), abs(p[2] - q[2])) for p, q in zip(a, b))


SPURDYN_RUNS = [[f"solver.method={m}", f"solver.tol={tol}"]
                for m, tol in (("dopri5", "1e-8"), ("dopri5", "1e-10"), ("dop853", "1e-8"), ("dop853", "1e-10"))]
SPURDYN_RUNS.append(["solver.exact_linear=true"])
# The peer computes the Poincare points only; --points-only drops the
# sweep's uniform samples (x_min, x_max, x_rms, F_max), the same points.
SPURDYN_RUNS.append(["solver.exact_linear=true", "--points-only"])


def name_of(extra):
    if extra[0] == "solver.exact_linear=true":
        return "exact_linear" + (" --points-only" if "--points-only" in extra else "")
    return f"{extra[0].split('=')[1]} tol {extra[1].split('=')[1]}"


def table(run_peer, run_spurdyn, what):
    rows = []
    for n in (8, 16, 32, 64, 128, 256):
        c, ins, p = run_peer(n)
        rows.append(("rk4_rect", f"{n} steps/zone", c, ins, err(p, ref)))
    for extra in SPURDYN_RUNS:
        c, ins, p = run_spurdyn(extra)
        rows.append(("spurdyn", name_of(extra), c, ins, err(p, ref)))
    print(f"{what}\n")
    print("| code | setting | CPU s (best of %d) | instructions (callgrind) | max Poincare error |" % REPS)
    print("|---|---|---|---|---|")
    for r in rows:
        ins = f"{r[3]:,}" if r[3] is not None else "n/a"
        print(f"| {r[0]} | {r[1]} | {r[2]:.4f} | {ins} | {r[4]:.2e} |")
    print()
    # For each peer run: the cheapest spurdyn run at least as accurate, and the
    # ratio spurdyn / peer (<= 1: spurdyn is faster), by instructions and CPU.
    for r in rows:
        if r[0] != "rk4_rect":
            continue
        better = [s for s in rows if s[0] == "spurdyn" and s[4] <= r[4]]
        if not better:
            print(f"- rk4_rect {r[1]} (error {r[4]:.1e}): no spurdyn run as accurate")
            continue
        key = (lambda q: q[3]) if r[3] is not None else (lambda q: q[2])
        s = min(better, key=key)
        ratio_i = f"{s[3] / r[3]:.2f}x instructions" if r[3] else "n/a"
        ratio_c = f"{s[2] / r[2]:.2f}x CPU" if r[2] > 0 else "CPU below timer resolution"
        print(f"- rk4_rect {r[1]} (error {r[4]:.1e}) vs spurdyn {s[1]} (error {s[4]:.1e}): "
              f"spurdyn / peer = {ratio_i}, {ratio_c}")
    print()


with tempfile.TemporaryDirectory() as d:
    subprocess.run(spurdyn_cmd(d, ["solver.method=dop853", "solver.tol=1e-13"]), check=True)
    ref = read_spurdyn(d)

table(peer, spurdyn, "Whole processes (spurdyn: the `spurdyn sweep` command with its output files):")
if CASE:
    table(lambda n: peer(n, True), spurdyn_compute,
          "The computation alone (the peer's sweep loop; spurdyn's sd_sweep_run via bench/rk4_case.c):")
