"""The verdict machinery (mesocontact.verdicts, the fits of mesocontact.study_analysis, the block
errors of mesocontact.study): known constants recovered from synthetic tables with noise, errors
that are as large as the scatter they claim, and "disagrees" where the data say so."""
import json
import math
import os

import numpy as np
import pytest

from mesocontact import study, study_analysis as sa, verdicts
from mesocontact.verdicts import Constant, verdict

RS = 0.085  # the split radius of the synthetic cells [m]


# ---- the one rule ----

@pytest.mark.parametrize("args, expected", [
    ((2.4, 0.1, 2.5), "agrees"),
    ((2.2, 0.1, 2.5), "disagrees"),
    ((2.69, 0.1, 2.5), "agrees"),
    ((2.71, 0.1, 2.5), "disagrees"),
    ((0.0002, 0.001, 0.0), "agrees"),       # a null test: an error above the value is the agreement
    ((1.0, 3.0, 2.5), "not constrained (error above the value)"),
    ((math.nan, 0.1, 2.5), "not measured"),
    ((0.9, 0.01, math.nan, "mean"), "no thesis value"),
    ((2.5, math.nan, 2.5), "no error estimate"),
    ((0.17, 0.01, 0.3, "upper"), "agrees"),
    ((0.35, 0.01, 0.3, "upper"), "disagrees"),
    ((0.88, 0.02, 0.9, "lower"), "agrees"),
    ((0.80, 0.02, 0.9, "lower"), "disagrees"),
    ((39.0, 1.0, 40.4, "constrained"), "agrees (constrained fit)"),
    ((30.0, 1.0, 40.4, "constrained"), "disagrees (constrained fit)"),
    ((-0.002, 0.0008, -1, "trend"), "agrees in trend"),
    ((-0.001, 0.0008, -1, "trend"), "not resolved (within 2 errors of 0)"),
    ((0.003, 0.0008, -1, "trend"), "disagrees in trend"),
    ((0.138, math.nan, 1, "trend"), "no error estimate"),
    ((-0.9, math.nan, -1, "rank"), "agrees in trend"),
    ((-0.3, math.nan, -1, "rank"), "disagrees in trend"),
    ((0.7, math.nan, -1, "rank"), "disagrees in trend"),
])
def test_the_one_rule(args, expected):
    assert verdict(*args) == expected


def test_the_rule_refuses_what_it_cannot_judge():
    with pytest.raises(ValueError, match="verdict kind must be one of"):
        verdict(1.0, 0.1, 1.0, "roughly")
    with pytest.raises(ValueError, match=r"thesis value is its sign, \+1 or -1, got 0.3"):
        verdict(0.5, 0.1, 0.3, "trend")
    with pytest.raises(ValueError, match="Constant kind must be one of"):
        Constant("s", "q", "eq", 1.0, 0.1, 1.0, "vague")


def test_the_thesis_quoted_uncertainty_adds_in_quadrature():
    # eq. 5.8's f0 = 1.44 +- 0.1 against a measured 1.29 +- 0.02: 0.15 apart is 7.5 measured errors,
    # but 1.47 combined ones (sqrt(0.02^2 + 0.1^2) = 0.102): two estimates that agree
    assert verdict(1.29, 0.02, 1.44, "point") == "disagrees"
    assert verdict(1.29, 0.02, 1.44, "point", 0.1) == "agrees"
    assert verdict(1.20, 0.02, 1.44, "point", 0.1) == "disagrees"  # 2.35 combined errors
    assert Constant("s", "f0", "eq. 5.8", 1.29, 0.02, 1.44, "point", thesis_error=0.1).verdict == "agrees"
    # bounds and trends ignore it; a bad one is refused
    assert verdict(0.80, 0.02, 0.9, "lower", 0.5) == "disagrees"
    with pytest.raises(ValueError, match="thesis_error must be a finite number >= 0"):
        verdict(1.0, 0.1, 1.0, "fit", -0.1)


