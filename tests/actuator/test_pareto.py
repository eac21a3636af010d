"""Tests of the NSGA-II Pareto sizing (actuator/pareto.py)."""

from __future__ import annotations

import json

import numpy as np
import pytest

from actuator import pareto
from actuator.optimise import feasible
from actuator.params import get_design, load_corner_params
from actuator.sizing import constraint_margins
from scenarios.cli import main

PARAMS = load_corner_params()
SETTINGS = pareto.load_pareto_settings()


@pytest.fixture(scope="module")
def paper_front():
    return pareto.run_nsga2(PARAMS, 1, pop=200, generations=150, settings=SETTINGS)


def test_front_designs_meet_every_section_3_3_constraint_and_are_mutually_non_dominated(
        paper_front):
    r = paper_front
    assert len(r.X) >= 1
    assert np.all(feasible(r.outputs, PARAMS))
    assert all(np.all(m > 0) for m in constraint_margins(r.outputs, PARAMS).values())
    assert np.all(r.X[:, -1] == np.round(r.X[:, -1]))            # n_coils an integer
    F = r.F
    dominated = [(np.all(F <= F[i], axis=1) & np.any(F < F[i], axis=1)).any()
                 for i in range(len(F))]
    assert not any(dominated)
    # the objectives in the result are the sizing outputs of the reported designs
    again = pareto.sized_outputs(
        {k: r.X[:, j] for j, k in enumerate(("d_mc", "l_s", "tau_g", "D_rot", "L_rot",
                                             "n_coils"))}, PARAMS, SETTINGS)
    np.testing.assert_array_equal(np.column_stack([again[k] for k in r.keys]), F)


def test_same_seed_gives_the_same_front_bit_for_bit_whatever_ran_before(paper_front):
    np.random.seed(123)                                       # global state must not matter
    pareto.run_nsga2(PARAMS, 2, pop=40, generations=3, settings=SETTINGS)
    again = pareto.run_nsga2(PARAMS, 1, pop=200, generations=150, settings=SETTINGS)
    np.testing.assert_array_equal(again.X, paper_front.X)
    assert again.hypervolume == paper_front.hypervolume


def test_papers_objectives_have_one_pareto_design_at_a_vertex_of_section_3_3(paper_front):
    """Power, current and torque do not conflict inside Section 3.3: the front is one design
    where t_cont, V_gap and k_t are active and tau_g and n_coils are on their Table 1 lower
    bounds; another seed at a tenth of the budget refines onto the same design."""
    r = paper_front
    assert len(r.X) == 1 and r.refined
    m = constraint_margins(r.outputs, PARAMS)
    for name in ("t_cont", "V_gap", "k_t"):
        assert 0.0 < float(m[name][0]) < 1e-6, name
    for name in ("I_max", "T_c", "P_el", "R_m"):
        assert float(m[name][0]) > 0.3, name
    lower = [pareto.LOWER[j] for j in (2, 5)]
    np.testing.assert_allclose(r.X[0, [2, 5]], lower, rtol=1e-9)
    other = pareto.run_nsga2(PARAMS, 4, pop=100, generations=60, settings=SETTINGS)
    assert other.hypervolume_nsga2 < 0.95 * other.hypervolume      # NSGA-II alone is far off
    np.testing.assert_allclose(other.F, r.F, rtol=1e-6)
    assert other.hypervolume == pytest.approx(r.hypervolume, rel=1e-6)


def test_refined_designs_are_feasible_and_dominate_their_starts():
    for objectives in pareto.OBJECTIVE_SETS:
        r = pareto.run_nsga2(PARAMS, 5, objectives=objectives, pop=60, generations=10,
                             settings=SETTINGS, refine=False)
        keys = r.keys
        starts = r.X[pareto._spread_subset(pareto.normalise(r.F, keys, SETTINGS), 4)]
        moved = 0
        for x0 in starts:
            x = pareto.refine_design(x0, PARAMS, keys, SETTINGS)
            assert x[5] == x0[5]                                  # n_coils held
            o = pareto.sized_outputs(pareto.as_design_arrays(np.vstack([x0, x])), PARAMS,
                                     SETTINGS)
            assert all(np.all(v >= 0) for v in constraint_margins(o, PARAMS).values())
            f0, f = (np.array([o[k][i] for k in keys]) for i in (0, 1))
            assert np.all(f <= f0)
            moved += bool(np.any(f < f0 * (1 - 1e-3)))
        assert moved >= 2, objectives                            # it does move designs
        refined = pareto.refine_front(r.X, PARAMS, keys, SETTINGS)
        assert pareto.hypervolume(pareto._front(refined, PARAMS, keys, SETTINGS)[1], keys,
                                  SETTINGS) > r.hypervolume


