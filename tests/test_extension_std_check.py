"""The extension's thermal spread of the domains model against the reference Monte Carlo
(scripts/extension_std_check.py; docs/models.md, "Validation"): a quantity no constant
was fitted to.  Reference data: docs/data (the project's own simulation,
docs/data/run_reference.sh)."""

from __future__ import annotations

import pytest
from _load import ROOT, load_script

DATA = ROOT / "docs" / "data"


@pytest.mark.skipif(not (DATA / "F2_L750_points.csv").exists(), reason="needs docs/data")
def test_domains_extension_spread_matches_the_simulation_in_every_regime():
    mod = load_script("extension_std_check")
    every = []
    for f in sorted(DATA.glob("F*_L*_points.csv")):
        rows = mod.condition_rows(f)
        assert rows, f.name
        every += rows
        s = mod.summarise(rows)
        # before buckling the spread is the stretched chain's, kT d<z>/dF (2-6% above
        # the simulation's on the 2026-12-25 data: the walls' boundary layers are not in
        # the model); across the transition it is mostly the two states' separation
        # (P(buckled) and the jump); after it the superhelix's length fluctuations
        assert abs(s["before buckling"]["mean_rel"]) < 0.07, (f.name, s)
        assert abs(s["transition"]["mean_rel"]) < 0.08, (f.name, s)
        assert abs(s["after buckling"]["mean_rel"]) < 0.10, (f.name, s)
    total = mod.summarise(every)
    assert total["before buckling"]["points"] >= 50
    assert all(r["std_model_nm"] > 0 for r in every)
    assert 0.0 < total["before buckling"]["mean_rel"] < 0.05  # the model's is a little larger
    assert total["before buckling"]["max_abs_rel"] < 0.12
    assert abs(total["transition"]["mean_rel"]) < 0.03
    assert abs(total["after buckling"]["mean_rel"]) < 0.03
