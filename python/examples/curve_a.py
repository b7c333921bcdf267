"""A notebook-style walk through one run: load curve A, step it, watch the segregation error
M fall, and plot it (and the swarm at the end) with matplotlib.

    python python/examples/curve_a.py [out.png]

Each block below is a notebook cell.
"""

import sys
from pathlib import Path

import matplotlib

matplotlib.use("Agg")  # no display needed; in a notebook, drop this line
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

import swarmseg  # noqa: E402

ROOT = Path(__file__).resolve().parents[2]
out = Path(sys.argv[1]) if len(sys.argv) > 1 else Path("curve-a.png")

# %% The scene: curve A of the paper, 13 robots in 3 groups.
scene = swarmseg.Scene.load(ROOT / "scenes/curve-a.toml")
print(scene)

# %% Step it, 50 control steps at a time, reading M (docs/semantics.md §3) as it goes.
sim = swarmseg.Simulation(scene)
first = sim.measures()
time, error, mixed = [0.0], [first["segregation_error"]], [first["mixed_pairs"]]
segregated_at = None
while not sim.done:
    sim.step(50)
    m = sim.measures()
    time.append(sim.time)
    error.append(m["segregation_error"])
    mixed.append(m["mixed_pairs"])
    if m["segregated"] and segregated_at is None:
        segregated_at = sim.time
summary = sim.summary()
print(f"segregated: {summary['segregated']} (from step {summary['steps_to_segregation']})")

# %% Plot M over time, and where the robots ended up.
fig, (ax, world) = plt.subplots(1, 2, figsize=(11, 4.2))
ax.plot(time, error, color="C0")
ax.set(xlabel="time (s)", ylabel="segregation error M (m²)", title="curve A: M over time")
ax.grid(True, alpha=0.3)
# M = 0 is not yet segregated: robots of different groups may still be within c.
pairs = ax.twinx()
pairs.step(time, mixed, where="post", color="C1", lw=1)
pairs.set_ylabel("mixed pairs within c", color="C1")
if segregated_at is not None:
    ax.axvline(segregated_at, color="grey", ls="--", lw=1)
    ax.annotate(" segregated", (segregated_at, 0.8 * max(error)), color="grey")
q, g = sim.positions, sim.groups
colors = ["tab:red", "tab:green", "tab:blue"]
for k in range(len(scene.group_sizes)):
    world.scatter(*q[g == k].T, s=40, color=colors[k % 3], label=f"group {k}")
world.set(xlabel="x (m)", ylabel="y (m)", title=f"the swarm at t = {sim.time:.0f} s", aspect="equal")
world.margins(0.1, 1.2)
world.legend(loc="upper center", ncol=3, frameon=False)
fig.tight_layout()
fig.savefig(out, dpi=110)
print(f"wrote {out}")
