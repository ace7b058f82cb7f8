"""The Python API against the C++ results and the closed forms; shapes, dtypes, errors."""
import math

import numpy as np
import pytest

import mesocontact as mc
from mesocontact import analytics as an


def test_pair_equal_and_unequal():
    p = mc.Pair(radius=1.1e-3, density=2000.0)
    m = 4 / 3 * math.pi * 1.1e-3 ** 3 * 2000
    assert p.reduced_mass == pytest.approx(m / 2, rel=1e-14)
    assert p.reduced_radius == pytest.approx(1.1e-3, rel=1e-14)
    q = mc.Pair(radius=(1e-3, 2e-3), density=(1000.0, 3000.0))
    m1, m2 = 4 / 3 * math.pi * 1e-9 * 1000, 4 / 3 * math.pi * 8e-9 * 3000
    assert q.reduced_mass == pytest.approx(m1 * m2 / (m1 + m2), rel=1e-14)
    assert q.reduced_radius == pytest.approx(2 * 1e-3 * 2e-3 / 3e-3, rel=1e-14)


def test_law_properties(law37, pair):
    assert law37.eta == 4.0 and law37.beta == 1.0
    dp = 5e2 / 4e2 * 0.05 * 1.1e-3  # eq. 3.11
    assert law37.delta_max_p(pair) == pytest.approx(dp, rel=1e-14)
    assert law37.v_p(pair) == pytest.approx(math.sqrt(1e2 / pair.reduced_mass) * dp, rel=1e-14)
    wb = mc.WaltonBraun(1e2, 4e2)
    assert wb.eta == 3.0 and wb.beta == 0.0
    with pytest.raises(ValueError, match="plastic limit"):
        wb.v_p(pair)
    with pytest.raises(ValueError):
        mc.LinearSpringDashpot(1e2).eta
    assert mc.replace(law37, kc=50.0).kc == 50.0
    assert type(mc.replace(wb, k2=5e2)) is mc.WaltonBraun


@pytest.mark.parametrize("method", ["exact", "cvode"])
def test_collide_matches_closed_form_over_range(method, pair, rng):
    """e_n against eq. 3.28-3.30 over eta in [0.1, 1000], beta in [0, 100], chi in [1e-4, 1e2]."""
    worst = 0.0
    for _ in range(120):
        eta = 10 ** rng.uniform(-1, 3)
        beta = 0.0 if rng.random() < 0.2 else 10 ** rng.uniform(-2, 2)
        chi = 10 ** rng.uniform(-4, 2)
        interp = "linear" if rng.random() < 0.5 else "sqrt"
        law = mc.Luding(k1=1e2, kp=1e2 * (1 + eta), kc=1e2 * beta, phi_f=0.05, interpolation=interp)
        r = mc.collide(law, pair, chi * law.v_p(pair), method=method)
        e2 = an.restitution_squared(eta, beta, chi, interp)
        assert r.stuck == (e2 < 0) or abs(e2) < 1e-9
        worst = max(worst, abs(r.e_n ** 2 - max(e2, 0.0)))
    assert worst < (1e-13 if method == "exact" else 1e-9)


def test_spring_dashpot_and_walton_braun(pair):
    law = mc.LinearSpringDashpot(k=1e2, gamma=2e-3)
    r = mc.collide(law, pair, 0.1, method="cvode")
    assert r.e_n == pytest.approx(law.restitution(pair), rel=1e-9)
    assert r.contact_time == pytest.approx(law.contact_time(pair), rel=1e-8)
    sd = mc.LinearSpringDashpot.for_restitution(0.8, 1e-3, pair)
    assert mc.collide(sd, pair, 0.2, method="exact").e == pytest.approx(0.8, rel=1e-12)
    wb = mc.WaltonBraun(1e2, 4e2)
    s = mc.sweep(wb, pair, np.geomspace(1e-3, 10, 20), method="exact")
    np.testing.assert_allclose(s.e, 0.5, rtol=1e-12)