def test_a_verdict_is_never_stored_only_computed(tmp_path):
    # fits.csv's verdict column is what the rule says of its numbers; reading recomputes it
    c = [Constant("s", "x", "eq. 1", 2.4, 0.1, 2.5, "fit", "n", True, "blocks"),
         Constant("s", "c", "eq. 2", 30.0, 1.0, 40.4, "constrained", "held", True, "fit"),
         Constant("s", "f0", "eq. 5.8", 1.29, 0.02, 1.44, "point", "", True, "blocks", 0.1)]
    p = str(tmp_path / "fits.csv")
    verdicts.write_csv(p, c)
    back = verdicts.read_csv(p)
    assert [b.verdict for b in back] == ["agrees", "disagrees (constrained fit)", "agrees"]
    assert [b.headline for b in back] == [True, True, True] and back[0].error_source == "blocks"
    assert back[2].thesis_error == 0.1
    table = verdicts.markdown(back)
    assert "| x | eq. 1 | 2.5 | 2.4 +- 0.1 (blocks) | fit | agrees | n |" in table
    assert "constrained | disagrees (constrained fit)" in table
    assert "| f0 | eq. 5.8 | 1.44 +- 0.1 | 1.29 +- 0.02 (blocks) | point | agrees |" in table


def test_the_readme_block_is_the_table_of_the_fits(tmp_path):
    d = tmp_path / "st"
    d.mkdir()
    verdicts.write_csv(str(d / "fits.csv"), [Constant("st", "x", "eq. 1", 2.4, 0.1, 2.5, headline=True),
                                             Constant("st", "y", "eq. 2", 1.0, 0.1, 2.0)])
    readme = tmp_path / "README.md"
    readme.write_text(f"intro\n{verdicts.BEGIN}\nold rows\n{verdicts.END}\nrest\n")
    assert verdicts.update_readme(str(readme), [str(d)])
    text = readme.read_text()
    assert "old rows" not in text and "| st | x | eq. 1 |" in text and "| st | y |" not in text  # headline rows only
    assert text.startswith("intro\n") and text.endswith(f"{verdicts.END}\nrest\n")
    assert not verdicts.update_readme(str(readme), [str(d)])  # unchanged the second time
    (tmp_path / "bare.md").write_text("no block\n")
    with pytest.raises(ValueError, match="has no results block"):
        verdicts.update_readme(str(tmp_path / "bare.md"), [str(d)])


# ---- combine and the block errors ----

def test_combine_weights_and_scales_by_the_scatter():
    m, e, n = verdicts.combine([1.0, 3.0], [1.0, 1.0])
    # chi^2 = 2 on one degree of freedom: the error 1/sqrt(2) scaled by sqrt(2)
    assert (m, n) == (2.0, 2) and e == pytest.approx(1.0)
    m, e, n = verdicts.combine([1.0, 1.1, np.nan], [0.1, 0.2, 0.1])
    assert n == 2 and m == pytest.approx((1.0 / 0.01 + 1.1 / 0.04) / (1 / 0.01 + 1 / 0.04))
    assert e == pytest.approx(1 / math.sqrt(1 / 0.01 + 1 / 0.04))  # consistent: not scaled
    with pytest.raises(ValueError, match="differ in shape"):
        verdicts.combine([1.0, 2.0], [0.1])


def test_block_errors_are_the_spread_of_independent_blocks():
    rng = np.random.default_rng(1)
    v = rng.normal(0.0, 1.0, size=(6, 400))  # 6 independent blocks of 400 quantities
    err, lag1 = study.block_errors(v)
    assert err == pytest.approx(np.std(v, axis=0, ddof=1) / math.sqrt(6))
    assert abs(lag1 + 1 / 6) < 0.05  # independent blocks: only the estimator's bias -1/n
    walk = np.cumsum(rng.normal(size=(6, 400)), axis=0)  # a drifting series: correlated blocks
    assert study.block_errors(walk)[1] > 0.2  # far from the independent -1/6 (the pooled estimate: +- 0.02)
    assert np.isnan(study.block_errors(np.array([[1.0], [2.0]]))[0][0])  # fewer than 3 blocks: no error
    assert [study.block_count(n) for n in (5, 6, 12, 20, 40)] == [0, 3, 3, 5, 6]
    with pytest.raises(ValueError, match="2-d array"):
        study.block_errors([1.0, 2.0, 3.0])


