"""The per-atom error checks of the pair computes on several ranks are settled without a wait of
their own (cpp-shim/dmp_shim.cpp, check_outcome_deferred): the ranks agree after LAMMPS'
reverse communication, in the post_force of the internal fix DMP_CHECKS, or at the setup of a
run. These decks exercise every place a force evaluation can happen — a run, `run 0`, a
minimization, a rerun — on 2 ranks, without an error (no rank may wait for a settlement the
other never starts) and with one found mid-way (it must end the run with the atom named, before
the next step is integrated or printed). The error cases on 2 ranks of tests/bad_input/*-np2
cover the run's setup and its steps.
"""
import unittest

from tests import lmptest

BOX = """
dimension 3
atom_style sph
boundary p p p
lattice sc 1.0
region box block 0 6 0 6 0 6
create_box 2 box
create_atoms 1 box
set type 1 type/fraction 2 0.3 8811
mass * 1.0
set group all sph/rho 1.0
set group all sph/e 1.0
set group all sph/cv 1.0
displace_atoms all random 0.05 0.05 0.05 12345 units box
velocity all create 0.002 4928459 dist gaussian loop geom
pair_style hybrid/overlay sph/taitwater sph/heatgasliquid liquid 1 0.1 1.0 1.0 1.0 gas 2 0.05
pair_coeff * * sph/taitwater 1.0 3.0 0.5 1.3
pair_coeff * * sph/heatgasliquid 1.3
viscosity arrhenius 0.01 1.0 type 1
fix 1 all sph
timestep 0.001
thermo 5
"""


class DeferredChecks(unittest.TestCase):
    def run_ok(self, body, label, np=2):
        r = lmptest.run(BOX + body, np=np, cwd=lmptest.workdir("deferred-" + label))
        self.assertEqual(r.rc, 0, f"{label}: {r.errors() or r.output[-2000:]}")
        return r

    def test_every_kind_of_force_evaluation_on_two_ranks(self):
        """run 0, a run, a minimization and a rerun of a dump all end normally, and the run's
        thermo is the one of 1 rank (the deferred checks change nothing else)."""
        body = "dump d all custom 5 d.dump id type x y z\nrun 0\nrun 20\nundump d\nminimize 0.0 1e-8 20 100\n"
        two = self.run_ok(body, "all-np2")
        one = self.run_ok(body, "all-np1", np=1)
        a, b = two.thermo(), one.thermo()
        self.assertEqual(len(a), len(b))
        for ra, rb in zip(a, b):
            for x, y in zip(ra, rb):
                self.assertLessEqual(abs(x - y), 1e-9 * max(1.0, abs(y)), f"np 2 {ra} vs np 1 {rb}")
        self.run_ok("run 10\nwrite_dump all custom r.dump id type x y z vx vy vz\n"
                    "rerun r.dump dump x y z vx vy vz\n", "rerun-np2")

    def test_an_error_mid_run_ends_it_before_the_next_step(self):
        """Atom 50's energy is made negative between two runs: the second run's setup names it,
        from whichever rank owns it, and no thermo line beyond the first run's is printed."""
        body = "run 10\nset atom 50 sph/e -5.0\nrun 10\n"
        r = lmptest.run(BOX + body, np=2, cwd=lmptest.workdir("deferred-error-np2"))
        self.assertNotEqual(r.rc, 0)
        errors = "\n".join(r.errors())
        self.assertRegex(errors, r"ERROR: pair_style sph/(taitwater|heatgasliquid): atom 50 .*\(found on proc [01]\)")
        steps = [row[0] for row in r.thermo()]
        self.assertEqual(max(steps), 10, f"thermo after the error: {steps}")

    def test_an_error_in_a_minimization_is_reported(self):
        r = lmptest.run(BOX + "set atom 50 sph/e -5.0\nminimize 0.0 1e-8 20 100\n", np=2,
                        cwd=lmptest.workdir("deferred-min-np2"))
        self.assertNotEqual(r.rc, 0)
        self.assertRegex("\n".join(r.errors()), r"ERROR: pair_style sph/\w+: atom 50 .*\(found on proc [01]\)")


if __name__ == "__main__":
    unittest.main()
