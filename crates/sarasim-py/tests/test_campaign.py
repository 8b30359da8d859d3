"""sarasim.montecarlo and sarasim.sweep: tables, statistics, determinism, shards, progress,
and the GIL released while the runs fly."""

import threading
import time

import numpy as np
import pytest

import sarasim
from conftest import SARA, SARA_MC, needs_pandas

FAST = ["separation", "restrainer", "coast"]


@pytest.fixture(scope="module")
def mc():
    return sarasim.load(SARA_MC)


def test_campaign_of_1000_runs_is_the_same_with_1_and_2_threads(mc):
    one = sarasim.montecarlo(mc, 1000, seed=3, threads=1)
    two = sarasim.montecarlo(mc, 1000, seed=3, threads=2)
    assert one.runs_csv() == two.runs_csv()
    assert one.stats == two.stats
    r = one.runs
    assert r["index"].dtype == np.int64
    assert np.array_equal(r["index"], np.arange(1000))
    assert one.stats["runs"]["total"] == 1000


def test_runs_table_has_inputs_outputs_status_and_error(mc):
    res = sarasim.montecarlo(mc, 20, seed=1, phases=FAST)
    r = res.runs
    assert list(r) == ["index", *res.inputs, *res.outputs, "status", "error"]
    assert res.inputs == res.stats["campaign"]["inputs"]
    for name in res.inputs + res.outputs:
        assert r[name].dtype == np.float64 and r[name].shape == (20,)
    assert set(r["status"]) <= {"ok", "sample_error", "load_error", "sim_error"}
    assert "coast.apogee_m" in res.outputs
    assert "MonteCarlo" in repr(res)
    assert "runs" in res.stats_table()


def test_statistics_and_requirement_probabilities_are_those_of_stats_json(mc):
    import json

    res = sarasim.montecarlo(mc, 50, seed=2, phases=FAST, set={"requirements.max_g_m": 1e-4})
    assert json.loads(res.stats_json()) == res.stats
    (req,) = [q for q in res.requirements if q["name"] == "max_g_m"]
    assert req == [q for q in res.stats["requirements"] if q["name"] == "max_g_m"][0]
    ok = res.runs["status"] == "ok"
    met = np.sum(res.runs["mission.max_g_m"][ok] <= 1e-4)
    assert req["successes"] == met and req["trials"] == ok.sum()
    apogee = [c for c in res.stats["outputs"] if c["name"] == "coast.apogee_m"][0]
    assert apogee["mean"] == pytest.approx(np.mean(res.runs["coast.apogee_m"][ok]), rel=1e-12)


def test_shards_split_the_campaign_into_the_same_rows(mc):
    whole = sarasim.montecarlo(mc, 30, seed=5, phases=FAST)
    a = sarasim.montecarlo(mc, 30, seed=5, phases=FAST, shard="1/2")
    b = sarasim.montecarlo(mc, 30, seed=5, phases=FAST, shard=(2, 2))
    assert a.stats["campaign"]["shard"] == "1/2"
    joined = np.concatenate([a.runs["coast.apogee_m"], b.runs["coast.apogee_m"]])
    assert np.array_equal(joined, whole.runs["coast.apogee_m"], equal_nan=True)
    with pytest.raises(sarasim.ScenarioError):
        sarasim.montecarlo(mc, 30, shard="3/2")


def test_bad_campaign_arguments_are_errors(mc):
    with pytest.raises(sarasim.ScenarioError):
        sarasim.montecarlo(mc, 0)
    with pytest.raises(ValueError):
        sarasim.montecarlo(mc, 10, threads=0)
    with pytest.raises(TypeError):
        sarasim.montecarlo(mc, 10, progress=42)


def test_progress_callback_reaches_the_total(mc):
    seen = []
    sarasim.montecarlo(mc, 200, phases=FAST, progress=lambda done, total: seen.append((done, total)))
    assert seen and seen[-1] == (200, 200)
    assert all(t == 200 for _, t in seen)
    assert [d for d, _ in seen] == sorted(d for d, _ in seen)


def test_tqdm_like_progress_gets_updates_that_add_up(mc):
    class Bar:
        n = 0

        def update(self, k):
            self.n += k

    bar = Bar()
    sarasim.montecarlo(mc, 100, phases=FAST, progress=bar)
    assert bar.n == 100


