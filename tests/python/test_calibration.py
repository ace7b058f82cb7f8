"""Calibration round trip: recover known parameters from synthetic noisy data."""
import numpy as np
import pytest

import mesocontact as mc


@pytest.mark.parametrize("seed", [1, 2])
def test_recovers_kc_and_phi_f(seed, pair):
    truth = mc.Luding(k1=1e2, kp=5e2, kc=30.0, phi_f=0.04)
    rng = np.random.default_rng(seed)
    v = np.geomspace(0.02, 3.0, 60) * truth.v_p(pair)
    sigma = 0.005
    e = mc.sweep(truth, pair, v, method="exact").e + rng.normal(0, sigma, v.size)
    start = mc.Luding(k1=1e2, kp=5e2, kc=10.0, phi_f=0.1)
    fit = mc.calibrate(v, e, start, pair, free=("kc", "phi_f"), bounds={"kc": (0.0, 200.0), "phi_f": (1e-3, 1.0)},
                       sigma=sigma, absolute_sigma=True)
    assert fit.success
    for name, true in (("kc", 30.0), ("phi_f", 0.04)):
        assert abs(fit.parameters[name] - true) < 4 * fit.stderr[name], (name, fit.parameters, fit.stderr)
        assert fit.stderr[name] < 0.1 * true
    assert fit.rms == pytest.approx(sigma, rel=0.3)
    assert fit.residuals.shape == v.shape
    assert 0.5 < fit.reduced_chi2 < 1.6
    assert isinstance(fit.law, mc.Luding) and fit.law.kc == fit.parameters["kc"]
    assert "kc" in str(fit)


def test_calibrate_errors(pair):
    law = mc.Luding(k1=1e2, kp=5e2, kc=30.0, phi_f=0.04)
    with pytest.raises(ValueError, match="differ in length"):
        mc.calibrate([0.1, 0.2], [0.5], law, pair)
    with pytest.raises(ValueError, match="not a numeric parameter"):
        mc.calibrate([0.1, 0.2], [0.5, 0.6], law, pair, free=("interpolation",))
    with pytest.raises(ValueError, match="finite"):
        mc.calibrate([0.1, -0.2], [0.5, 0.6], law, pair)
    with pytest.raises(ValueError, match="cannot determine"):
        mc.calibrate([0.1], [0.5], law, pair, free=("kc", "phi_f"))