def test_sweep_shapes_dtypes_and_agreement(law37, pair):
    v = np.geomspace(1e-3, 3, 57)
    s = mc.sweep(law37, pair, v, method="exact")
    assert len(s) == 57
    for name in ("v", "e", "e_i", "e_n", "e_o", "delta_max", "delta_stick", "contact_time"):
        a = getattr(s, name)
        assert a.shape == (57,) and a.dtype == np.float64, name
    assert s.stuck.dtype == np.bool_ and s.switches.dtype.kind == "i"
    np.testing.assert_array_equal(s.v, v)
    one = [mc.collide(law37, pair, x, method="exact") for x in v[::7]]
    np.testing.assert_array_equal(s.e[::7], [r.e for r in one])
    # identical for any thread count
    s1 = mc.sweep(law37, pair, v, threads=1, method="cvode")
    s2 = mc.sweep(law37, pair, v, threads=2, method="cvode")
    np.testing.assert_array_equal(s1.e, s2.e)
    # lists and scalars are accepted
    assert len(mc.sweep(law37, pair, [0.1, 0.2])) == 2
    assert len(mc.sweep(law37, pair, 0.1)) == 1
    assert set(s.as_dict()) >= {"e", "stuck", "delta_max"}


def test_trajectory(law37, pair):
    r = mc.collide(law37, pair, 0.6 * law37.v_p(pair), method="exact", record=True)
    tr = r.trajectory
    assert len(tr) > 10
    for name in ("t", "delta", "v", "force", "kinetic", "potential", "available"):
        assert getattr(tr, name).shape == (len(tr),)
    assert np.all(np.diff(tr.t) >= 0)
    assert tr.delta.max() == pytest.approx(r.delta_max, rel=1e-12)
    assert mc.collide(law37, pair, 0.1).trajectory is None


def test_verlet(law37, pair):
    dt = law37.time_step(pair)
    assert dt == pytest.approx(math.pi * math.sqrt(pair.reduced_mass / 5e2) / 50, rel=1e-14)
    v = 0.3 * law37.v_p(pair)
    r = mc.collide(law37, pair, v, method="verlet", dt=dt)
    assert r.e_n == pytest.approx(an.restitution(4, 1, 0.3), abs=1e-3)


def test_analytics_vectorised_and_thesis_values():
    chi = np.linspace(0.01, 3, 31)
    e = an.restitution(4.0, 1.0, chi)
    assert e.shape == chi.shape and e.dtype == np.float64
    assert isinstance(an.restitution(4.0, 1.0, 0.3), float)
    assert an.chi_c1(4, 1) == pytest.approx(0.5)
    assert an.chi_c2(4, 1) == pytest.approx(2 / math.sqrt(3))
    assert an.beta_star(4) == pytest.approx(1 / 3)
    assert an.stick_overlap(4, 1, 1.0) == pytest.approx(1 / math.sqrt(3), rel=1e-12)
    assert an.retune_kp(1e2, 5e2, 0.05, 0.05) == pytest.approx(5e2, rel=1e-12)
    kp = an.retune_kp(1e2, 5e2, 0.05, np.array([0.1, 0.5, 1.0]))
    np.testing.assert_allclose((kp - 1e2) ** 2 / (kp * np.array([0.1, 0.5, 1.0])), 400 ** 2 / (500 * 0.05), rtol=1e-12)
    assert np.all(an.sticks(4, 1, np.array([0.3, 0.8, 2.0])) == [False, True, False])


