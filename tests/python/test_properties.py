"""Property-based tests (hypothesis) of the Python API: random valid laws, pairs and impact
velocities give finite, physical results; random invalid ones give ValueError, never a crash,
a hang or NaN. Bounded: a fixed number of examples, no deadline (CI machines are slow)."""
import math

import numpy as np
import pytest

hypothesis = pytest.importorskip("hypothesis")
from hypothesis import given, settings, strategies as st  # noqa: E402

import mesocontact as mc  # noqa: E402
from mesocontact import analytics as an  # noqa: E402

SETTINGS = settings(max_examples=150, deadline=None, derandomize=True)

k1s = st.floats(10.0, 1e3)
ratios = st.floats(1.1, 100.0)        # kp / k1
betas = st.floats(0.0, 10.0)          # kc / k1
phis = st.floats(0.01, 0.9)
radii = st.floats(1e-4, 1e-2)
densities = st.floats(500.0, 1e4)
chis = st.floats(1e-6, 1e3)


@SETTINGS
@given(k1s, ratios, betas, phis, st.sampled_from(["linear", "sqrt"]), radii, densities, chis)
def test_valid_collisions_are_physical(k1, ratio, beta, phi, interp, a, rho, chi):
    law = mc.Luding(k1=k1, kp=ratio * k1, kc=beta * k1, phi_f=phi, interpolation=interp)
    pair = mc.Pair(radius=a, density=rho)
    r = mc.collide(law, pair, chi * law.v_p(pair), method="exact")
    for x in (r.e, r.e_n, r.e_i, r.e_o, r.delta_max, r.contact_time):
        assert math.isfinite(x)
    # without non-contact adhesion the pair cannot leave faster than it came: energy is never created
    assert 0.0 <= r.e <= 1.0 + 1e-12 and 0.0 <= r.e_n <= 1.0 + 1e-12
    assert r.delta_max > 0
    if r.stuck:
        assert r.e == 0.0
    closed = float(an.restitution(law.eta, law.beta, chi, interpolation=interp))
    assert math.isfinite(closed) and 0.0 <= closed <= 1.0 + 1e-12


@settings(max_examples=25, deadline=None, derandomize=True)
@given(k1s, ratios, betas, phis, radii, densities, st.floats(1e-3, 1e2))
def test_cvode_agrees_with_the_exact_method(k1, ratio, beta, phi, a, rho, chi):
    law = mc.Luding(k1=k1, kp=ratio * k1, kc=beta * k1, phi_f=phi)
    pair = mc.Pair(radius=a, density=rho)
    v = chi * law.v_p(pair)
    ex, cv = mc.collide(law, pair, v, method="exact"), mc.collide(law, pair, v, method="cvode")
    assert ex.stuck == cv.stuck or abs(ex.e_n) < 1e-4  # near the sticking limit either answer is fair
    assert abs(ex.e - cv.e) < 1e-6 or ex.stuck != cv.stuck


@SETTINGS
@given(st.one_of(st.floats(-1e3, 1e3), st.sampled_from([0.0, math.nan, math.inf, -math.inf])), ratios, betas, phis,
       radii, densities, st.one_of(st.floats(-10.0, 10.0), st.sampled_from([0.0, math.nan, math.inf, 1e-300])))
def test_invalid_input_is_a_value_error(k1, ratio, beta, phi, a, rho, v):
    # a non-positive or non-finite stiffness or impact velocity: ValueError, never a crash or NaN
    bad_law = not (math.isfinite(k1) and k1 > 0)
    bad_v = not (math.isfinite(v) and v > 0)
    try:
        law = mc.Luding(k1=k1, kp=ratio * abs(k1) if math.isfinite(k1) else 1.0, kc=beta * 10, phi_f=phi)
    except ValueError:
        assert bad_law
        return
    assert not bad_law
    pair = mc.Pair(radius=a, density=rho)
    try:
        r = mc.collide(law, pair, v, method="exact")
    except ValueError:
        assert bad_v or v < 1e-14 * law.v_p(pair) or v < 1e-150
        return
    assert not bad_v and math.isfinite(r.e)


@SETTINGS
@given(st.floats(0.1, 1000.0), st.floats(0.0, 100.0), st.floats(1e-4, 1e2))
def test_closed_forms_are_finite_or_nan_with_their_predicate(eta, beta, chi):
    e = an.restitution(eta, beta, chi)
    assert math.isfinite(e) and 0 <= e <= 1
    c1 = an.chi_c1(eta, beta)
    assert math.isfinite(c1) == bool(an.has_chi_c(eta, beta))
    d = an.stick_overlap(eta, beta, chi)
    assert math.isfinite(d) == bool(an.sticks(eta, beta, chi))
