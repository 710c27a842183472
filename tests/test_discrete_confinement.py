"""scripts/discrete_confinement.py: the superhelix's Odijk confinement for the simulated
(discrete) chain against the continuum law (docs/domains-history.md, finding 24)."""

from __future__ import annotations

import pytest
from _load import load_script


@pytest.fixture(scope="module")
def dc():
    return load_script("discrete_confinement")


def test_continuum_limit_is_burkhardts_law(dc):
    """Segments short against the deflection length: the discrete chain's confinement free
    energy tends to Burkhardt's 1.1036 kT / (A^(1/3) h^(2/3)) (J. Phys. A 30, L167 (1997)),
    and the excess falls as b shrinks."""
    A = dc.KB / dc.KT
    r_coarse = dc.discrete(5.0, 1.5, A) / dc.continuum(5.0, A)
    r_fine = dc.discrete(5.0, 0.75, A, n=160) / dc.continuum(5.0, A)
    assert r_fine == pytest.approx(1.0, abs=0.004)
    assert abs(r_fine - 1.0) < abs(r_coarse - 1.0)


def test_grid_extrapolation_converges(dc):
    """The 1/n extrapolation removes the hard walls' grid error: from 70 and 100 points
    it agrees with that from 100 and 130 to 1e-3."""
    A = dc.KB / dc.KT
    assert dc.discrete(2.0, 3.0, A, n=70) == pytest.approx(dc.discrete(2.0, 3.0, A, n=100),
                                                           rel=1e-3)


def test_simulated_chain_confinement_hardly_depends_on_force(dc):
    """At b = 3 nm the discrete chain pays 1.2% more than the continuum at the 2 pN gap
    (1.1 nm) and 0.85% more at the 0.4 pN one (3.45 nm): a 0.3% difference, 30 times too
    small for the low-force plateau (finding 24)."""
    A = dc.KB / dc.KT
    r2 = dc.discrete(1.1, 3.0, A) / dc.continuum(1.1, A)
    r04 = dc.discrete(3.45, 3.0, A) / dc.continuum(3.45, A)
    assert 1.0 < r04 < r2 < 1.02
    assert r2 - r04 < 0.006


def test_refusals(dc):
    with pytest.raises(ValueError, match="n >= 10"):
        dc.discrete_on_grid(1.0, 3.0, 50.0, n=5)
    with pytest.raises(ValueError, match="grid too coarse"):
        dc.discrete_on_grid(50.0, 0.75, 50.0, n=20)
