"""The sweep engine: designs, backends giving the same table, diverged rows, resuming."""

from __future__ import annotations

import json

import numpy as np
import pytest

from puma_control.errors import InvalidInputError, MissingDependencyError
from puma_control.report.studies.tracking_sweep import computed_torque_point
from puma_control.sweeps import (
    Choice,
    DaskBackend,
    Grid,
    LogUniform,
    ProcessPoolBackend,
    RandomDesign,
    SweepTable,
    Uniform,
    run_sweep,
)
from puma_control.sweeps.design import point_seed

SHORT = {"duration": [0.3]}
"""Short runs keep the backend tests quick; the physics is the same."""


def _tracking_design() -> RandomDesign:
    return RandomDesign(
        {"kp": Uniform(50.0, 200.0), "mass_spread": Choice((0.0, 0.2))},
        samples=4,
        seed=7,
        fixed={"duration": 0.3, "com_offset": 0.02},
    )


def test_grid_order_seeds_and_ids():
    grid = Grid({"a": [1.0, 2.0], "b": ["x", "y", "z"]}, seed=3)
    points = grid.points()
    assert [(p.values["a"], p.values["b"]) for p in points][:4] == [(1.0, "x"), (1.0, "y"), (1.0, "z"), (2.0, "x")]
    assert [p.seed for p in points] == [point_seed(3, i) for i in range(6)]
    assert len({p.id for p in points}) == 6
    assert [p.id for p in Grid({"a": [1.0, 2.0], "b": ["x", "y", "z"]}, seed=3).points()] == [p.id for p in points]
    assert points[0].id != Grid({"a": [1.0, 2.0], "b": ["x", "y", "z"]}, seed=4).points()[0].id


def test_random_design_is_seeded_and_within_ranges():
    design = RandomDesign({"k": LogUniform(1.0, 1000.0), "c": Choice(("a", "b"))}, samples=50, seed=11)
    first, again = design.points(), RandomDesign(design._distributions, samples=50, seed=11).points()
    assert [p.values for p in first] == [p.values for p in again]
    k = np.array([p.values["k"] for p in first])
    assert (k >= 1.0).all() and (k <= 1000.0).all() and k.min() < 10.0 < 100.0 < k.max()
    assert {p.values["c"] for p in first} == {"a", "b"}
    # A larger design extends a smaller one: the first points are the same.
    longer = RandomDesign(design._distributions, samples=80, seed=11).points()
    assert [(p.id, p.values) for p in longer[:50]] == [(p.id, p.values) for p in first]


@pytest.mark.parametrize(
    "make",
    [
        lambda: Grid({}),
        lambda: Grid({"a": []}),
        lambda: Grid({"not a name": [1]}),
        lambda: Grid({"a": [float("nan")]}),
        lambda: RandomDesign({"a": Uniform(2.0, 1.0)}, samples=3),
        lambda: RandomDesign({"a": LogUniform(0.0, 1.0)}, samples=3),
        lambda: RandomDesign({"a": Uniform(0.0, 1.0)}, samples=0),
        lambda: RandomDesign({"a": Uniform(0.0, 1.0)}, samples=3, seed=-1),
        lambda: ProcessPoolBackend(workers=0),
        lambda: DaskBackend(),
        lambda: DaskBackend("localhost:8786"),
    ],
)
def test_bad_designs_and_backends_raise(make):
    with pytest.raises(InvalidInputError):
        make()


def test_pool_and_dask_give_the_serial_table(tmp_path):
    pytest.importorskip("distributed")
    design = _tracking_design()
    serial = run_sweep(computed_torque_point, design, progress=False)
    pool = run_sweep(computed_torque_point, design, backend=ProcessPoolBackend(workers=2), progress=False)
    dask = run_sweep(computed_torque_point, design, backend=DaskBackend(local_workers=2), progress=False)
    assert serial.count("ok") == 4
    assert pool.records() == serial.records()
    assert dask.records() == serial.records()
    # The plants really differ between points (seeded draws), so equality is not trivial.
    errors = serial.column("rms_error_joints_rad")
    assert len(set(errors.tolist())) == 4
    written, _ = dask.write(tmp_path / "table.csv")
    assert SweepTable.read(written).records() == serial.records()


def test_diverging_runs_are_marked_rows(tmp_path):
    # A 30 ms control period with Kd = 100 /s makes the sampled computed-torque loop unstable.
    grid = Grid({"kp": [2500.0], "kd": [40.0, 100.0], "control_period": [0.001, 0.03], "duration": [1.0]})
    table = run_sweep(computed_torque_point, grid, progress=False)
    status = {(row.point.values["kd"], row.point.values["control_period"]): row.status for row in table.rows}
    assert status == {(40.0, 0.001): "ok", (40.0, 0.03): "ok", (100.0, 0.001): "ok", (100.0, 0.03): "diverged"}
    diverged = next(row for row in table.rows if row.status == "diverged")
    assert 0.0 < diverged.metrics["diverged_at_s"] < 1.0 and "diverged" in diverged.message
    assert "rms_error_joints_rad" not in diverged.metrics
    csv_path, json_path = table.write(tmp_path / "kd.csv")
    assert json.loads(json_path.read_text())["counts"] == {"ok": 3, "diverged": 1, "error": 0}
    assert SweepTable.read(csv_path).records() == table.records()


def test_package_errors_become_error_rows():
    table = run_sweep(computed_torque_point, Grid({"kp": [100.0, -1.0], **SHORT}), progress=False)
    assert [row.status for row in table.rows] == ["ok", "error"]
    assert "GainError" in table.rows[1].message