def test_exception_in_progress_is_raised_after_the_runs(mc):
    def fail(done, total):
        raise KeyError("stop")

    with pytest.raises(KeyError):
        sarasim.montecarlo(mc, 50, phases=FAST, progress=fail)


def test_a_python_thread_keeps_running_during_a_campaign(mc):
    stamps = []
    stop = threading.Event()

    def count():
        while not stop.is_set():
            stamps.append(time.perf_counter())
            time.sleep(0.001)

    t = threading.Thread(target=count)
    t.start()
    try:
        time.sleep(0.05)
        start = time.perf_counter()
        sarasim.montecarlo(mc, 1000, seed=9, threads=1)
        end = time.perf_counter()
    finally:
        stop.set()
        t.join()
    during = [s for s in stamps if start < s < end]
    # a held GIL would freeze the counter for the whole campaign; released, it ticks at
    # about 1 kHz (a tenth of that is plenty to tell)
    assert end - start > 0.1
    assert len(during) > 0.1 * (end - start) * 1000, (len(during), end - start)


@needs_pandas
def test_campaign_to_pandas(mc):
    res = sarasim.montecarlo(mc, 10, phases=FAST)
    df = res.to_pandas()
    assert list(df.columns) == list(res.runs)
    assert len(df) == 10


def test_sweep_over_a_range_and_a_list():
    s = sarasim.load(SARA)
    by_range = sarasim.sweep(s, {"separation.offset_mm": "0:60:20"}, phases=["separation"])
    by_list = sarasim.sweep(s, {"separation.offset_mm": [0, 20, 40, 60]}, phases=["separation"])
    assert by_range.keys == ["separation.offset_mm"]
    assert by_range.to_csv() == by_list.to_csv()
    t = by_range.table
    assert np.array_equal(t["separation.offset_mm"], [0.0, 20.0, 40.0, 60.0])
    assert list(t["status"]) == ["ok"] * 4
    rate = t["separation.pitch_rate_end_rad_s"]
    one = sarasim.load(SARA, set={"separation.offset_mm": 40}).run(phases=["separation"])
    assert rate[2] == one.summary["separation"]["pitch_rate_end_rad_s"]
    assert "Sweep" in repr(by_range)


def test_sweep_grid_is_the_product_with_the_last_key_fastest():
    s = sarasim.load(SARA)
    g = sarasim.sweep(
        s,
        {"separation.offset_mm": [0, 30], "platform.mass_kg": [200.0, 215.0, 230.0]},
        phases=["separation"],
        threads=2,
    )
    t = g.table
    assert list(t["separation.offset_mm"]) == [0, 0, 0, 30, 30, 30]
    assert list(t["platform.mass_kg"]) == [200.0, 215.0, 230.0] * 2


def test_sweep_failed_points_are_rows_and_bad_keys_are_errors():
    s = sarasim.load(SARA)
    t = sarasim.sweep(s, {"platform.mass_kg": [215.0, -1.0]}, phases=["separation"]).table
    assert t["status"][0] == "ok" and "mass_kg" in t["status"][1]
    assert np.isnan(t["separation.pitch_rate_end_rad_s"][1])
    with pytest.raises(sarasim.ScenarioError):
        sarasim.sweep(s, {"separation.no_such_key": "0:1:1"})
    with pytest.raises(sarasim.ScenarioError):
        sarasim.sweep(s, {"separation.offset_mm": "0:1"})


def test_sweep_progress_reaches_the_number_of_points():
    seen = []
    sarasim.sweep(
        sarasim.load(SARA),
        {"separation.offset_mm": "0:60:5"},
        phases=["separation"],
        progress=lambda d, n: seen.append((d, n)),
    )
    assert seen[-1] == (13, 13)


@needs_pandas
def test_sweep_to_pandas():
    df = sarasim.sweep(
        sarasim.load(SARA), {"separation.offset_mm": [0, 35]}, phases=["separation"]
    ).to_pandas()
    assert list(df["separation.offset_mm"]) == [0.0, 35.0]


def test_validate_runs_every_check_and_none_fails():
    report = sarasim.validate()
    counts = report["counts"]
    assert counts["analytic failures"] == 0
    assert len(report["checks"]) == (
        counts["pass"] + counts["fail"] + counts["not reproducible"] + counts["not a claim"]
    )
    assert {"id", "kind", "claim", "status"} <= set(report["checks"][0])
