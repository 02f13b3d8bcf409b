"""Seed 002 §2: the under-chassis equipment as a dynamic vibration absorber of the carbody's first
vertical bending mode. Repeats the study of its Fig. 5: the main-mass acceleration response of the
2-DOF model for several damping ratios, all passing through the fixed points P and Q, computed
from raildyn's linearised model and checked against the closed form eq. (5); one damping ratio
is also run in the time domain under the 3200 N excitation.

    python3 examples/absorber_study.py [--out absorber_study.png]
"""

from __future__ import annotations

import argparse
from pathlib import Path

import numpy as np

import raildyn as rd
from raildyn import post, references, samples, sensors


def frequency_responses(xis=(0.05, 0.1, 0.2, 0.4), lam=np.linspace(0.5, 1.5, 401)):
    """A1 / (delta_st w_a^2) against lambda for each damping ratio, from the linearised model."""
    curves = {}
    for xi in xis:
        p = samples.AbsorberParameters(xi=xi)
        lin = rd.linearize(samples.absorber(p))
        x = rd.frequency_response(lin, lam * p.f_main, np.array([1.0, 0.0]))[:, 0]
        curves[xi] = lam**2 * np.abs(x) * p.k1
    return lam, curves


def time_domain_point(xi=0.2, lam=1.0, duration=3.0):
    """Steady-state amplitude of the main-mass acceleration under F0 = 3200 N at lambda."""
    p = samples.AbsorberParameters(xi=xi)
    f = lam * p.f_main
    model = samples.absorber(p, force_amplitude=3200.0, force_frequency=f)
    r = rd.simulate(model, duration, [sensors.acceleration("main_cg", "z")], integrator={"method": "zhai", "step": 2e-5},
                    output_rate=2000.0)
    t = r.dataset["time"].values
    a = r.dataset["main_cg.acc_z"].values
    keep = t >= duration - 1.0
    return float(abs(post.fit_sinusoid(t[keep], a[keep], f)) / (3200.0 / p.k1 * (2 * np.pi * p.f_main) ** 2))


def main(out: Path, duration: float = 3.0) -> dict:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    lam, curves = frequency_responses()
    base = samples.AbsorberParameters()
    lp, lq = references.absorber_fixed_points(base.mu, base.gamma)
    fig, ax = plt.subplots(figsize=(8, 5), constrained_layout=True)
    for xi, y in curves.items():
        ax.plot(lam, y, label=f"raildyn, xi = {xi:g}")
        ax.plot(lam, references.absorber_response(lam, base.mu, base.gamma, xi), "k:", lw=0.8)
    for label, l in (("P", lp), ("Q", lq)):
        ax.plot(l, references.fixed_point_height(base.mu, l), "ko")
        ax.annotate(label, (l, references.fixed_point_height(base.mu, l)), textcoords="offset points", xytext=(5, 8))
    point = time_domain_point(duration=duration)
    ax.plot(1.0, point, "rs", label="Zhai time domain, xi = 0.2")
    ax.set(xlabel="lambda = f / f_a", ylabel="A1 / (delta_st w_a^2)", ylim=(0, 8),
           title="Seed 002 Fig. 5: equipment as absorber (mu 0.196, gamma 0.9144); dotted: eq. (5)")
    ax.legend()
    fig.savefig(out, dpi=110)
    plt.close(fig)
    return {"lambda_P": lp, "lambda_Q": lq, "time_domain_at_lambda_1": point, "figure": str(out)}


if __name__ == "__main__":
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--out", type=Path, default=Path("absorber_study.png"))
    print(main(parser.parse_args().out))
