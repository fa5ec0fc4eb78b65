"""Fit, predict and plot, as a notebook would (each block a cell).

1. fit eq. 2, k(x) = k0 [beta_k + (1 - beta_k) e^(-gamma_k x)], to the shipped compression tests;
2. predict the oedometer curve with a small DEM ensemble (calibrate: fit -> draws -> members -> band);
3. plot the fitted law with its k0 interval, and the band against the measured curve.

Run:  PYTHONPATH=build/python /usr/bin/python3 examples/fit_predict_plot.py [OUT.png]
Needs matplotlib (Debian's python3-matplotlib, installed by scripts/setup.sh). The ensemble is
small (4 members of 60 particles) so that it runs in about a minute; `swelldem.calibrate()` with no
arguments is the full main job.
"""
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

import swelldem  # noqa: E402

# %% 1. The fit of eq. 2
compression = os.path.join(swelldem.data_dir(), "compression", "synthetic_couscous.csv")
fit = swelldem.fit(compression)
p = {n: fit["parameters"][n]["value"] for n in fit["parameter_order"]}
print("fit:", ", ".join(f"{n} = {v:.4g}" for n, v in p.items()), f"(lack of fit p = {fit['lack_of_fit']['p_value']:.2g})")

# %% 2. The ensemble prediction (the fit is made again inside, with the same options)
cal = swelldem.calibrate(members=4, threads=2, force=0.5, set={"n_particles": 60, "curve_points": 12},
                         progress=lambda done, total: print(f"member {done}/{total}", file=sys.stderr))
s = cal["summary"]
print(f"band vs measurement: RMSE = {s['compare']['rmse']:.3g}, inside the band: {s['compare']['inside_band']:.0%}")

# %% 3. Plots
fig, (left, right) = plt.subplots(1, 2, figsize=(10, 4))
x = np.linspace(0, 0.5, 200)
k = p["k0"] * (p["beta_k"] + (1 - p["beta_k"]) * np.exp(-p["gamma_k"] * x))  # eq. 2
left.plot(x, k, label="eq. 2, fitted")
for bound in fit["parameters"]["k0"]["ci95"]:  # the law at the ends of k0's 95 % interval
    left.plot(x, k * bound / p["k0"], "--", color="grey", lw=0.8)
left.set(xlabel="x", ylabel="k [N/m$^2$]", title="stiffness law")
left.legend()
band = cal["band"]
right.fill_between(band["x"], band["lo"], band["hi"], alpha=0.3, label="95 % band")
right.plot(band["x"], band["mean"], label="ensemble mean")
for m in cal["members"]:
    right.plot(m["x"], m["dh_h0"], lw=0.5, color="grey")
table = np.loadtxt(os.path.join(swelldem.data_dir(), "oedometer", "measured_F0.5N.csv"), delimiter=",", skiprows=1)
tau_h = s["compare"].get("tau", 6 * 3600) / 3600  # eq. 3's tau, fitted against the mean when the file has time
right.plot(0.5 * (1 - np.exp(-table[:, 0] / tau_h)), table[:, 1] / 100, "k.", label="measured")
right.set(xlabel="x", ylabel="$\\Delta h / h_0$", title="oedometer")
right.legend()
out = sys.argv[1] if len(sys.argv) > 1 else "fit_predict_plot.png"
fig.tight_layout()
fig.savefig(out, dpi=120)
print("wrote", out)