@pytest.mark.parametrize("call, match", [
    (lambda l, p: mc.collide(l, p, -1.0), "impact velocity"),
    (lambda l, p: mc.collide(l, p, float("nan")), "impact velocity"),
    (lambda l, p: mc.collide(l, p, 0.1, method="rk4"), "method must be"),
    (lambda l, p: mc.collide(l, p, 0.1, method="verlet"), "needs a time step"),
    (lambda l, p: mc.collide(l, p, 0.1, dt=1e-6), "dt is the time step"),
    (lambda l, p: mc.collide(l, p, 0.1, method="verlet", dt=1.0), "dt"),
    (lambda l, p: mc.collide(l, p, 0.1, rtol=0.0), "rtol"),
    (lambda l, p: mc.sweep(l, p, np.ones((2, 2))), "1-d"),
    (lambda l, p: mc.sweep(l, p, [0.1, -0.1]), "impact velocity"),
    (lambda l, p: mc.Luding(1e2, 5e1, 0, 0.05), "limit_stiffness"),
    (lambda l, p: mc.Luding(1e2, 5e2, -1, 0.05), r"kc \[N/m\] must be finite and >= 0"),
    (lambda l, p: mc.Luding(1e2, 5e2, 1e2, 0.0), r"phi_f \[1\] must be finite and in \(0, 1\]"),
    (lambda l, p: mc.Luding(1e2, 5e2, 1e2, 5.0), r"phi_f \[1\] must be finite and in \(0, 1\]"),
    (lambda l, p: mc.Luding(1e2, 5e2, 1e2, 0.05, interpolation="constant"), r'interpolation must be "linear" or "sqrt"'),
    (lambda l, p: mc.sweep(l, p, [0.1], threads=-1), r"threads must be in \[0, 4096\]"),
    (lambda l, p: mc.Luding(1e2, 5e2, 1e2, 0.05, interpolation="cubic"), "interpolation"),
    (lambda l, p: mc.Luding(1e2, 5e2, 1e2, 0.05, fa=1e-7, non_contact="sticky"), "non_contact"),
    (lambda l, p: mc.Luding(1e2, 5e2, 1e2, 0.05, fa=-1e-7), "f_a"),
    (lambda l, p: mc.LinearSpringDashpot(-1.0), "stiffness"),
    (lambda l, p: mc.WaltonBraun(2.0, 1.0), "k2"),
    (lambda l, p: mc.Pair(radius=0.0, density=1.0), "radius"),
    (lambda l, p: mc.Pair(radius=(1.0, 2.0, 3.0), density=1.0), "radius"),
    (lambda l, p: an.restitution(-1.0, 1.0, 0.3), ""),
    (lambda l, p: mc.replace(l, k9=1.0), "no parameter"),
])
def test_errors_are_value_errors(call, match, law37, pair):
    with pytest.raises(ValueError, match=match):
        call(law37, pair)


def test_retune_law_keeps_slow_collisions(law37, pair):
    from mesocontact.tuning import retune_law, slow_collisions_unchanged

    for phi in (0.1, 0.5, 1.0):
        new = retune_law(mc.replace(law37, kc=0.0), phi)
        assert new.phi_f == phi
        assert slow_collisions_unchanged(mc.replace(law37, kc=0.0), pair, phi) < 1e-12
    with pytest.raises(ValueError, match="linear"):
        retune_law(mc.replace(law37, interpolation="sqrt"), 0.5)


def test_slowest_impacts_are_refused_or_right():
    # v = 1e-300 m/s used to hang (exact) or fail to converge (CVODE); chi ~ 1e-17 reported a stuck
    # pair with e = 0 where e_n -> 1. Now: refused with the limit in the message, or the closed form.
    pair = mc.Pair(radius=1.1e-3, density=2000.0)
    luding = mc.Luding(k1=1e2, kp=5e2, kc=1e2, phi_f=0.05)
    vp = luding.v_p(pair)
    for law in (luding, mc.LinearSpringDashpot(k=100.0, gamma=1e-3)):
        for method in ("exact", "cvode"):
            with pytest.raises(ValueError, match="1e-150 m/s"):
                mc.collide(law, pair, 1e-300, method=method)
    for method in ("exact", "cvode"):
        with pytest.raises(ValueError, match="d_max\\^p"):
            mc.collide(luding, pair, 1e-17 * vp, method=method)
        r = mc.collide(luding, pair, 2e-14 * vp, method=method)  # just above the limit: still right
        assert r.e_n == pytest.approx(float(an.restitution(luding.eta, luding.beta, 2e-14)), abs=1e-11)
    # the spring-dashpot has no plastic range: right down to the energy limit
    lsd = mc.LinearSpringDashpot(k=100.0, gamma=1e-3)
    assert mc.collide(lsd, pair, 1e-149, method="exact").e == pytest.approx(mc.collide(lsd, pair, 1.0, method="exact").e, rel=1e-12)


