"""spurdyn.sweep against `spurdyn sweep` with the same arguments: the same
rows (sweep.csv, %.12g) and Poincare points (bifurcation.csv, %.15g), both
directions and impact settings, with the TLE; points_only drops only the
sampled columns."""
import os

import numpy as np
import pytest

import spurdyn
from conftest import QUICK, read_csv, run_cli, set_args

VALUES = np.linspace(0.9, 1.3, 5)


@pytest.fixture(scope="module")
def both(tmp_path_factory):
    d = tmp_path_factory.mktemp("sweep")
    run_cli("sweep", "-q", "--param", "model.omega", "--from", "0.9", "--to", "1.3", "--points", "5",
            "--direction", "both", "--impact", "both", "--tle", "-o", d, *set_args(QUICK))
    py = spurdyn.sweep("model.omega", VALUES, QUICK, impact="both", tle=True, direction="both", threads=2)
    return py, read_csv(os.path.join(d, "sweep.csv")), read_csv(os.path.join(d, "bifurcation.csv"))


def test_rows_equal_cli(both):
    py, rows, _ = both
    assert len(py["value"]) == len(rows["value"]) == 4 * len(VALUES)
    for k in ("direction", "impact", "motion"):
        np.testing.assert_array_equal(py[k], rows[k], err_msg=k)
    np.testing.assert_array_equal(py["period"], rows["period"].astype(int))
    np.testing.assert_array_equal(py["back_contact"], rows["back_contact"].astype(int))
    np.testing.assert_array_equal(py["value"], rows["value"])
    for k in ("tle", "x_min", "x_max", "x_rms", "F_max", "disengaged_fraction"):
        np.testing.assert_allclose(py[k], rows[k], rtol=1e-11, atol=1e-13, err_msg=k)
    np.testing.assert_allclose(py["tle_error"], rows["tle_error"], rtol=5e-3)


def test_bifurcation_points_equal_cli(both):
    py, _, bif = both
    b = py["bifurcation"]
    assert len(b["x"]) == len(bif["x"]) == 4 * len(VALUES) * (QUICK["solver.periods"] + 1)
    for k in ("direction", "impact"):
        np.testing.assert_array_equal(b[k], bif[k])
    np.testing.assert_array_equal(b["value"], bif["value"])
    np.testing.assert_allclose(b["x"], bif["x"], rtol=1e-13, atol=1e-14)
    np.testing.assert_allclose(b["v"], bif["v"], rtol=1e-13, atol=1e-14)


def test_continuation_state_is_the_next_start():
    """Each value's final state is where the next value starts (sweep.h):
    a simulate from (x_end, v_end) of value i with value i+1 reproduces
    value i+1's row."""
    sw = spurdyn.sweep("model.omega", VALUES, QUICK, impact="on")
    i = 2
    run = spurdyn.simulate(dict(QUICK, **{"model.omega": VALUES[i + 1], "impact.enabled": True,
                                          "initial.x": sw["x_end"][i], "initial.v": sw["v_end"][i]}))
    assert run.summary["x_max"] == pytest.approx(sw["x_max"][i + 1], rel=1e-11)
    assert run.sections["x"][-1] == pytest.approx(sw["x_end"][i + 1], rel=1e-12)


def test_without_tle_the_exponent_is_nan():
    sw = spurdyn.sweep("model.omega", VALUES[:2], QUICK)
    assert np.isnan(sw["tle"]).all() and np.isnan(sw["tle_error"]).all()
    assert list(sw["direction"]) == ["up", "up"]


def test_points_only_same_points_without_the_sampled_columns(both):
    """points_only (`--points-only`): the samples feed nothing back, so the
    Poincare points and the unsampled columns are the full sweep's bit for
    bit, and x_min, x_max, x_rms, F_max are NaN."""
    py, _, _ = both
    po = spurdyn.sweep("model.omega", VALUES, QUICK, impact="both", tle=True, direction="both", threads=2,
                       points_only=True)
    for k in ("x_min", "x_max", "x_rms", "F_max"):
        assert np.isnan(po[k]).all() and np.isfinite(py[k]).all(), k
    for k in ("value", "direction", "impact", "period", "motion", "back_contact", "tle", "tle_error",
              "disengaged_fraction", "x_end", "v_end"):
        np.testing.assert_array_equal(po[k], py[k], err_msg=k)
    for k in ("value", "x", "v"):
        np.testing.assert_array_equal(po["bifurcation"][k], py["bifurcation"][k], err_msg=k)
