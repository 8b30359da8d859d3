"""Scenario.run and Mission: summary, mission figures, warnings, requirements, histories,
DataFrames, and SimulationError's attributes."""

import math

import numpy as np
import pytest

import sarasim
from conftest import REPO, SARA, needs_pandas, without_pandas


@pytest.fixture(scope="module")
def mission():
    return sarasim.load(SARA, set={"requirements.max_splashdown_speed_m_s": 12}).run()


def test_summary_is_summary_json_as_nested_dicts(mission):
    s = mission.summary
    assert list(s)[: len(mission.phases)] == mission.phases
    assert {"warnings", "mission", "requirements", "provenance"} <= set(s)
    v = s["descent"]["velocity_splashdown_m_s"]
    assert isinstance(v, float) and 9.0 < v < 12.0
    assert all(isinstance(x, float) or x is None for x in s["coast"].values())
    assert s["provenance"]["scenario"] == SARA


def test_mission_block_names_the_phases_of_its_extremes(mission):
    m = mission.mission
    assert m == mission.summary["mission"]
    assert m["flight_time_s"] > 800.0
    # the main parachute's opening (12.45 g) is above stabilisation's deceleration peak (12.42 g)
    assert m["phase_max_axial_g"] == "descent"
    assert m["max_axial_g"] >= mission.summary["stabilization"]["max_axial_g"]
    assert m["velocity_splashdown_m_s"] == mission.summary["descent"]["velocity_splashdown_m_s"]


def test_requirements_are_checked(mission):
    (check,) = mission.requirements
    assert check["name"] == "max_splashdown_speed_m_s"
    assert check["verdict"] == "met"
    assert check["limit"] == 12.0
    assert check["phase"] == "descent"


def test_warnings_are_a_list_of_str(mission):
    assert isinstance(mission.warnings, list)
    assert all(isinstance(w, str) for w in mission.warnings)


def test_history_is_a_dict_of_float_arrays_with_unit_suffixed_names(mission):
    h = mission.history("descent")
    assert "t_s" in h and "altitude_m" in h
    n = len(h["t_s"])
    assert n > 10
    for name, column in h.items():
        assert isinstance(column, np.ndarray) and column.dtype == np.float64, name
        assert column.shape == (n,), name
    assert np.all(np.diff(h["t_s"]) >= 0.0)
    assert h["altitude_m"][-1] == pytest.approx(0.0, abs=1e-6)
    # the paper's program name selects the same phase
    assert np.array_equal(mission.history("trajdin")["t_s"], h["t_s"])


def test_history_of_a_phase_that_did_not_run_is_a_key_error():
    m = sarasim.load(SARA).run(phases=["separation"])
    assert m.phases == ["separation"]
    with pytest.raises(KeyError):
        m.history("coast")
    with pytest.raises(ValueError):
        m.history("orbit")


def test_phases_run_in_flight_order_whatever_the_request_order():
    m = sarasim.load(SARA).run(phases=["restr", "separation"])
    assert m.phases == ["separation", "restrainer"]


def test_unconfigured_phase_is_a_scenario_error():
    only_separation = sarasim.load("scenarios/paper/fig3.toml")
    assert only_separation.phases == ["separation"]
    with pytest.raises(sarasim.ScenarioError) as info:
        only_separation.run(phases=["coast"])
    assert info.value.kind == "input"
    assert "[coast]" in str(info.value)
    with pytest.raises(sarasim.ScenarioError):
        sarasim.load(SARA).run(phases=["orbit"])


def test_simulation_error_has_phase_time_state_and_the_finished_phases():
    s = sarasim.load(SARA, set={"integrator.max_steps": 20})
    with pytest.raises(sarasim.SimulationError) as info:
        s.run()
    e = info.value
    assert isinstance(e, RuntimeError)
    assert e.phase in s.phases
    assert isinstance(e.time_s, float) and math.isfinite(e.time_s)
    assert isinstance(e.state, str) and e.state
    assert e.phase in str(e)
    if e.partial is not None:
        assert e.phase not in e.partial.phases


@needs_pandas
def test_to_pandas_is_the_history_as_a_data_frame(mission):
    df = mission.to_pandas("descent")
    h = mission.history("descent")
    assert list(df.columns) == list(h)
    assert np.array_equal(df["altitude_m"].to_numpy(), h["altitude_m"])


@without_pandas
def test_to_pandas_without_pandas_says_how_to_install_it(mission):
    with pytest.raises(ImportError, match="pip install pandas"):
        mission.to_pandas("descent")


LIMITS = """
[[requirements.limits]]
output = "descent.opening_load_main_n"
max = 50e3

[[requirements.limits]]
output = "mission.vertical_speed_splashdown_m_s"
max = 8.0
name = "vertical_splashdown"
"""


def test_a_limit_on_any_output_is_checked_against_its_value():
    text = (REPO / SARA).read_text() + LIMITS
    m = sarasim.load(text).run(phases=["descent"])
    by_name = {r["name"]: r for r in m.requirements}
    load = by_name["descent.opening_load_main_n.max"]
    assert load["output"] == "descent.opening_load_main_n"
    assert load["sense"] == "max"
    assert load["value"] == m.summary["descent"]["opening_load_main_n"]
    assert load["verdict"] == ("met" if load["value"] <= 50e3 else "violated")
    vertical = by_name["vertical_splashdown"]
    assert vertical["value"] == m.summary["mission"]["vertical_speed_splashdown_m_s"]
    assert vertical["verdict"] == "violated"  # SARA splashes down at about 10 m/s


def test_a_limit_on_a_key_the_phase_does_not_report_names_the_keys_it_has():
    text = (REPO / SARA).read_text() + LIMITS.replace("opening_load_main_n", "opening_load_mian_n")
    with pytest.raises(sarasim.ScenarioError) as e:
        sarasim.load(text).run(phases=["descent"])
    assert "no summary key `opening_load_mian_n`" in str(e.value)
    assert "opening_load_main_n" in str(e.value)