def test_closed_forms_give_nan_outside_their_domain_element_wise():
    # scipy.special style: one out-of-domain element no longer fails the array
    eta = np.array([4.0, 4.0, 0.5, 9.0])
    beta = np.array([1.0, 0.1, 1.0, 3.0])  # beta* = 1/3 at eta = 4: the second has no sticking
    c1 = an.chi_c1(eta, beta)
    assert np.isnan(c1[1]) and np.isnan(c1[2]) and c1[0] == pytest.approx(0.5) and np.isfinite(c1[3])
    np.testing.assert_array_equal(an.has_chi_c(eta, beta), [True, False, False, True])
    np.testing.assert_array_equal(np.isfinite(an.chi_c2(eta, beta)), an.has_chi_c(eta, beta))
    assert math.isnan(an.chi_c1(0.5, 1.0)) and math.isnan(an.beta_star(1.0)) and not an.has_beta_star(1.0)
    chi = np.array([0.3, 1.0])
    d = an.stick_overlap(4.0, 1.0, chi)
    assert np.isnan(d[0]) and d[1] == pytest.approx(1 / math.sqrt(3), rel=1e-12)
    np.testing.assert_array_equal(np.isfinite(d), an.sticks(4.0, 1.0, chi))
    mr = 5.6e-6
    over = np.array([1e-3, 2 * math.sqrt(100 * mr) * 1.01])
    np.testing.assert_array_equal(an.spring_dashpot_underdamped(100.0, over, mr), [True, False])
    assert np.isnan(an.spring_dashpot_restitution(100.0, over, mr)[1])
    with pytest.raises(ValueError):  # invalid parameters still raise
        an.restitution(-1.0, 1.0, 0.3)


class _Interrupted(Exception):
    pass


@pytest.mark.parametrize("what", ["verlet", "sweep", "step"])
def test_long_calls_stop_on_a_signal(what):
    # Ctrl-C arrives as a Python signal handler's exception (KeyboardInterrupt for SIGINT); here a
    # SIGUSR1 handler raises _Interrupted so that a late signal cannot stop the test run itself.
    import os
    import signal
    import threading
    import time

    from mesocontact import bulk

    law = mc.Luding(k1=1e2, kp=5e2, kc=1e2, phi_f=0.05)
    pair = mc.Pair(radius=1.1e-3, density=2000.0)
    calls = {  # each would run for minutes
        "verlet": lambda: mc.collide(law, pair, 0.1, method="verlet", dt=1e-11, max_steps=0),
        "sweep": lambda: mc.sweep(law, pair, np.full(100000, 0.1), method="cvode", threads=1),
        "step": lambda: bulk.Simulation.from_preset(bulk.preset("ci"), 1).step(10 ** 8),
    }

    def handler(signum, frame):
        raise _Interrupted()

    old = signal.signal(signal.SIGUSR1, handler)
    timer = threading.Timer(0.3, lambda: os.kill(os.getpid(), signal.SIGUSR1))
    try:
        timer.start()
        t0 = time.perf_counter()
        with pytest.raises(_Interrupted):
            calls[what]()
        assert time.perf_counter() - t0 < 10.0
    finally:
        timer.cancel()
        signal.signal(signal.SIGUSR1, old)


