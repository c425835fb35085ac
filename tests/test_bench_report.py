import json
import math
import sys
import types
from collections.abc import Iterator
from pathlib import Path

import pytest

import bench.__main__ as bench_main
from bench import _report


@pytest.fixture(autouse=True)
def _fresh() -> Iterator[None]:
    _report.clear()
    yield
    _report.clear()


def test_lower_is_better_met_and_missed() -> None:
    met = _report.target("m", "fast", value=2.0, limit=4.0, unit="ms")
    missed = _report.target("m", "slow", value=8.0, limit=4.0, unit="ms")
    assert met.met and met.margin == pytest.approx(2.0)
    assert not missed.met and missed.margin == pytest.approx(0.5)


def test_higher_is_better_and_non_finite() -> None:
    ratio = _report.target("m", "ratio", value=3.0, limit=10.0, unit="x", better="higher")
    assert not ratio.met and ratio.margin == pytest.approx(0.3)
    broken = _report.target("m", "nan", value=math.nan, limit=1.0, unit="x")
    assert not broken.met


def test_summary_and_json(tmp_path: Path) -> None:
    _report.target("grid", "plan_path vs tcod", value=1.0, limit=2.0, unit="ms")
    _report.target("limits", "kernel vs ruckig", value=5.0, limit=4.0, unit="x")
    table = _report.summary_table(_report.collected())
    assert "| grid | plan_path vs tcod | 1 | <= 2 | ms | met | 2x |" in table
    assert "NOT met" in table and "1 of 2 targets met" in table
    out = tmp_path / "b.json"
    _report.write_json(
        out, _report.collected(), {"grid": 1.5}, quick=True, total=1.62, complete=False
    )
    data = json.loads(out.read_text())
    assert [t["met"] for t in data["targets"]] == [True, False]
    assert data["module_seconds"] == {"grid": 1.5} and data["quick"] is True
    assert data["total_seconds"] == 1.6 and data["budget_seconds"] == 120.0
    assert data["complete"] is False


def test_seconds_table_and_run_time_target() -> None:
    table = _report.seconds_table({"grid": 30.0, "arm": 10.0}, 40.0)
    assert "| grid | 30.0 | 75 % |" in table and "| arm | 10.0 | 25 % |" in table
    assert table.splitlines()[-1] == "| **total** | 40.0 | |"
    full = _report.run_time_target(601.0, quick=False)
    quick = _report.run_time_target(119.0, quick=True)
    assert (full.limit, full.met, full.unit) == (600.0, False, "s")
    assert (quick.limit, quick.met) == (120.0, True)
    assert "--quick" in quick.what and "--quick" not in full.what


def _fake_modules(monkeypatch: pytest.MonkeyPatch, names: list[str]) -> None:
    """Bench modules ``bench.bench_<name>`` whose ``main`` records one target each."""
    for name in names:
        module = types.ModuleType(f"bench.bench_{name}")

        def main(quick: bool, name: str = name) -> str:
            _report.target(name, "figure", value=1.0, limit=2.0, unit="ms")
            return f"| {name} table, quick={quick} |"

        module.main = main  # type: ignore[attr-defined]
        monkeypatch.setitem(sys.modules, f"bench.bench_{name}", module)
    monkeypatch.setattr(bench_main, "_modules", lambda: [f"bench_{n}" for n in names])


def test_complete_run_prints_and_writes_wall_times(
    monkeypatch: pytest.MonkeyPatch, tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    _fake_modules(monkeypatch, ["alpha", "beta"])
    out = tmp_path / "figures.json"
    assert bench_main.main(["--quick", "--json", str(out)]) == 0
    printed = capsys.readouterr().out
    assert "| alpha table, quick=True |" in printed and "| beta table, quick=True |" in printed
    summary = printed.split("## summary: every target")[1]
    assert "| alpha | " in summary and "| beta | " in summary and "| **total** |" in summary
    assert "| bench | wall time of the whole run (--quick)" in summary
    assert "3 of 3 targets met" in summary
    data = json.loads(out.read_text())
    assert data["complete"] is True and data["quick"] is True
    assert set(data["module_seconds"]) == {"alpha", "beta"}
    assert data["total_seconds"] >= sum(data["module_seconds"].values()) - 0.1
    wall = [t for t in data["targets"] if t["module"] == "bench"]
    assert len(wall) == 1 and wall[0]["limit"] == 120.0 and wall[0]["unit"] == "s"
    assert wall[0]["value"] == pytest.approx(data["total_seconds"], abs=0.06)
    assert [t["module"] for t in data["targets"]] == ["alpha", "beta", "bench"]


def test_partial_run_has_no_wall_time_target(
    monkeypatch: pytest.MonkeyPatch, tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    _fake_modules(monkeypatch, ["alpha", "beta"])
    out = tmp_path / "figures.json"
    assert bench_main.main(["--only", "beta", "--json", str(out)]) == 0
    printed = capsys.readouterr().out
    assert "alpha table" not in printed
    assert "partial run, 1 of 2 modules: the 600 s budget holds for the whole run" in printed
    data = json.loads(out.read_text())
    assert data["complete"] is False and data["budget_seconds"] == 600.0
    assert list(data["module_seconds"]) == ["beta"]
    assert [t["module"] for t in data["targets"]] == ["beta"]


def test_no_json_writes_nothing(monkeypatch: pytest.MonkeyPatch, tmp_path: Path) -> None:
    _fake_modules(monkeypatch, ["alpha"])
    out = tmp_path / "figures.json"
    assert bench_main.main(["--no-json", "--json", str(out)]) == 0
    assert not out.exists()


def test_empty_summary() -> None:
    assert _report.summary_table([]) == "(no targets recorded)"


def test_json_holds_an_unbounded_factor_as_a_string(tmp_path: Path) -> None:
    # 0 false certificates against a limit of 0: met, by an unbounded factor (the arm module's)
    _report.target("arm", "false certificates", value=0.0, limit=0.0, unit="answers")
    _report.target("m", "nan", value=math.nan, limit=1.0, unit="x")
    out = tmp_path / "b.json"
    _report.write_json(out, _report.collected(), {}, quick=False, total=1.0, complete=False)
    data = json.loads(out.read_text())  # strict JSON: no bare Infinity / NaN
    assert "Infinity" not in out.read_text() and "NaN" not in out.read_text()
    first, second = data["targets"]
    assert first["met"] is True and first["factor"] == "inf"
    assert second["met"] is False and second["value"] == "nan"