def test_a_line_with_errors_in_both_is_not_flattened_by_the_scatter_of_x():
    # x scattering as much as it ranges: least squares in y alone flattens the slope by the
    # reliability var(x)/(var(x) + sx^2) = 1/2; the errors-in-both line does not, and its error is honest
    rng = np.random.default_rng(3)
    pulls, ols = [], []
    for trial in range(300):
        xt = np.linspace(0.09, 0.13, 12)
        sx, sy = np.full(12, np.std(xt)), np.full(12, 0.002)
        x, y = xt + rng.normal(0, sx), 0.014 + 1.38 * xt + rng.normal(0, sy)
        slope, intercept, cov = verdicts.errors_in_both_line(x, y, sx, sy)
        pulls.append((slope - 1.38) / math.sqrt(cov[0, 0]))
        ols.append(np.polyfit(x, y, 1)[0])
    assert abs(np.median(ols) / 1.38 - 0.5) < 0.1  # the dilution, as the reliability says
    assert abs(np.median(pulls)) < 0.2 and 0.8 < np.std(np.clip(pulls, -6, 6)) < 1.3
    with pytest.raises(ValueError, match="at least 3 points"):
        verdicts.errors_in_both_line([1, 2], [1, 2], [1, 1], [1, 1])
    with pytest.raises(ValueError, match="must be > 0"):
        verdicts.errors_in_both_line([1, 2, 3], [1, 2, 3], [1, 0, 1], [1, 1, 1])


# ---- the fits on synthetic studies ----

def synthetic(tmp_path, analysis, table, local=None, local_blocks=None, swept=None):
    """A study folder of ``len(table['point'])`` points with the given table columns."""
    n = len(table["point"])
    pts = []
    for k in range(n):
        d = tmp_path / "points" / f"{k:02d}"
        d.mkdir(parents=True, exist_ok=True)
        (d / "setup.json").write_text(json.dumps({"geometry": {"split_radius": RS}}))
        for name, cells in (("local", local), ("local_blocks", local_blocks)):
            if cells is not None:
                c = cells(k)
                keys = list(c)
                np.savetxt(d / f"{name}.csv", np.column_stack([c[x] for x in keys]), delimiter=",",
                           header=",".join(keys), comments="")
        pts.append(str(d))
    t = {k: np.asarray(v, float) for k, v in table.items()}
    for key, v in (swept or {}).items():
        t[f"swept:{key}"] = np.asarray(v, float)
    return sa.StudyResults(name="synthetic", analysis=analysis, why="", table=t, folder=str(tmp_path), points=pts)


def ch2_table(rng, alpha, sigma=2e-4, heights=(0.018, 0.027, 0.036, 0.045, 0.053, 0.061)):
    H = np.asarray(heights)
    shift = RS * (H / RS) ** alpha  # eq. 2.2 at c = R_s^(-3/2) when alpha = 5/2
    n = H.size
    e = np.full(n, sigma)
    gamma = 0.5 + rng.normal(0, 0.03, n)
    beta = 2.5 + rng.normal(0, 0.1, n)
    wt = 0.3 * H + 0.002 + rng.normal(0, 3e-4, n)
    return {"point": np.arange(n), "surface_height": H, "centre_top": RS - shift + rng.normal(0, sigma, n),
            "centre_top_block_err": e, "width_top": wt, "width_top_block_err": np.full(n, 3e-4),
            "gamma": gamma, "gamma_err": np.full(n, 0.005), "gamma_block_err": np.full(n, 0.03),
            "beta_centre": beta, "beta_centre_err": np.full(n, 0.02), "beta_centre_block_err": np.full(n, 0.1),
            "w_top": wt, "w_top_block_err": np.full(n, 3e-4)}


