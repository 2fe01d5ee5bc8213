"""Plot of the contact-temperature test of pair_style sph/heatgasliquid (two media in contact,
tests/heatgasliquid/contact.lmp; the test is tests/test_heatgasliquid.py, ContactTemperature).

Left: the contact temperature, extrapolated to the interface from the liquid side and from the
gas side, against time, for the arithmetic and the harmonic mean at three resolutions, with the
analytic T_c = (eps_l T_l + eps_g T_g)/(eps_l + eps_g). Right: the temperature profile at the
last time against the analytic erf solution of two semi-infinite media.

Usage (from the repository root, after cargo build --release):
    /usr/bin/python3 tests/plot_contact_temperature.py [output.png]
Default output: target/plots/contact_temperature.png. Needs python3-matplotlib (tools/setup.sh).
"""
import os
import sys

# run as a script: the repository root on the path, for the package imports below
sys.path.insert(0, os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
import matplotlib  # noqa: E402

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

from tests import lmptest  # noqa: E402
from tests.test_heatgasliquid import CONTACT, RESOLUTIONS, contact_analysis, contact_exact, contact_reference, run_contact  # noqa: E402,E501


def main():
    out = sys.argv[1] if len(sys.argv) > 1 else os.path.join(lmptest.TARGET, "plots", "contact_temperature.png")
    os.makedirs(os.path.dirname(os.path.abspath(out)), exist_ok=True)
    tc, _, _ = contact_reference()
    colours = {"arithmetic": "tab:red", "harmonic": "tab:blue"}
    styles = dict(zip(RESOLUTIONS, (":", "--", "-")))
    fig, (ax, bx) = plt.subplots(1, 2, figsize=(12, 4.8))
    profiles = {}
    for mean in ("arithmetic", "harmonic"):
        for n in RESOLUTIONS:
            run = run_contact(n, mean, nout=16)
            if run.rc != 0:
                sys.exit(f"contact.lmp N={n} mean={mean} failed:\n{run.output[-2000:]}")
            snaps = contact_analysis(run, n)
            t = [s["t"] for s in snaps]
            ax.plot(t, [s["tc_g"] for s in snaps], styles[n], color=colours[mean],
                    label=f"{mean}, N = {n}, gas side")
            ax.plot(t, [s["tc_l"] for s in snaps], styles[n], color=colours[mean], alpha=0.45,
                    label=f"{mean}, N = {n}, liquid side")
            profiles[(mean, n)] = snaps[-1]
    ax.axhline(tc, color="k", lw=1.2, label=f"analytic T_c = {tc:.4f}")
    ax.set_ylim(1.7, 2.0)  # (N = 20, harmonic, gas side starts at 1.46: 1 dx of diffusion)
    ax.set_xlabel("t")
    ax.set_ylabel("contact temperature (extrapolated to x = 0)")
    ax.set_title("Contact temperature: liquid (kappa 1, eps 1) | gas (kappa 0.1, eps 0.2)")
    ax.legend(fontsize=7, ncol=2)
    n = RESOLUTIONS[0]
    last = profiles[("harmonic", n)]
    xs = [i / 400.0 - 0.5 for i in range(401)]
    bx.plot(xs, [contact_exact(x, last["t"]) for x in xs], "k-", lw=1.2, label="analytic (erf)")
    for mean in ("arithmetic", "harmonic"):
        s = profiles[(mean, n)]
        bx.plot(s["x"], s["T"], "o", ms=3.5, color=colours[mean], label=f"{mean}, N = {n}")
    bx.axvline(0.0, color="grey", lw=0.8)
    bx.set_xlim(-0.5, 0.5)
    bx.set_xlabel("x (liquid x < 0, gas x > 0)")
    bx.set_ylabel("T (layer mean)")
    bx.set_title(f"Profile at t = {last['t']:.3g} (T_l = {CONTACT['Tl']:g}, T_g = {CONTACT['Tg']:g})")
    bx.legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(out, dpi=130)
    print(out)


if __name__ == "__main__":
    main()
