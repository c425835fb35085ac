import json
import math

import pytest

from bench import _report


@pytest.fixture(autouse=True)
def _fresh():
    _report.clear()
    yield
    _report.clear()


def test_lower_is_better_met_and_missed():
    met = _report.target("m", "fast", value=2.0, limit=4.0, unit="ms")
    missed = _report.target("m", "slow", value=8.0, limit=4.0, unit="ms")
    assert met.met and met.margin == pytest.approx(2.0)
    assert not missed.met and missed.margin == pytest.approx(0.5)


def test_higher_is_better_and_non_finite():
    ratio = _report.target("m", "ratio", value=3.0, limit=10.0, unit="x", better="higher")
    assert not ratio.met and ratio.margin == pytest.approx(0.3)
    broken = _report.target("m", "nan", value=math.nan, limit=1.0, unit="x")
    assert not broken.met


def test_summary_and_json(tmp_path):
    _report.target("grid", "plan_path vs tcod", value=1.0, limit=2.0, unit="ms")
    _report.target("limits", "kernel vs ruckig", value=5.0, limit=4.0, unit="x")
    table = _report.summary_table(_report.collected())
    assert "| grid | plan_path vs tcod | 1 | <= 2 | ms | met | 2x |" in table
    assert "NOT met" in table and "1 of 2 targets met" in table
    out = tmp_path / "b.json"
    _report.write_json(out, _report.collected(), {"grid": 1.5}, quick=True)
    data = json.loads(out.read_text())
    assert [t["met"] for t in data["targets"]] == [True, False]
    assert data["module_seconds"] == {"grid": 1.5} and data["quick"] is True


def test_empty_summary():
    assert _report.summary_table([]) == "(no targets recorded)"