def test_verlet_refuses_more_steps_than_its_limit():
    law = mc.Luding(k1=1e2, kp=5e2, kc=1e2, phi_f=0.05)
    pair = mc.Pair(radius=1.1e-3, density=2000.0)
    with pytest.raises(ValueError, match="max_steps"):
        mc.collide(law, pair, 0.1, method="verlet", dt=1e-15)
    with pytest.raises(ValueError, match="max_steps"):
        mc.sweep(law, pair, [0.1], method="verlet", dt=1e-15)
    # a limit of its own: the default step runs, a tighter limit refuses it
    dt = law.time_step(pair)
    assert mc.collide(law, pair, 0.1, method="verlet", dt=dt).e > 0
    with pytest.raises(ValueError, match="max_steps = 10"):
        mc.collide(law, pair, 0.1, method="verlet", dt=dt, max_steps=10)


def test_laws_and_pairs_pickle_by_value():
    import pickle

    pair = mc.Pair(radius=(1.0e-3, 1.3e-3), density=(2000.0, 2500.0))
    for law in (mc.Luding(k1=1e2, kp=5e2, kc=30.0, phi_f=0.04, interpolation="sqrt", fa=1e-6, non_contact="reversible"),
                mc.LinearSpringDashpot(k=100.0, gamma=1e-3), mc.WaltonBraun(k1=100.0, k2=300.0)):
        back = pickle.loads(pickle.dumps(law))
        assert type(back) is type(law) and back.parameters == law.parameters
        p2 = pickle.loads(pickle.dumps(pair))
        assert (p2.reduced_mass, p2.reduced_radius) == (pair.reduced_mass, pair.reduced_radius)
        v = 0.05
        assert mc.collide(back, p2, v, method="exact").e == mc.collide(law, pair, v, method="exact").e


# ---- the law registry (contact/normal_law.hpp): every class from its C++ table ----
# A valid value of each required parameter, by name (a registered law whose required
# parameter is missing here fails the tests below: give it one).
REQUIRED = {"k": 100.0, "k1": 100.0, "k2": 300.0, "kp": 500.0, "kc": 20.0, "phi_f": 0.05, "E_star": 1e7}


def _example(cls):
    import inspect

    sig = inspect.signature(cls)
    return cls(**{p.name: REQUIRED[p.name] for p in sig.parameters.values() if p.default is inspect.Parameter.empty})


@pytest.mark.parametrize("cls", mc.law_classes, ids=lambda c: c.__name__)
def test_every_registered_law_is_one_value_everywhere(cls, pair):
    import inspect
    import pickle

    law = _example(cls)
    names = [f["name"] for f in law.fields]
    # the signature, the parameters, the properties and the field table list the same names
    assert list(inspect.signature(cls).parameters) == names == list(law.parameters)
    assert all(getattr(law, n) == v for n, v in law.parameters.items())
    assert law.registry_name and cls.__name__ in mc.LAWS and getattr(mc, cls.__name__) is cls
    assert all(f"{n} :" in cls.__doc__ for n in names) and all(f["unit"] is not None for f in law.fields)
    # repr is the constructor call, pickling and replace rebuild it
    assert repr(eval(repr(law), vars(mc))) == repr(law)
    assert repr(pickle.loads(pickle.dumps(law))) == repr(law)
    assert repr(mc.replace(law)) == repr(law)
    # positional arguments in table order are the keywords
    assert repr(cls(*law.parameters.values())) == repr(law)
    # the same object collides and goes into a bulk contact law, which returns it
    method = "exact" if law.piecewise_linear else "cvode"
    assert 0.0 <= mc.collide(law, pair, 0.05, method=method).e <= 1.0 + 1e-9  # CVODE: elastic Hertz to 2e-11
    back = mc.Contact(normal=law, tangential=mc.Coulomb(kt=0.0)).normal
    assert type(back) is cls and repr(back) == repr(law)
    # numpy scalars are numbers
    assert repr(cls(**{k: (np.float64(v) if isinstance(v, float) else v) for k, v in law.parameters.items()})) == repr(law)


