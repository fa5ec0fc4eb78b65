"""swelldem as the simulator of a calibration loop.

Calibration frameworks (GrainLearning, a Bayesian filter, an optimiser) call the simulator with a
table of parameter sets and expect one simulated curve per set. `simulate_table` is that
function: rows of (k0, beta_k, gamma_k) in, an array of dh/h0 curves on a common x grid out.
`grainlearning_callback` adapts it to GrainLearning's callback shape (the system's `param_data`
in, `set_sim_data` out). The loop at the bottom weighs a few parameter sets by their misfit to the
shipped measured curve, the first step of such a framework's iterations.

Run:  PYTHONPATH=build/python /usr/bin/python3 examples/calibration_loop.py
The scene is small (40 particles, quasi-static driver) so that the loop takes well under a minute;
a real calibration would use the full scene (`swelldem.Scene()`) and more sets.
"""
import concurrent.futures
import os

import numpy as np

import swelldem

X_MAX = 0.5
X_GRID = np.linspace(0.0, 0.45, 10)  # where every curve is compared
SCENE = {"n_particles": 40, "driver": "quasi_static", "qs_tolerance": 1e-2, "curve_points": 10, "x_max": X_MAX}


def simulate_one(k0, beta_k, gamma_k):
    """dh/h0 on X_GRID for one parameter set (eq. 2's k0 in N/m^2, beta_k, gamma_k)."""
    run = swelldem.simulate(set={**SCENE, "k0": k0, "beta_k": beta_k, "gamma_k": gamma_k}, threads=1)
    return np.interp(X_GRID, run["curve"]["x"], run["curve"]["dh_h0"])


def simulate_table(parameters, workers=2):
    """Rows of (k0, beta_k, gamma_k) -> array (rows, len(X_GRID)) of dh/h0 curves.

    swelldem releases the GIL, so the rows run on `workers` Python threads at once.
    """
    with concurrent.futures.ThreadPoolExecutor(max_workers=workers) as pool:
        return np.array(list(pool.map(lambda row: simulate_one(*row), parameters)))


def grainlearning_callback(system, **_):
    """GrainLearning's simulator callback: one curve (1 observable x steps) per parameter set."""
    curves = simulate_table(np.asarray(system.param_data))
    system.set_sim_data([np.array(c, ndmin=2) for c in curves])


def measured_curve(tau_h=6.0):
    """The shipped measured curve on X_GRID: its time axis mapped to x with eq. 3, x = x_max (1 - e^(-t/tau))."""
    table = np.loadtxt(os.path.join(swelldem.data_dir(), "oedometer", "measured_F0.5N.csv"), delimiter=",",
                       skiprows=1)
    x = X_MAX * (1.0 - np.exp(-table[:, 0] / tau_h))
    return np.interp(X_GRID, x, table[:, 1] / 100.0)


def main():
    fit = swelldem.fit(os.path.join(swelldem.data_dir(), "compression", "synthetic_couscous.csv"))
    k0, beta_k, gamma_k = (fit["parameters"][n]["value"] for n in fit["parameter_order"])
    print(f"fit of eq. 2: k0 = {k0:.3g} N/m^2, beta_k = {beta_k:.3g}, gamma_k = {gamma_k:.3g}")
    # A few sets around the fit (the framework would draw them from its proposal).
    table = np.array([[k0 * f, beta_k, gamma_k * g] for f in (0.5, 1.0, 2.0) for g in (0.8, 1.25)])
    curves = simulate_table(table)
    target = measured_curve()
    misfit = np.sqrt(np.mean((curves - target) ** 2, axis=1))
    weights = np.exp(-0.5 * (misfit / misfit.min()) ** 2)
    weights /= weights.sum()
    print("k0 [N/m^2]   gamma_k   RMSE(dh/h0)   weight")
    for (k, _, g), m, w in zip(table, misfit, weights):
        print(f"{k:10.3g}  {g:8.3g}  {m:12.4g}  {w:7.3f}")
    best = table[np.argmax(weights)]
    print(f"best set: k0 = {best[0]:.3g} N/m^2, gamma_k = {best[2]:.3g}")


if __name__ == "__main__":
    main()
