"""The worked example of docs/python.md: the paper's Fig. 7 system (e = 0.9, nu_bar = 0.05,
T_H/T_C = 1, L/d = 35) by the Navier-Stokes BVP with no-slip walls and by a short MD run, the
Knudsen layers of the MD profile, and a figure.

    PYTHONPATH=build/python /usr/bin/python3 examples/python/worked_example.py [OUTPUT_DIR]

Writes OUTPUT_DIR/worked_example.png (default: the current directory). Units: m = 1, x in units
of L, T in units of T_C.
"""

import pathlib
import sys
import tomllib

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

import knudsen  # noqa: E402

out = pathlib.Path(sys.argv[1] if len(sys.argv) > 1 else ".")
out.mkdir(parents=True, exist_ok=True)
root = pathlib.Path(__file__).resolve().parents[2]

# 1. The BVP of Section 3.2: eqs 8, 17, 18, 24 with no-slip walls (eqs 25-28)
bvp = knudsen.solve_bvp("garzo-dufty", nu_bar=0.05, e=0.9, ratio=1, L_over_d=35)
print(f"BVP: {bvp.nodes} mesh nodes, error estimate {bvp.error_estimate:.1e}, "
      f"T(L/2) = {bvp(0.5).T:.5f}, {1e3 * bvp.seconds:.2f} ms")

# 2. MD of the same system: the paper's scene, at 1/30 of its run length (a second or two)
scene = tomllib.loads((root / "examples/paper/fig7.toml").read_text())
scene["run"] = {"equilibrate": 300, "collect": 300}
run = knudsen.md.run(scene, progress=False)
md = run.profiles
print(f"MD: N = {run.summary['N']}, {run.summary['collisions_per_particle']:.0f} collisions per "
      f"particle, T_mean = {run.summary['T_mean']:.4f} +- {run.summary['T_mean_se']:.4f}")

# 3. The theory's heat flux with the measured nu and T, and where the Knudsen layers end
flux = knudsen.heat_flux(md, "garzo-dufty", e=0.9, L_over_d=35)
layers = knudsen.layer(md, theory="garzo-dufty", e=0.9, L_over_d=35)
cold, hot = layers["walls"]["cold"], layers["walls"]["hot"]
print(f"layers (2.5 lambda_wall rule): {cold['rule_2_5']:.3f} L at the cold wall, "
      f"{hot['rule_2_5']:.3f} L at the hot wall")
if layers["interior_error_percent"] is not None:
    print(f"interior heat-flux error {layers['interior_error_percent']:+.1f}% "
          f"+- {layers['interior_error_uncertainty']:.1f}")
for name, wall in (("cold", cold), ("hot", hot)):
    if wall["error_edge"] is None:  # the detector says why it cannot tell
        print(f"heat-flux error edge, {name} wall: {wall['error_edge_note']}")
    else:
        low, high = wall["error_edge_interval"]
        print(f"heat-flux error edge, {name} wall: {wall['error_edge']:.3f} L, 95% within "
              f"[{low:.3f}, {'open' if high is None else f'{high:.3f}'}] "
              f"({wall['error_edge_method']}, p = {wall['error_edge_p_value']:.1g})")

# 4. The figure: T and nu, BVP against MD, and the heat-flux error with the layers
x = np.linspace(0, 1, 201)
curve = bvp(x)
fig, (left, middle, right) = plt.subplots(1, 3, figsize=(12, 3.6), constrained_layout=True)
left.plot(x, curve.T, label="BVP (no-slip)")
left.errorbar(md["x"], md["T"], yerr=md["T_se"], fmt="o", ms=3, label="MD")
left.set(xlabel="x / L", ylabel="T / T_C")
middle.plot(x, curve.nu, label="BVP (no-slip)")
middle.errorbar(md["x"], md["nu"], yerr=md["nu_se"], fmt="o", ms=3, label="MD")
middle.set(xlabel="x / L", ylabel="nu")
right.plot(flux["x"], flux["q_error_percent"], "o-", ms=3)
for edge in (cold["rule_2_5"], 1 - hot["rule_2_5"]):
    right.axvline(edge, ls="--", c="gray")
right.set(xlabel="x / L", ylabel="q error (%)", title="Garzó–Dufty, 2.5 λ_wall lines")
left.legend()
fig.savefig(out / "worked_example.png", dpi=100)
print(f"wrote {out / 'worked_example.png'}")