def rows(consts):
    return {c.quantity: c for c in consts}


def test_the_filling_height_fit_recovers_eq_2_2_and_its_errors_are_honest(tmp_path):
    rng = np.random.default_rng(7)
    pulls = []
    for trial in range(200):
        r = synthetic(tmp_path, "filling_height", ch2_table(rng, 2.5))
        c = rows(sa.fit_filling_height(r))
        ex = c["surface_exponent (H = 18-61 mm)"]
        pulls.append((ex.measured - 2.5) / ex.error)
        assert ex.error_source == "blocks" and ex.headline
    pulls = np.asarray(pulls)
    # the exponent's error is what its scatter over 200 noisy tables is (within the statistics of 200)
    assert abs(np.mean(pulls)) < 0.25 and 0.8 < np.std(pulls) < 1.25
    assert np.mean(np.abs(pulls) <= 2) > 0.9  # "agrees" for about 95% of tables of the true law
    c = rows(sa.fit_filling_height(synthetic(tmp_path, "filling_height", ch2_table(rng, 2.5))))
    assert c["surface law amplitude c at alpha = 5/2 [m^-1.5]"].kind == "constrained"
    assert c["surface law amplitude c at alpha = 5/2 [m^-1.5]"].thesis == pytest.approx(RS ** -1.5)
    assert c["width_exponent_gamma"].kind == "mean" and abs(c["width_exponent_gamma"].measured - 0.5) < 0.06
    assert c["w_top_at_H_0.0365"].measured == pytest.approx(0.3 * 0.0365 + 0.002, abs=1e-3)
    # the former range is fitted on its own, beside the whole range
    assert "surface_exponent (H = 18-36 mm)" in c


def test_the_filling_height_fit_says_disagrees_for_another_law(tmp_path):
    rng = np.random.default_rng(8)
    c = rows(sa.fit_filling_height(synthetic(tmp_path, "filling_height", ch2_table(rng, 1.35))))
    ex = c["surface_exponent (H = 18-61 mm)"]
    assert ex.measured == pytest.approx(1.35, abs=0.1) and ex.verdict == "disagrees"
    # the amplitude with the exponent held at 5/2 cannot rescue it
    assert c["surface law amplitude c at alpha = 5/2 [m^-1.5]"].verdict == "disagrees (constrained fit)"


def test_the_friction_fit_recovers_the_saturation_scale(tmp_path):
    rng = np.random.default_rng(9)
    mp = np.array([0.0, 0.01, 0.03, 0.1, 0.3, 0.6, 1.0])
    n = mp.size
    for mc_true, expected in ((0.15, "agrees"), (0.8, "disagrees")):
        mu = 0.42 - (0.42 - 0.14) * np.exp(-mp / mc_true) + rng.normal(0, 0.003, n)
        t = {"point": np.arange(n), "mu_global": mu, "mu_global_block_err": np.full(n, 0.003),
             "F_v_band": 1.3 - 0.2 * mp, "F_dev_band": 0.1 + 0.05 * mp, "strong_share_deviatoric": np.full(n, 0.92),
             "strong_share_deviatoric_block_err": np.full(n, 0.02)}
        c = rows(sa.fit_friction(synthetic(tmp_path, "friction", t, swept={"law.mu": mp})))
        m = c["friction saturation scale m_c"]
        assert abs(m.measured - mc_true) < 3 * m.error + 1e-9 and m.verdict == expected
        assert c["mu at mu_p = 0"].verdict == "agrees in trend"
        assert c["F_v against mu_p (rank correlation)"].verdict == "agrees in trend"
        assert c["F_dev against mu_p (rank correlation)"].verdict == "agrees in trend"
        assert c["strong share of the deviatoric stress"].verdict == "agrees"