@pytest.mark.parametrize("cls", mc.law_classes, ids=lambda c: c.__name__)
def test_every_registered_law_refuses_bad_arguments_by_name(cls):
    import inspect

    params = list(inspect.signature(cls).parameters.values())
    required = [p.name for p in params if p.default is inspect.Parameter.empty]
    good = {n: REQUIRED[n] for n in required}
    with pytest.raises(ValueError, match=f"{cls.__name__} needs {required[0]}"):
        cls(**{k: v for k, v in good.items() if k != required[0]})
    with pytest.raises(ValueError, match="no parameter 'stiffnes'"):
        cls(**good, stiffnes=1.0)
    with pytest.raises(ValueError, match="at most"):
        cls(*range(1, len(params) + 2))
    with pytest.raises(ValueError, match="both by position and by name"):
        cls(*good.values(), **{required[0]: 1.0})
    for p in params:
        option = isinstance(getattr(_example(cls), p.name), str)
        with pytest.raises(ValueError, match=p.name):
            cls(**{**good, p.name: (1.0 if option else "x")})
        with pytest.raises(ValueError, match=p.name):
            cls(**{**good, p.name: ("cubic" if option else float("nan"))})


def test_options_of_the_piecewise_linear_laws_are_common():
    # viscosity and non-contact adhesion are the composed model's, so every piecewise-linear law has them
    for cls in mc.law_classes:
        law = _example(cls)
        if law.piecewise_linear:
            assert {"gamma", "fa", "kc_adh", "non_contact"} <= set(law.parameters), cls.__name__
    assert mc.Luding(100, 500, 20, 0.05).kc_adh == 20.0  # the thesis: kc_a = kc
    with pytest.raises(ValueError, match="kc_a"):  # no kc to default to: fa > 0 needs kc_adh
        mc.LinearSpringDashpot(k=100, fa=1e-5)


@pytest.mark.parametrize("cls", [mc.LinearSpringDashpot, mc.WaltonBraun], ids=lambda c: c.__name__)
@pytest.mark.parametrize("mode", ["reversible", "jump-in"])
def test_adhesion_of_the_spring_laws_against_its_closed_forms(cls, mode, pair):
    # the pull-in factor of reversible adhesion (eq. 3.18b), and e_i = 1 for jump-in; the three
    # integrators agree on the whole collision
    fa, kca = 2e-5, 2.0
    law = cls(**{n: REQUIRED[n] for n in ("k", "k1", "k2") if n in cls.__signature__.parameters},
              fa=fa, kc_adh=kca, non_contact=mode)
    for v in (0.02, 0.1, 0.5):
        ex = mc.collide(law, pair, v, method="exact")
        cv = mc.collide(law, pair, v, method="cvode")
        expected_ei = an.pull_in_restitution(fa, kca, pair.reduced_mass, v) if mode == "reversible" else 1.0
        assert ex.e_i == pytest.approx(expected_ei, rel=1e-12)
        assert cv.e == pytest.approx(ex.e, rel=1e-9) and cv.e_o == pytest.approx(ex.e_o, rel=1e-9)
        assert ex.e_o == pytest.approx(an.pull_off_restitution(fa, kca, pair.reduced_mass, ex.e_n * ex.e_i * v), rel=1e-12)
        tc = math.pi * math.sqrt(pair.reduced_mass / law.parameters.get("k2", law.parameters.get("k", 0)))
        vv = mc.collide(law, pair, v, method="verlet", dt=tc / 2000)
        assert vv.e == pytest.approx(ex.e, abs=2e-3)


@pytest.mark.parametrize("cls,required", [(mc.Coulomb, {"kt": 10.0}), (mc.Mindlin, {"G_star": 1e7})],
                         ids=["Coulomb", "Mindlin"])
