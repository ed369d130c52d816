#!/usr/bin/python3
"""scipy_compare.py — spurdyn against the SciPy peer (bench/peers/scipy_gear.py)
on the same no-impact model, at equal accuracy of the Poincare points.

Both are measured in this one run on this machine, integration only:
SciPy's time.process_time around its loop (best of 3 runs); spurdyn's
process CPU time around the library calls in bench/scipy_case.c (median of
5 timings of repeated runs, no output files; built by bench/run.sh). The
reference is spurdyn dopri5 at tol 1e-13. dop853 also runs on a denser
tolerance grid (2x and 4x each decade): its Poincare error is not monotone
in tol (the events, not the steps, dominate it), so the cheapest run at
least as accurate as a SciPy run is searched, not assumed at SciPy's tol.
`auto` (the default solver.method) runs at SciPy's tolerances.

Usage: scipy_compare.py SCIPY_CASE_BINARY
Prints a Markdown table and the speed-up at equal error."""
import os
import subprocess
import sys

CASE = sys.argv[1]
PERIODS, RECORD = 200, 50
SETS = ["stiffness.model=rectangular", "stiffness.ratio=1.6", "friction.model=none", "impact.enabled=false",
        "model.omega=1.2", "model.load=0.14", "model.damping=0.2", "model.ste=0.14"]


def spurdyn(tol, method="dopri5", exact=0):
    out = subprocess.run([CASE, method, str(tol), str(exact), str(PERIODS), str(RECORD)] + SETS, check=True,
                         capture_output=True, text=True)
    lines = out.stdout.strip().split("\n")
    cpu, evals = lines[0].split()
    return float(cpu), int(evals), [tuple(map(float, l.split())) for l in lines[1:]]


def scipy(method, rtol):
    best = None
    for _ in range(3):
        cpu, nfev, pts = scipy_once(method, rtol)
        best = cpu if best is None else min(best, cpu)
    return best, nfev, pts


def scipy_once(method, rtol):
    out = subprocess.run(["/usr/bin/python3", os.path.join(os.path.dirname(__file__), "peers", "scipy_gear.py"),
                          method, str(rtol), str(PERIODS), str(RECORD)], check=True, capture_output=True, text=True)
    lines = out.stdout.strip().split("\n")
    cpu, nfev = lines[0].split()
    pts = [tuple(map(float, l.split())) for l in lines[1:]]
    return float(cpu), int(nfev), pts


def err(a, b):
    return max(max(abs(p[0] - q[0]), abs(p[1] - q[1])) for p, q in zip(a, b))


_, _, ref = spurdyn(1e-13)
rows = []
print("| code | method | tol | CPU s | rhs evals | max Poincare error |\n|---|---|---|---|---|---|")
DECADES = (1e-6, 1e-8, 1e-10, 1e-12)
GRID = {"dopri5": DECADES, "dop853": sorted((f * d for d in DECADES for f in (1, 2, 4)), reverse=True), "auto": (1e-8, 1e-10)}
for m, tols in GRID.items():
    for tol in tols:
        c, e, p = spurdyn(tol, m)
        rows.append(("spurdyn", m, tol, c, e, err(p, ref)))
c, e, p = spurdyn(1e-10, "dop853", 1)
rows.append(("spurdyn", "exact_linear", 0, c, e, err(p, ref)))
for m in ("RK45", "DOP853"):
    for tol in (1e-6, 1e-8, 1e-10):
        c, e, p = scipy(m, tol)
        rows.append(("scipy", m, tol, c, e, err(p, ref)))
for r in rows:
    tol = f"{r[2]:.0e}" if r[2] else "-"
    print(f"| {r[0]} | {r[1]} | {tol} | {r[3]:.6f} | {r[4]} | {r[5]:.2e} |")
# Speed-up at equal accuracy: for each SciPy run, the cheapest spurdyn run at least as accurate.
print()
for r in rows:
    if r[0] != "scipy":
        continue
    better = [s for s in rows if s[0] == "spurdyn" and s[5] <= r[5]]
    if better:
        s = min(better, key=lambda q: q[3])
        st = f"tol {s[2]:.0e}" if s[2] else "(closed form)"
        print(f"- SciPy {r[1]} tol {r[2]:.0e} (error {r[5]:.1e}, {r[3]:.3f} s) vs spurdyn {s[1]} {st} "
              f"(error {s[5]:.1e}, {s[3]:.6f} s): {r[3] / s[3]:.0f}x")
    # Integration methods only (no closed form): the cheapest integrating run at least as accurate.
    better = [s for s in rows if s[0] == "spurdyn" and s[1] != "exact_linear" and s[5] <= r[5]]
    if better:
        s = min(better, key=lambda q: q[3])
        print(f"  - integrating only: spurdyn {s[1]} tol {s[2]:.0e} (error {s[5]:.1e}, {s[3]:.6f} s): "
              f"{r[3] / s[3]:.0f}x")
    # The default method as a user runs it: auto at SciPy's own tol, if as accurate.
    same = [s for s in rows if s[1] == "auto" and s[2] == r[2] and s[5] <= r[5]]
    if same:
        print(f"  - default (auto) at the same tol: error {same[0][5]:.1e}, {same[0][3]:.6f} s: {r[3] / same[0][3]:.0f}x")
