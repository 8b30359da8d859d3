"""The SARA mission from Python: fly it, plot the descent, sweep the separation offset and run
a small Monte Carlo campaign into a pandas DataFrame.

    python examples/python/sara_mission.py [OUT_DIR]      # from the repository root

Needs the sarasim package (README, "Python"), matplotlib and pandas. Writes
OUT_DIR/descent.png and OUT_DIR/offset_sweep.png (default OUT_DIR: out/python).
"""

import sys
from pathlib import Path

import matplotlib

matplotlib.use("Agg")  # files only, no window
import matplotlib.pyplot as plt

import sarasim

out = Path(sys.argv[1] if len(sys.argv) > 1 else "out/python")
out.mkdir(parents=True, exist_ok=True)

# 1. The whole flight, separation to splashdown.
scenario = sarasim.load("scenarios/sara.toml")
mission = scenario.run()
print(f"splashdown at {mission.summary['descent']['velocity_splashdown_m_s']:.3f} m/s, "
      f"{mission.mission['downrange_splashdown_m'] / 1000:.1f} km downrange, "
      f"after {mission.mission['flight_time_s']:.1f} s")

# 2. The descent: altitude and speed against time.
descent = mission.history("descent")
fig, (ax_h, ax_v) = plt.subplots(2, 1, sharex=True, figsize=(7, 6))
ax_h.plot(descent["t_s"], descent["altitude_m"] / 1000)
ax_h.set_ylabel("altitude (km)")
ax_v.plot(descent["t_s"], descent["velocity_m_s"])
ax_v.set_ylabel("speed (m/s)")
ax_v.set_xlabel("mission time (s)")
fig.suptitle("SARA descent under the drag and main parachutes")
fig.savefig(out / "descent.png", dpi=100)

# 3. Sweep the separation offset: the platform's pitch rate after separation.
sweep = sarasim.sweep(scenario, {"separation.offset_mm": "0:60:5"}, phases=["separation"])
table = sweep.table
fig, ax = plt.subplots(figsize=(7, 4))
ax.plot(table["separation.offset_mm"], table["separation.pitch_rate_end_rad_s"], "o-")
ax.set_xlabel("separation offset x0 (mm)")
ax.set_ylabel("platform pitch rate (rad/s)")
fig.savefig(out / "offset_sweep.png", dpi=100)
best = table["separation.offset_mm"][abs(table["separation.pitch_rate_end_rad_s"]).argmax()]
print(f"largest pitch rate at x0 = {best:g} mm")

# 4. A small Monte Carlo campaign over sara-mc.toml's dispersions, as a DataFrame.
campaign = sarasim.montecarlo(sarasim.load("scenarios/sara-mc.toml"), runs=200, seed=1)
runs = campaign.to_pandas()
ok = runs[runs["status"] == "ok"]
print(f"{len(ok)} of {len(runs)} runs ok; splashdown speed "
      f"{ok['mission.velocity_splashdown_m_s'].mean():.2f} ± "
      f"{ok['mission.velocity_splashdown_m_s'].std():.2f} m/s")
for req in campaign.requirements:
    print(f"P({req['name']} <= {req['limit']:g}) = {req['probability']:.3f} "
          f"[{req['lower_95']:.3f}, {req['upper_95']:.3f}]")
