"""The same bits as the CLI: summary.json, the phases' CSVs, sweep.csv, runs.csv and
stats.json for the same scenario and overrides, and the README's one-liner."""

import csv
import io
import json
import struct
import subprocess
import sys

import sarasim
from conftest import REPO, SARA, SARA_MC


def bits(x):
    return struct.pack("<d", x)


def test_run_writes_the_cli_files_byte_for_byte(cli, tmp_path):
    cli("run", SARA, "--set", "separation.offset_mm=35", "--out", tmp_path / "cli")
    mission = sarasim.load(SARA, set={"separation.offset_mm": 35}).run()
    written = mission.write(tmp_path / "py", plots=False)
    names = sorted(p.rsplit("/", 1)[-1] for p in written)
    assert names == sorted([f"{p}.csv" for p in mission.phases] + ["mission.csv"]) + ["summary.json"]
    for name in names:
        assert (tmp_path / "py" / name).read_bytes() == (tmp_path / "cli" / name).read_bytes(), name
    assert mission.summary_json() == (tmp_path / "cli" / "summary.json").read_text()
    for phase in mission.phases:
        assert mission.history_csv(phase) == (tmp_path / "cli" / f"{phase}.csv").read_text()


def test_summary_and_history_values_have_the_cli_bits(cli, tmp_path):
    cli("run", SARA, "--out", tmp_path)
    mission = sarasim.load(SARA).run()
    on_disk = json.loads((tmp_path / "summary.json").read_text())
    assert mission.summary == on_disk
    for phase in mission.phases:
        for key, value in on_disk[phase].items():
            got = mission.summary[phase][key]
            assert (got is None and value is None) or bits(got) == bits(value), (phase, key)
        rows = list(csv.reader(io.StringIO((tmp_path / f"{phase}.csv").read_text())))
        h = mission.history(phase)
        assert list(h) == rows[0]
        for j, name in enumerate(rows[0]):
            column = h[name]
            assert len(column) == len(rows) - 1
            for i, row in enumerate(rows[1:]):
                cell = row[j]
                if cell == "":
                    assert column[i] != column[i], (phase, name, i)  # NaN
                else:
                    assert bits(float(cell)) == bits(float(column[i])), (phase, name, i)


def test_mission_plots_are_written_like_the_cli(cli, tmp_path):
    cli("run", SARA, "--out", tmp_path / "cli")
    sarasim.load(SARA).run().write(tmp_path / "py")
    cli_plots = sorted(p.name for p in (tmp_path / "cli" / "plots").iterdir())
    py_plots = sorted(p.name for p in (tmp_path / "py" / "plots").iterdir())
    assert py_plots == cli_plots and cli_plots


def test_sweep_table_is_the_cli_sweep_csv(cli, tmp_path):
    cli(
        "sweep", SARA, "--vary", "separation.offset_mm=0:60:5", "--phase", "separation",
        "--out", tmp_path,
    )
    py = sarasim.sweep(
        sarasim.load(SARA), {"separation.offset_mm": "0:60:5"}, phases=["separation"]
    )
    assert py.to_csv() == (tmp_path / "sweep.csv").read_text()


def test_campaign_files_are_the_cli_runs_csv_and_stats_json(cli, tmp_path):
    cli(
        "montecarlo", SARA_MC, "--runs", "40", "--seed", "4", "--phase", "separation",
        "--phase", "restrainer", "--phase", "coast", "--out", tmp_path / "cli",
    )
    res = sarasim.montecarlo(
        sarasim.load(SARA_MC), 40, seed=4, phases=["separation", "restrainer", "coast"]
    )
    assert res.runs_csv() == (tmp_path / "cli" / "runs.csv").read_text()
    assert res.stats_json() == (tmp_path / "cli" / "stats.json").read_text()
    res.write(tmp_path / "py")
    for name in ["runs.csv", "stats.json"]:
        assert (tmp_path / "py" / name).read_bytes() == (tmp_path / "cli" / name).read_bytes()
    assert sorted(p.name for p in (tmp_path / "py" / "plots").iterdir()) == sorted(
        p.name for p in (tmp_path / "cli" / "plots").iterdir()
    )


def test_readme_one_liner_prints_the_cli_splashdown_speed(cli):
    command = (
        "import sarasim; print(sarasim.load('scenarios/sara.toml').run()"
        ".summary['descent']['velocity_splashdown_m_s'])"
    )
    readme = (REPO / "README.md").read_text()
    assert command in readme
    printed = subprocess.run(
        [sys.executable, "-c", command], cwd=REPO, capture_output=True, text=True, check=True
    ).stdout.strip()
    doc = json.loads(cli("run", SARA, "--json").stdout)
    assert bits(float(printed)) == bits(doc["descent"]["velocity_splashdown_m_s"])
    assert printed == repr(doc["descent"]["velocity_splashdown_m_s"])