class _Interruptible:
    """An evaluation that is interrupted (as by Ctrl-C) at one value and counts its calls."""

    def __init__(self, interrupt_at: float | None) -> None:
        self.interrupt_at = interrupt_at
        self.calls: list[float] = []

    def __call__(self, values, seed):
        if values["x"] == self.interrupt_at:
            raise KeyboardInterrupt
        self.calls.append(values["x"])
        return {"cube": values["x"] ** 3, "noise": float(np.random.default_rng(seed).normal())}


def test_resume_recomputes_nothing_finished(tmp_path):
    grid = Grid({"x": [float(i) for i in range(10)]}, seed=5)
    checkpoint = tmp_path / "sweep.jsonl"
    first = _Interruptible(interrupt_at=6.0)
    with pytest.raises(KeyboardInterrupt):
        run_sweep(first, grid, checkpoint=checkpoint, progress=False)
    assert first.calls == [0.0, 1.0, 2.0, 3.0, 4.0, 5.0]
    with checkpoint.open("a") as handle:  # a line cut short by the interruption
        handle.write('{"id": "abc", "ind')
    second = _Interruptible(interrupt_at=None)
    table = run_sweep(second, grid, checkpoint=checkpoint, progress=False)
    assert second.calls == [6.0, 7.0, 8.0, 9.0]
    assert table.metadata["resumed_points"] == 6 and table.metadata["computed_points"] == 4
    reference = run_sweep(_Interruptible(None), grid, progress=False)
    assert table.records() == reference.records()
    third = _Interruptible(interrupt_at=None)
    assert run_sweep(third, grid, checkpoint=checkpoint, progress=False).records() == reference.records()
    assert third.calls == []


def test_a_checkpoint_of_another_evaluation_is_refused(tmp_path):
    checkpoint = tmp_path / "sweep.jsonl"
    run_sweep(_Interruptible(None), Grid({"x": [1.0]}), checkpoint=checkpoint, progress=False)
    with pytest.raises(InvalidInputError, match="another evaluation"):
        run_sweep(computed_torque_point, Grid({"x": [1.0]}), checkpoint=checkpoint, progress=False)


def test_a_larger_design_reuses_the_points_it_shares(tmp_path):
    checkpoint = tmp_path / "sweep.jsonl"
    small, large = Grid({"x": [0.0, 1.0, 2.0]}, seed=2), Grid({"x": [0.0, 1.0, 2.0, 3.0, 4.0]}, seed=2)
    run_sweep(_Interruptible(None), small, checkpoint=checkpoint, progress=False)
    again = _Interruptible(None)
    table = run_sweep(again, large, checkpoint=checkpoint, progress=False)
    assert again.calls == [3.0, 4.0] and table.metadata["resumed_points"] == 3
    assert table.records() == run_sweep(_Interruptible(None), large, progress=False).records()


def test_dask_backend_without_distributed_says_what_to_install(monkeypatch):
    import builtins

    real_import = builtins.__import__

    def refuse(name, *args, **kwargs):
        if name == "distributed":
            raise ImportError("no distributed")
        return real_import(name, *args, **kwargs)

    monkeypatch.setattr(builtins, "__import__", refuse)
    with pytest.raises(MissingDependencyError, match="distributed"):
        DaskBackend(local_workers=2)


def test_sweep_command_writes_table_figure_and_resumes(tmp_path, capsys):
    from puma_control.cli import main

    args = ["sweep", "computed-torque", "--grid", "kp=100,400", "--set", "duration=0.3", "--serial"]
    args += ["--out", str(tmp_path), "--no-progress"]
    assert main(args) == 0
    first = capsys.readouterr().out
    assert "2 points: 2 ok" in first and "resumed 0" in first
    for name in (
        "computed-torque.csv",
        "computed-torque.json",
        "computed-torque.png",
        "computed-torque.checkpoint.jsonl",
    ):
        assert (tmp_path / name).is_file()
    table = SweepTable.read(tmp_path / "computed-torque.csv")
    assert table.column("kp").tolist() == [100.0, 400.0]
    assert main(args) == 0
    assert "resumed 2" in capsys.readouterr().out


@pytest.mark.parametrize(
    "extra",
    [
        ["--grid", "kq=1,2"],
        ["--grid", "kp=a,b"],
        ["--grid", "kp"],
        ["--random", "kp=normal:0:1"],
        ["--grid", "kp=1", "--random", "kd=uniform:1:2"],
    ],
)
def test_sweep_command_refuses_bad_input_before_running(tmp_path, capsys, extra):
    from puma_control.cli import main

    assert main(["sweep", "computed-torque", *extra, "--out", str(tmp_path), "--serial"]) == 2
    assert "error" in capsys.readouterr().err
    assert not (tmp_path / "computed-torque.csv").exists()


def test_wilson_interval_against_published_values_and_its_coverage():
    from puma_control.sweeps.statistics import wilson_interval

    # Newcombe (1998), Table I: 81/263 -> 0.2553-0.3662; 15/148 -> 0.0624-0.1605 (95 %).
    assert wilson_interval(81, 263) == pytest.approx((0.2553, 0.3662), abs=5e-5)
    assert wilson_interval(15, 148) == pytest.approx((0.0624, 0.1605), abs=5e-5)
    low, high = wilson_interval(0, 20)
    assert low == 0.0 and 0.13 < high < 0.17
    assert wilson_interval(20, 20)[1] == 1.0 and wilson_interval(20, 20)[0] > 0.8
    # Coverage of the 95 % interval over seeded binomial draws is close to nominal.
    rng = np.random.default_rng(0)
    p, n = 0.3, 50
    draws = rng.binomial(n, p, 4000)
    covered = np.mean([low <= p <= high for low, high in (wilson_interval(int(k), n) for k in draws)])
    assert 0.93 < covered < 0.97
    with pytest.raises(InvalidInputError):
        wilson_interval(3, 2)
