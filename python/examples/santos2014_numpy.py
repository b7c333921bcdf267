"""Your own controller in a few lines of NumPy: Santos et al. 2014's segregation law, run on
the same scene and seed as the built-in `santos2014` controller, and compared with it.

    python python/examples/santos2014_numpy.py [scenes/santos2014-paper.toml] [--rapier]

The law (docs/semantics.md, the baseline): robot i is pulled towards every other robot j by
the potential U(r) = alpha (1/2 (r - d)^2 + ln r + d / r), d = d_same within a type and d_other
across, and damped by the velocity differences:

    u_i = sum_j [ -U'(r_ij) q_ij / r_ij - (v_i - v_j) ],  U'(r) = alpha (r - d) (1 + 1 / r^2)

The controller returns forces, m u_i. The printout compares the two runs' summaries and
final positions: equal to rounding.
"""

import sys
from pathlib import Path

import numpy as np

import swarmseg

ROOT = Path(__file__).resolve().parents[2]


def santos2014(alpha: float, d_same: float, d_other: float, mass: float, local: bool = False):
    """The law as a swarmseg controller: ``f(obs) -> forces``. ``local``: sum over the
    neighbours within c (the obs's CSR lists) instead of every robot."""

    def control(obs):
        q, v, g = obs.positions, obs.velocities, obs.groups
        n = len(q)
        if local:
            i = np.repeat(np.arange(n), np.diff(obs.indptr))
            j = obs.indices
        else:
            i, j = np.nonzero(~np.eye(n, dtype=bool))  # row by row, j ascending
        qij = q[i] - q[j]
        r = np.linalg.norm(qij, axis=1)
        d = np.where(g[i] == g[j], d_same, d_other)
        slope = alpha * (r - d) * (1.0 + 1.0 / (r * r))
        pair = -qij * (slope / r)[:, None]
        if local:
            pair -= v[i] - v[j]
            u = np.zeros_like(q)
        else:
            # Over every robot, sum_j (v_i - v_j) = n v_i - sum_j v_j: the built-in computes
            # the damping this way (O(1) a robot), and so does this, so that the two runs
            # agree bit for bit, not only to rounding.
            u = -(v * n - v.sum(axis=0))
        np.add.at(u, i, pair)  # in order: robot i's terms j = 0, 1, ... as the built-in sums
        return mass * u

    return control


def compare(scene: swarmseg.Scene) -> dict:
    """Runs `scene` with the built-in law and with the NumPy one; returns both summaries and
    the largest difference of the final positions."""
    law = scene_law(scene)
    builtin = swarmseg.Simulation(scene)
    ours = swarmseg.Simulation(scene, controller=law)
    a, b = builtin.run(), ours.run()
    return {
        "builtin": a,
        "numpy": b,
        "max_position_difference": float(np.abs(builtin.positions - ours.positions).max()),
    }


def scene_law(scene: swarmseg.Scene):
    """The NumPy law with the scene's own parameters (its [controller] table)."""
    c = scene.get("controller")
    return santos2014(
        c["alpha"], c["d_same"], c["d_other"], scene.mass, local=c["neighbourhood"] == "local"
    )


def main(argv):
    path = next((a for a in argv if not a.startswith("--")), ROOT / "scenes/santos2014-paper.toml")
    scene = swarmseg.Scene.load(path)
    if "--rapier" in argv:
        scene = scene.edit({"backend": "rapier"})
    result = compare(scene)
    a, b = result["builtin"], result["numpy"]
    print(f"{scene.name} on {scene.backend}, seed {scene.seed}, {scene.steps} steps")
    print(f"{'':24}{'built-in':>24}{'numpy':>24}")
    for key in ("segregated", "segregation_error", "mixed_pairs", "min_distance", "wall_s"):
        print(f"{key:24}{a[key]!s:>24}{b[key]!s:>24}")
    print(f"largest difference of the final positions: {result['max_position_difference']:.3g} m")


if __name__ == "__main__":
    main(sys.argv[1:])
