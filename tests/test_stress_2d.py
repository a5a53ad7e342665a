"""The 2D stress of a periodic packing: YADE's routine, converted, against Eq. 2 from the contact forces."""
import numpy as np
import pytest
from yade import O

import scene
import twodisks as td
from params import ContactLaw
from test_packings import dense_packing


def eq2_stress():
    """Eq. 2: sigma = (1/A) sum over pairs of F_ij (x) r_ij, F on j from i, r from i to j (nearest image)."""
    h = np.array(O.cell.hSize)
    sigma = np.zeros((2, 2))
    for i in O.interactions:
        if not i.isReal:
            continue
        x1 = np.array(O.bodies[i.id1].state.pos)
        x2 = np.array(O.bodies[i.id2].state.pos) + h @ np.array(i.cellDist)
        force = np.array(i.phys.normalForce) + np.array(i.phys.shearForce)
        sigma += np.outer(force[:2], (x2 - x1)[:2])
    return sigma / (h[0, 0] * h[1, 1])


@pytest.mark.parametrize("law", [ContactLaw(), ContactLaw(cohesive=False, mur_over_a=0.005)])
def test_converted_yade_stress_is_the_virial_of_eq_2(law):
    dense_packing(law)
    td.steps(200)
    for b in O.bodies:  # freeze: the forces of the last step and the positions then are the same instant
        b.state.vel = b.state.vel * 0
        b.state.angVel = b.state.angVel * 0
    td.steps(1)
    expected = eq2_stress()
    assert np.trace(expected) > 0  # a compressed packing: positive (compressive) pressure
    assert np.array(scene.stress_2d()) == pytest.approx(expected, rel=1e-9, abs=1e-12)
    p = 0.5 * np.trace(expected)
    assert scene.yade_stress(p) * O.cell.hSize[2, 2] == pytest.approx(-p)