def test_front_dominates_table_2a_on_the_papers_three_objectives(paper_front):
    """The paper's GA optimum (Table 2a: 487.5 W, 41.0 A, 0.433 N m in our framework) is not
    on the front of its own three objectives: NSGA-II finds designs better in all three."""
    out = pareto.sized_outputs(get_design("optimised"), PARAMS, SETTINGS)
    f = np.array([float(out[k]) for k in paper_front.keys])
    assert np.any(np.all(paper_front.F < f, axis=1))


def test_informed_front_hypervolume_agrees_within_2_percent_across_five_seeds():
    """Converged front: five seeds at pop 200, 300 generations (60,000 evaluations each,
    refined) give hypervolumes within 2 % of each other (1.28 % measured on 2026-12-24 with
    numpy 2.4.6, scipy 1.17.1, pymoo 0.6.2, numba 0.68.1).  At 150 generations the informed
    front was still climbing there: 3.4 % (1.392-1.440), where an earlier machine had met
    2 %; the same seed still gives the same front bit for bit on any one machine."""
    hv = np.array([pareto.run_nsga2(PARAMS, s, objectives="informed", pop=200,
                                    generations=300, settings=SETTINGS).hypervolume
                   for s in range(1, 6)])
    assert (hv.max() - hv.min()) / hv.mean() < 0.02, hv


def test_interrupt_keeps_the_front_of_the_last_finished_generation():
    seen = {}

    def stop(gen, X):
        seen[gen] = X.copy()
        if gen == 4:
            raise KeyboardInterrupt

    r = pareto.run_nsga2(PARAMS, 3, pop=60, generations=50, settings=SETTINGS, callback=stop)
    assert r.interrupted and r.generations == 4
    np.testing.assert_array_equal(np.sort(r.X, axis=0), np.sort(seen[4], axis=0))


def test_actuator_mass_of_table_2a_is_rotor_plus_stator_annulus_plus_piston():
    d = get_design("optimised")
    out = pareto.sized_outputs(d, PARAMS, SETTINGS)
    vol_rotor = np.pi / 4 * d.D_rot**2 * d.L_rot
    D_o = d.D_rot / SETTINGS.stator_split_ratio
    expect = (PARAMS.rho_rot * vol_rotor + PARAMS.rho_steel * np.pi / 4
              * (D_o**2 - d.D_rot**2) * d.L_rot + float(out["m_mc_kg"]))
    assert float(out["m_act_kg"]) == pytest.approx(expect, rel=1e-12)
    # a catalogue motor has no geometry: no mass
    assert np.isnan(pareto.sized_outputs(get_design("solution-a"), PARAMS, SETTINGS)["m_act_kg"])


def test_cli_nsga2_writes_pareto_csv_plots_and_json(tmp_path, capsys):
    out = tmp_path / "p"
    assert main(["optimise", "--method", "nsga2", "--seed", "1", "--pop", "40",
                 "--generations", "4", "--out", str(out), "--json", "--quiet"]) == 0
    rep = json.loads(capsys.readouterr().out)
    assert rep["objectives"] == ["P_el_W", "I_max_A", "T_c_Nm"]
    assert set(rep["reference_designs"]) == {"Table 2a", "GA optimum (seed 1)", "Solution A"}
    assert not rep["reference_designs"]["Solution A"]["feasible"]   # 12 V: V_gap violated
    lines = (out / "pareto.csv").read_text().splitlines()
    assert lines[0].startswith("d_mc_mm,l_s_mm,tau_g,D_rot_mm,L_rot_mm,n_coils,P_el_W,"
                               "I_max_A,T_c_Nm")
    assert len(lines) - 1 == rep["n_front"] >= 1
    for f in ("pareto.png", "hypervolume.png", "pareto.json"):
        assert (out / f).stat().st_size > 0


@pytest.mark.parametrize("old, new, key", [("de_CR: 0.5", "de_CR: 1.5", "de_CR"),
                                          ("refine_max_designs: 8", "refine_max_designs: 8.5",
                                           "refine_max_designs")])
def test_bad_pareto_settings_name_the_key(tmp_path, old, new, key):
    bad = tmp_path / "pareto.yaml"
    text = pareto.PARETO_FILE.read_text()
    assert old in text
    bad.write_text(text.replace(old, new))
    with pytest.raises(pareto.InputError, match=key):
        pareto.load_pareto_settings(bad)
