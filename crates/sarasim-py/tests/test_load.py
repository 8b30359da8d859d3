"""sarasim.load: paths, texts, set= overrides, and ScenarioError's attributes."""

from pathlib import Path

import pytest

import sarasim
from conftest import SARA, REPO


def test_load_accepts_a_path_a_pathlike_and_a_text():
    by_str = sarasim.load(SARA)
    by_path = sarasim.load(Path(SARA))
    by_text = sarasim.load((REPO / SARA).read_text())
    assert by_str.phases == ["separation", "restrainer", "coast", "entry", "stabilization", "descent"]
    assert by_path.phases == by_str.phases == by_text.phases
    assert by_str.origin == SARA
    assert by_text.origin == "<string>"
    assert by_str.sha256 == by_text.sha256
    assert len(by_str.sha256) == 64
    assert "[platform]" in by_str.text
    assert "Scenario" in repr(by_str)


def test_set_overrides_change_the_run_and_are_recorded():
    base = sarasim.load(SARA).run(phases=["separation"])
    moved = sarasim.load(SARA, set={"separation.offset_mm": 20}).run(phases=["separation"])
    assert sarasim.load(SARA, set={"separation.offset_mm": 35}).overrides == [
        "separation.offset_mm=35"
    ]
    a = base.summary["separation"]["pitch_rate_end_rad_s"]
    b = moved.summary["separation"]["pitch_rate_end_rad_s"]
    assert a != b
    assert moved.summary["provenance"]["overrides"] == ["separation.offset_mm=20"]


def test_set_values_are_written_as_toml_and_strings_as_the_cli_value_text():
    s = sarasim.load(
        SARA,
        set={
            "platform.mass_kg": 220.5,
            "integrator.max_steps": 500000,
            "aero.model": "newtonian",
            "platform.cg_from_nose_m": "0.2",
        },
    )
    assert s.overrides == [
        "platform.mass_kg=220.5",
        "integrator.max_steps=500000",
        "aero.model=newtonian",
        "platform.cg_from_nose_m=0.2",
    ]


def test_schema_error_names_file_line_column_and_key(tmp_path):
    text = (REPO / SARA).read_text().replace("mass_kg = 215.0", 'mass_kg = "heavy"', 1)
    path = tmp_path / "bad.toml"
    path.write_text(text)
    line = next(i for i, l in enumerate(text.splitlines(), 1) if 'mass_kg = "heavy"' in l)
    with pytest.raises(sarasim.ScenarioError) as info:
        sarasim.load(path)
    e = info.value
    assert isinstance(e, ValueError)
    assert e.kind == "schema"
    assert e.path == str(path)
    assert e.line == line
    assert e.column == 11
    assert e.key == "platform.mass_kg"
    assert f"{path}:{line}:11" in str(e)
    assert e.diagnostics[0]["key"] == "platform.mass_kg"


def test_syntax_error_is_located():
    with pytest.raises(sarasim.ScenarioError) as info:
        sarasim.load("[platform\nmass_kg = 1\n")
    e = info.value
    assert e.kind == "syntax"
    assert e.path == "<string>"
    assert e.line == 1
    assert e.column is not None


def test_bad_override_value_names_the_key_not_a_file():
    with pytest.raises(sarasim.ScenarioError) as info:
        sarasim.load(SARA, set={"platform.mass_kg": "heavy"})
    e = info.value
    assert e.key == "platform.mass_kg"
    assert e.path is None
    assert e.line == 1


def test_invalid_values_are_all_reported():
    with pytest.raises(sarasim.ScenarioError) as info:
        sarasim.load(SARA, set={"platform.mass_kg": -5.0, "platform.radius_m": -1.0})
    e = info.value
    assert e.kind == "invalid"
    keys = {d["key"] for d in e.diagnostics}
    assert {"platform.mass_kg", "platform.radius_m"} <= keys


def test_malformed_override_key_is_an_override_error():
    with pytest.raises(sarasim.ScenarioError) as info:
        sarasim.load(SARA, set={"platform..mass_kg": 1})
    assert info.value.kind == "override"
    assert info.value.key == "platform..mass_kg"


def test_unsupported_override_type_is_a_type_error():
    with pytest.raises(TypeError):
        sarasim.load(SARA, set={"platform.mass_kg": object()})


def test_missing_file_is_file_not_found():
    with pytest.raises(FileNotFoundError):
        sarasim.load("scenarios/no-such-file.toml")


def test_scenario_error_survives_pickling():
    import pickle

    with pytest.raises(sarasim.ScenarioError) as info:
        sarasim.load(SARA, set={"platform.mass_kg": "heavy"})
    e = pickle.loads(pickle.dumps(info.value))
    assert (e.key, e.line, str(e)) == (info.value.key, info.value.line, str(info.value))