def test_the_cohesion_fit_tells_independence_from_a_trend(tmp_path):
    rng = np.random.default_rng(10)
    bo = np.array([0.0, 0.2, 0.4, 0.8, 1.5, 3.0])
    n = bo.size
    for slope, expected in ((0.0, "agrees"), (-0.004, "disagrees")):
        rc = 0.08 + slope * np.minimum(bo, 1) - 0.004 * (bo > 1) + rng.normal(0, 2e-4, n)
        t = {"point": np.arange(n), "bond_number": bo, "centre_top": rc, "centre_top_block_err": np.full(n, 2e-4),
             "width_top": 0.011 + 0.003 * (bo > 1), "width_top_block_err": np.full(n, 2e-4),
             "tail_f0": 1.44 + rng.normal(0, 0.05, n), "tail_f0_block_err": np.full(n, 0.05),
             "tail_alpha": 1.6 + rng.normal(0, 0.05, n), "tail_alpha_block_err": np.full(n, 0.05),
             "mean_force_band": np.full(n, 1e-3), "mean_force_band_block_err": np.full(n, 1e-5),
             "mean_force_eq_5_7": np.full(n, 1e-3), "mean_force_eq_5_7_block_err": np.full(n, 1e-5),
             "beta_centre": np.full(n, 2.5), "beta_centre_err": np.full(n, 0.1), "gamma": np.full(n, 0.5),
             "gamma_err": np.full(n, 0.02), "w_top": np.full(n, 0.012), "w_top_err": np.full(n, 1e-4)}
        c = rows(sa.fit_cohesion(synthetic(tmp_path, "cohesion", t)))
        assert c["d R_c(top)/d Bo over Bo < 1 [m]"].verdict == expected
        assert c["R_c(top), Bo > 1 minus Bo < 1 [m]"].verdict == "agrees in trend"
        assert c["W(top), Bo > 1 minus Bo < 1 [m]"].verdict == "agrees in trend"
        assert c["tail_f0"].verdict == "agrees" and c["tail_alpha"].verdict == "agrees"
        assert c["<f> / eq. 5.7"].measured == pytest.approx(1.0) and c["<f> / eq. 5.7"].verdict == "agrees"


def test_the_signed_force_rows_tell_a_straight_line_from_a_bend(tmp_path):
    # fig. 5.9: <f+>(p) straight below Bo = 1 and bent above; fig. 5.10: attractive contacts rise with Bo
    rng = np.random.default_rng(12)
    bo = np.array([0.0, 0.4, 0.8, 2.0, 3.0, 3.7])
    p = np.linspace(30.0, 240.0, 8)
    bend_true = np.array([0.0, 0.0, 0.0, -0.5, -0.5, -0.5])  # c2 (p_max - p_min)/(slope at the mean p)
    sd = 2e-6
    for k in range(bo.size):
        d = tmp_path / "points" / f"{k:02d}"
        d.mkdir(parents=True, exist_ok=True)
        b1 = 5e-6  # [N/Pa]
        c2 = bend_true[k] * b1 / np.ptp(p)
        c1 = b1 - 2 * c2 * p.mean()  # the slope at the mean pressure is b1
        f = c1 * p + c2 * p ** 2 + rng.normal(0, sd, p.size)
        neg = np.full(p.size, 0.03 + 0.1 * bo[k])
        cols = {"pressure": p, "mean_positive": f, "mean_negative": -0.1 * f, "fraction_positive": 1 - neg,
                "fraction_negative": neg}
        np.savetxt(d / "force_pressure.csv", np.column_stack(list(cols.values())), delimiter=",",
                   header=",".join(cols), comments="")
    n = bo.size
    r = synthetic(tmp_path, "cohesion", {"point": np.arange(n), "bond_number": bo})
    got = [sa._curvature(p, r.point_csv(k, "force_pressure")["mean_positive"])[0] for k in range(n)]
    assert np.allclose(got, bend_true, atol=0.06)  # the bend's definition, recovered
    c = rows(sa._signed_forces(r, bo < 1))
    assert c["bend of <f+>(p) over Bo < 1"].verdict == "agrees"
    assert abs(c["bend of <f+>(p) over Bo < 1"].measured) < 2 * c["bend of <f+>(p) over Bo < 1"].error
    assert c["magnitude of the bend of <f+>(p) over Bo > 1"].verdict == "agrees in trend"
    assert c["magnitude of the bend of <f+>(p) over Bo > 1"].measured == pytest.approx(0.5, abs=0.06)
    assert c["d(d<f+>/dp)/d Bo over Bo < 1 [N/Pa]"].verdict == "agrees"
    assert c["fraction of attractive contacts in the band against Bo (rank correlation)"].measured == pytest.approx(1.0)
    # a straight line everywhere: the bend above Bo = 1 is not resolved, never "agrees"
    for k in range(n):
        f = r.point_csv(k, "force_pressure")
        np.savetxt(tmp_path / "points" / f"{k:02d}" / "force_pressure.csv",
                   np.column_stack([f["pressure"], 5e-6 * p + rng.normal(0, sd, p.size), f["mean_negative"],
                                    f["fraction_positive"], f["fraction_negative"]]), delimiter=",",
                   header="pressure,mean_positive,mean_negative,fraction_positive,fraction_negative", comments="")
    r = synthetic(tmp_path, "cohesion", {"point": np.arange(n), "bond_number": bo})
    assert rows(sa._signed_forces(r, bo < 1))["magnitude of the bend of <f+>(p) over Bo > 1"].verdict.startswith("not resolved")