def test_tangential_parts_are_values_from_their_tables(cls, required):
    import inspect
    import pickle

    part = cls(**required, gamma_t=1e-4, mu=0.3)
    names = [f["name"] for f in part.fields]
    assert list(inspect.signature(cls).parameters) == names == list(part.parameters)
    assert all(f"{n} :" in cls.__doc__ for n in names)
    assert eval(repr(part), vars(mc)) == part and pickle.loads(pickle.dumps(part)) == part
    assert part != cls(**required, gamma_t=1e-4, mu=0.31) and hash(part) == hash(cls(*part.parameters.values()))
    law = mc.Contact(normal=mc.Hertz(E_star=1e7), tangential=part)
    assert law.mu == 0.3 and law.gamma_t == 1e-4
    key = next(iter(required))
    with pytest.raises(ValueError, match=f"{cls.__name__} needs {key}"):
        cls(mu=0.3)
    with pytest.raises(ValueError, match="no parameter 'kn'"):
        cls(**required, kn=1.0)
    for n in names:
        with pytest.raises(ValueError, match=n):
            cls(**{**required, n: -1.0})
        with pytest.raises(ValueError, match=n):
            cls(**{**required, n: "soft"})
    with pytest.raises(ValueError, match="mu > 0 needs"):
        mc.Coulomb(kt=0.0, mu=0.3)


PARTS = [(slot, name, cls) for slot, entries in mc.part_names.items() for name, cls in entries.items()]


@pytest.mark.parametrize("slot,name,cls", PARTS, ids=[f"{s}-{n}" for s, n, _ in PARTS])
def test_every_part_of_every_slot_is_a_value_from_its_table(slot, name, cls):
    # whatever a registry holds (contact/tangential.hpp, contact/rolling_torsion.hpp): the class,
    # its signature, repr, pickling and refusals come from its table, and mc.Contact places it in its slot
    import inspect
    import pickle

    table = cls.field_table
    numbers = [f["name"] for f in table if not f["range"].startswith("one of")]
    given = {n: 0.25 for n in numbers}
    part = cls(**given)
    assert list(inspect.signature(cls).parameters) == [f["name"] for f in table] == list(part.parameters)
    assert part.fields == table and all(f"{f['name']} :" in cls.__doc__ for f in table)
    assert eval(repr(part), vars(mc)) == part and pickle.loads(pickle.dumps(part)) == part
    # (with a tangential part that has friction: a torsion part may read its coefficients)
    law = mc.Contact(mc.LinearSpringDashpot(k=100.0), **({slot: part} if slot == "tangential" else
                                                         {"tangential": mc.Coulomb(kt=20.0, mu=0.3), slot: part}))
    assert getattr(law, slot) == part and eval(repr(law), vars(mc)) == law
    for other in mc.part_names:
        if other != slot:
            with pytest.raises(ValueError, match=f"{other} must be one of"):
                mc.Contact(mc.LinearSpringDashpot(k=100.0), **{other: part})
    for n in numbers:
        with pytest.raises(ValueError, match=n):
            cls(**{**given, n: -1.0})
    with pytest.raises(ValueError, match="no parameter 'kn'"):
        cls(**given, kn=1.0)


def test_marshall_twisting_reads_the_tangential_part_and_refuses_one_without_friction():
    # LAMMPS's twisting marshall: no coefficients of its own (Marshall 2009, eq. 32-33); a contact
    # whose tangential part has no friction would have no torsion either, and is refused by name
    assert mc.MarshallTwisting.field_table == [] and mc.part_names["torsion"]["marshall"] is mc.MarshallTwisting
    law = mc.Contact(mc.LinearSpringDashpot(k=100.0), tangential=mc.Coulomb(kt=20.0, mu=0.3),
                     torsion=mc.MarshallTwisting())
    assert law.torsion == mc.MarshallTwisting()
    for tangential in (None, mc.Coulomb(kt=20.0, mu=0.0)):
        with pytest.raises(ValueError, match="twisting marshall.*mu > 0"):
            mc.Contact(mc.LinearSpringDashpot(k=100.0), tangential=tangential, torsion=mc.MarshallTwisting())