def test_the_rheology_fit_recovers_eq_6_12_and_6_15_with_block_errors(tmp_path):
    rng = np.random.default_rng(11)

    def cells(k, block=None, n=300):
        ps = 10 ** rng.uniform(-4, -1.2, n)
        c = {"r": np.zeros(n), "z": np.zeros(n), "mu": 0.172 - (ps / 10.08) ** 0.54 + rng.normal(0, 0.004, n),
             "p_star": ps, "inertial_number": np.full(n, 1e-3), "nu": 0.642 + ps / 0.48 + rng.normal(0, 1e-3, n),
             "F_v": np.full(n, 1.3), "F_dev": 0.1 + rng.normal(0, 0.01, n), "pressure": np.ones(n),
             "shear_rate": np.ones(n)}
        if block is not None:
            c = {"block": np.repeat(np.arange(5), n // 5), **c}
        return c

    n = 5
    t = {"point": np.arange(n), "kappa": np.array([1e-4, 3e-4, 1e-3, 3e-3, 1e-2]),
         "mu_global": np.array([0.17, 0.165, 0.155, 0.14, 0.12]), "mu_global_block_err": np.full(n, 0.003)}
    r = synthetic(tmp_path, "rheology", t, local=cells, local_blocks=lambda k: cells(k, block=True),
                  swept={"geometry.rotation_rate": np.full(n, 0.314)})
    c = rows(sa.fit_rheology(r))
    for key, true in (("mu0", 0.172), ("beta1", 0.54), ("nu_c", 0.642), ("a_star", 0.48)):
        assert c[key].error_source == "blocks"
        assert abs(c[key].measured - true) < 3 * c[key].error, (key, c[key])
        assert c[key].verdict == "agrees"
    assert c["mu_global against kappa (rank correlation)"].verdict == "agrees in trend"


def test_the_quasi_static_points_are_the_kappa_line_and_slower(tmp_path):
    # the kappa line at Omega 0.314 rad/s, one point slower, two faster (the rate line)
    om = np.array([0.314, 0.314, 0.0628, 0.314, 3.14, 1.57, 0.314])
    r = synthetic(tmp_path, "rheology", {"point": np.arange(om.size)}, swept={"geometry.rotation_rate": om})
    assert sa._quasi_static(r) == [0, 1, 2, 3, 6]


def test_a_quasi_static_point_has_enduring_contacts(tmp_path):
    # I^2/p* = 0.04, 0.9, 3.4, NaN (not measured: kept), 37
    t = {"point": np.arange(5), "inertial_number_band": np.array([0.012, 0.0095, 0.0108, np.nan, 0.0111]),
         "p_star_band": np.array([3.4e-3, 1e-4, 3.45e-5, 1e-3, 3.35e-6])}
    r = synthetic(tmp_path, "rheology", t)
    assert sa._enduring(r, range(5)) == [0, 1, 3]


def test_pooled_blocks_are_the_ones_every_point_has():
    # a point measured over six blocks beside points of five: its sixth block is not a pooled block
    cells = {"point": np.r_[np.zeros(50), np.ones(60)], "block": np.r_[np.repeat(np.arange(5), 10),
                                                                      np.repeat(np.arange(6), 10)]}
    assert list(sa._common_blocks(cells)) == [0, 1, 2, 3, 4]
    assert list(sa._common_blocks({})) == []


def test_the_project_readme_shows_the_studies_fits_by_the_one_rule():
    # one source of verdicts: the README's results table is what the committed fits.csv say, by the rule
    root = os.path.join(os.path.dirname(__file__), "..", "..")
    files = sorted(os.path.join(root, "studies", f) for f in os.listdir(os.path.join(root, "studies"))
                   if f.endswith(".toml"))
    folders, causes = study.results_sources(files)
    with open(os.path.join(root, "README.md")) as f:
        readme = f.read()
    assert verdicts.results_table(folders, causes) in readme
    for folder in folders:  # and every fits.csv verdict is the rule's (read_csv recomputes them)
        import csv

        with open(os.path.join(folder, "fits.csv")) as f:
            stored = [row["verdict"] for row in csv.DictReader(f)]
        assert stored == [c.verdict for c in verdicts.read_csv(os.path.join(folder, "fits.csv"))]


def test_attribution_names_the_choice_that_moves_a_constant(tmp_path):
    # four points: the base, two more seeds, and a wedge that brings W_top from 14 mm to the thesis's 11.7
    n = 4
    w = np.array([0.0140, 0.0141, 0.0139, 0.0118])
    t = {"point": np.arange(n), "surface_height": np.full(n, 0.0365), "w_top": w, "w_top_block_err": np.full(n, 3e-4),
         "gamma": np.full(n, 0.50), "gamma_block_err": np.full(n, 0.03), "p_star_band": np.full(n, 3e-3),
         "F_dev_band": np.full(n, 0.1), "mu_band": np.full(n, 0.15), "mu_band_block_err": np.full(n, 0.003)}
    r = synthetic(tmp_path / "attribution", "attribution", t,
                  swept={"seed": [1, 2, 3, 1], "geometry.wedge_angle": [0.2618, 0.2618, 0.2618, 0.5236]})
    consts = sa.fit_attribution(r)
    assert sa._choices(r) == ["base", "seed = 2", "seed = 3", "wedge = 30 deg"]
    c = {x.quantity: x for x in consts}
    assert c["W_top [m] [base]"].verdict == "disagrees" and c["W_top [m] [wedge = 30 deg]"].verdict == "agrees"
    matrix = sa.attribution_matrix(r, consts)
    row = next(line for line in matrix.splitlines() if line.startswith("| W_top [m] |"))
    assert "(agrees), -5.2 sigma ->" in row and "+0.2 sigma ->" not in row and row.rstrip(" |").endswith("0.0001")  # the seeds' spread
    verdicts.write_csv(str(tmp_path / "attribution" / "fits.csv"), consts)
    cause = sa.attribution_causes([str(tmp_path / "attribution")])
    text = cause(Constant("ch2", "w_top_at_H_0.0365", "Table 5.1", 0.0146, 0.0005, 0.0117, headline=True))
    assert "base 0.014 +- 0.0003 (disagrees)" in text and "wedge = 30 deg: 0.0118 +- 0.0003 (-5.2 sigma, agrees)" in text
    assert "seed spread 0.0001" in text
    assert cause(Constant("ch6", "b_nu_I", "eq. 6.18", -0.3, 0.01, -0.9)) == "not measured"
