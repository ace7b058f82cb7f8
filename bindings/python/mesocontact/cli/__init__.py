"""The mesocontact command line (``python3 -m mesocontact``; ``build/mesocontact`` from a build tree).

Exit status: 0 done; 2 a usage error (bad flags or values, a missing or unreadable input:
nothing was run); 1 a run that started and failed (a blow-up, a write error); 130 interrupted
(Ctrl-C).

A sweep's config file (``mesocontact sweep my.toml``; TOML shown, JSON with the same keys works too):

    [law]
    type = "Luding"          # the class or registry name: LinearSpringDashpot (spring_dashpot),
                             # WaltonBraun (walton_braun), Luding (luding), Hertz (hertz)
    k1 = 100.0               # the law's constructor arguments [SI units]
    kp = 500.0
    kc = 100.0
    phi_f = 0.05
    [pair]
    radius = 1.1e-3          # or [a1, a2]
    density = 2000.0         # or [rho1, rho2]
    [sweep]
    chi = { min = 0.01, max = 100.0, points = 200 }   # or v = {...} in m/s
    spacing = "log"          # or "linear"
    method = "auto"          # "auto" (exact where the law allows, else cvode), "cvode", "exact",
                             # "verlet" (then dt = ... [s])
    output = "sweep.csv"
    plot = "sweep.png"       # optional
"""
import argparse
import csv
import importlib
import sys
import time

import numpy as np

from .. import __version__, _files
from .. import law_names  # the C++ registry: name -> law class, contact/normal_law.hpp


def _load_config(path):
    from ..config import load  # the one loader of TOML/JSON configs (ring shear, studies, sweeps)

    return load(path)


def _table(cfg, name):
    """A config section, which must be a table (dict); absent: empty."""
    t = cfg.get(name, {})
    if not isinstance(t, dict):
        raise ValueError(f"config section [{name}] must be a table of keys, got {t!r}")
    return dict(t)


def _number(table, key, section, default=None, kind=float):
    """table[key] as a finite number (kind float, or int: a non-negative integer), naming the
    key when it is not one (the config loader's one value check)."""
    from ..config import _value

    if key not in table:
        if default is None:
            raise ValueError(f"[{section}] needs {key}")
        return default
    return _value(table[key], kind, f"[{section}] {key}")


def _law_from(cfg):
    import mesocontact as mc

    if not isinstance(cfg, dict):
        raise ValueError(f"config section [law] must be a table of keys, got {cfg!r}")
    cfg = dict(cfg)
    kind = cfg.pop("type", "Luding")
    try:  # the class name (Luding) or the registry name (luding)
        cls = mc.law_class(kind)
    except ValueError as e:
        raise ValueError(f"[law] type: {e}") from None
    try:
        return cls(**cfg)
    except (TypeError, OverflowError) as e:
        raise ValueError(f"[law] {kind}: {e}") from None


MAX_POINTS = 10**6
METHODS = ("auto", "exact", "cvode", "verlet")


def _range(spec, spacing):
    if not isinstance(spec, dict) or set(spec) != {"min", "max", "points"}:
        raise ValueError("a range is a table of min, max and points, e.g. {min = 0.01, max = 100, points = 200}, "
                         f"got {spec!r}")
    lo, hi = _number(spec, "min", "sweep range"), _number(spec, "max", "sweep range")
    n = _number(spec, "points", "sweep range", kind=int)
    if not (0 < lo < hi) or not (1 <= n <= MAX_POINTS):
        raise ValueError(f"a range needs 0 < min < max and 1 <= points <= {MAX_POINTS}, got min={lo}, max={hi}, "
                         f"points={n}")
    if spacing == "log":
        return np.geomspace(lo, hi, n)
    if spacing == "linear":
        return np.linspace(lo, hi, n)
    raise ValueError(f"spacing must be 'log' or 'linear', got {spacing!r}")


class _Joined:
    """A sweep run in chunks: the SweepResult's arrays (as_dict() and attributes)."""

    def __init__(self, d):
        self._d = d

    def as_dict(self):
        return dict(self._d)

    def __getattr__(self, name):
        try:
            return self._d[name]
        except KeyError:
            raise AttributeError(name) from None


def run_sweep(cfg, out=None, plot=None, quiet=False):
    """Runs a sweep described by a config dict (the layout of the module docstring); returns the SweepResult."""
    import mesocontact as mc

    if not isinstance(cfg, dict):
        raise ValueError(f"a sweep config is a table of sections law, pair, sweep, got {type(cfg).__name__}")
    unknown = set(cfg) - {"law", "pair", "sweep"}
    if unknown:
        raise ValueError(f"unknown config section(s) {sorted(unknown)}; expected law, pair, sweep")
    law = _law_from(cfg.get("law", {}))
    p = _table(cfg, "pair") if "pair" in cfg else {"radius": 1.1e-3, "density": 2000.0}
    keys = {"radius", "density"} if "radius" in p else {"reduced_mass", "reduced_radius"}
    if set(p) != keys:
        raise ValueError(f"[pair] takes radius and density (numbers, or [a1, a2] and [rho1, rho2]) or reduced_mass "
                         f"and reduced_radius, got {sorted(p)}")
    try:
        if "radius" in p:
            pair = mc.Pair(radius=p["radius"], density=p["density"])
        else:
            pair = mc.Pair.from_reduced(_number(p, "reduced_mass", "pair"), _number(p, "reduced_radius", "pair"))
    except (TypeError, OverflowError) as e:
        raise ValueError(f"[pair] {e}") from None
    s = _table(cfg, "sweep")
    unknown = set(s) - {"chi", "v", "spacing", "method", "dt", "threads", "output", "plot"}
    if unknown:
        raise ValueError(f"unknown [sweep] key(s) {sorted(unknown)}; expected chi or v, spacing, method, dt, threads, "
                         "output, plot")
    spacing = s.get("spacing", "log")
    if ("chi" in s) == ("v" in s):
        raise ValueError("give the sweep range as exactly one of chi = {...} or v = {...}")
    if "chi" in s and not isinstance(law, mc.Luding):
        raise ValueError(f"chi = v / v_p needs the plastic limit velocity of a Luding law; give v = {{...}} for {law!r}")
    v = _range(s["chi"], spacing) * law.v_p(pair) if "chi" in s else _range(s["v"], spacing)
    method = s.get("method", "auto")
    if method not in METHODS:
        raise ValueError(f"[sweep] method must be one of {', '.join(METHODS)}, got {method!r}")
    if method == "auto":  # the best the law allows (the one default of mc.sweep and the command line)
        method = "exact" if law.piecewise_linear else "cvode"
    for key in ("output", "plot"):
        if key in s and not isinstance(s[key], str):
            raise ValueError(f"[sweep] {key} must be a file name, got {s[key]!r}")
    kwargs = {}
    if method == "verlet":
        kwargs["dt"] = _number(s, "dt", "sweep", default=law.time_step(pair))
    threads = _number(s, "threads", "sweep", default=0, kind=int)
    if not 0 <= threads <= 4096:
        raise ValueError(f"[sweep] threads must be in [0, 4096] (0: all cores), got {threads}")
    t0 = time.perf_counter()
    if quiet or len(v) < 40:
        r = mc.sweep(law, pair, v, method=method, threads=threads, **kwargs)
    else:  # in 20 chunks, for a progress bar with ETA
        from ..progress import Progress

        bar = Progress(len(v), "sweep", quiet)
        parts = []
        for chunk in np.array_split(v, 20):
            parts.append(mc.sweep(law, pair, chunk, method=method, threads=threads, **kwargs).as_dict())
            bar.step(len(chunk))
        r = _Joined({k: np.concatenate([p[k] for p in parts]) for k in parts[0]})
    elapsed = time.perf_counter() - t0
    out = out or s.get("output", "sweep.csv")
    plot = plot or s.get("plot")
    d = r.as_dict()
    has_vp = isinstance(law, mc.Luding)
    with _files.written(out, "w", newline="") as f:
        w = csv.writer(f)
        f.write(f"# {law!r}, {pair!r}, method={method}\n")
        cols = ["v"] + (["chi"] if has_vp else []) + ["e", "e_i", "e_n", "e_o", "stuck", "delta_max", "delta_stick",
                                                      "contact_time", "switches"]
        w.writerow(cols)
        chi = d["v"] / law.v_p(pair) if has_vp else None
        for i in range(len(v)):
            row = [d["v"][i]] + ([chi[i]] if has_vp else [])
            row += [d[k][i] for k in cols[(2 if has_vp else 1):]]
            w.writerow([int(x) if isinstance(x, (np.bool_, bool)) else x for x in row])
    if plot:
        import matplotlib.pyplot as plt  # main() set the non-interactive backend

        fig, ax = plt.subplots(figsize=(6, 4))
        x = chi if has_vp else d["v"]
        ax.semilogx(x, d["e"], "k.-", ms=3, label="$e$, the total restitution (adhesion included)")
        ax.semilogx(x, d["e_n"], "b--", label="$e_n$, of the contact alone (eq. 3.19b)")
        ax.set_xlabel(r"$\chi = v/v_p$" if has_vp else "impact velocity $v$ [m/s]")
        ax.set_ylabel("restitution")
        ax.set_title(repr(law), fontsize=7)
        ax.legend()
        fig.tight_layout()
        _files.save_figure(fig, plot, dpi=110)
        plt.close(fig)
    if not quiet:
        print(f"{len(v)} collisions ({method}) in {elapsed:.3g} s -> {out}" + (f", {plot}" if plot else ""))
    return r


def _figures(args):
    from ..figures import make_all

    t0 = time.perf_counter()
    only = args.only.split(",") if args.only else None
    diffs = make_all(args.out, only, quiet=args.quiet)
    print(f"chapter-3 figures written to {args.out}/ in {time.perf_counter() - t0:.1f} s "
          "(fig<N>.png, fig<N>.csv, differences.csv)")
    print("largest |numerics - closed form| per curve (closed forms exact for gamma0 = 0, f_a = 0; "
          "rows marked * measure an effect outside that domain):")
    print(f"  {'fig':5s} {'method':6s} {'max diff':>10s}  {'where':16s} curve / quantity")
    for d in diffs:
        flag = "*" if ("viscosity" in d.curve or "fa=" in d.curve and "fa=0" not in d.curve
                       or "asymptote" in d.curve) else " "
        print(f" {flag}{d.figure:5s} {d.method:6s} {d.max_abs:10.2e}  {d.at:16s} {d.curve} / {d.quantity}")
    inside = [d for d in diffs if not ("viscosity" in d.curve or ("fa=" in d.curve and "fa=0" not in d.curve)
                                       or "asymptote" in d.curve)]
    if inside:
        worst = max(inside, key=lambda d: d.max_abs)
        print(f"worst inside the closed forms' domain: {worst.max_abs:.2e} (fig. {worst.figure}, {worst.curve}, "
              f"{worst.method}, {worst.at})")
    return 0


def _sweep(args):
    if args.config:
        cfg = _load_config(args.config)
    else:
        cfg = {"law": {"type": args.law}, "sweep": {}}
        for kv in args.param or []:
            if "=" not in kv:
                raise ValueError(f"--param takes name=value, got {kv!r}")
            k, val = kv.split("=", 1)
            try:
                cfg["law"][k] = float(val)
            except ValueError:
                cfg["law"][k] = val
        cfg["pair"] = {"radius": args.radius, "density": args.density}
        key = "chi" if args.chi else "v"
        lo, hi = (args.chi or args.v)
        cfg["sweep"] = {key: {"min": lo, "max": hi, "points": args.points}, "spacing": args.spacing,
                        "method": args.method}
        if args.dt:
            cfg["sweep"]["dt"] = args.dt
    run_sweep(cfg, out=args.output, plot=args.plot, quiet=args.quiet)
    return 0


# The commands with parsers of their own, each the name of its module in this package.
_OWN_PARSERS = ("ringshear", "cg", "study", "agglomerate", "export-lammps", "measure")


def main(argv=None):
    argv = list(sys.argv[1:] if argv is None else argv)
    try:  # the command line draws to files: a non-interactive backend, set before pyplot is imported
        import matplotlib
        matplotlib.use("Agg")
    except ImportError:
        pass
    if argv[:1] and argv[0] in _OWN_PARSERS:  # their own parsers (cli/<command>.py's main), flags passed through
        try:
            # each command's module on demand (python3 -m mesocontact sweep need not load the bulk engine's)
            mod = importlib.import_module(f".{argv[0].replace('-', '_')}", __name__)
            return mod.main(argv[1:])
        except SystemExit as e:  # argparse: --help or a usage error
            return e.code if isinstance(e.code, int) else 2
        except BaseException as e:  # noqa: BLE001  (the exit status says which kind)
            return _failure(argv[0], e)
    ap = argparse.ArgumentParser(prog="mesocontact", description="Contact laws, collisions and closed forms, and the "
                                 "split-bottom ring shear cell of A. Singh's thesis: each command's --help says more.",
                                 epilog=__doc__[__doc__.index("Exit status"):],
                                 formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--version", action="version", version=f"mesocontact {__version__}")
    sub = ap.add_subparsers(dest="command", required=True, metavar="COMMAND")
    f = sub.add_parser("figures", help="the chapter-3 figures with closed forms overlaid (PNG + CSV)")
    f.add_argument("--out", default="figures", help="output folder (default: figures)")
    f.add_argument("--only", help="comma-separated figure numbers, e.g. 3.7,3.10")
    f.add_argument("--quiet", action="store_true", help="no progress bar")
    f.set_defaults(run=_figures)
    s = sub.add_parser("sweep", help="a restitution sweep from a config file or flags")
    s.add_argument("config", nargs="?", help="TOML or JSON file (see python3 -m mesocontact --help)")
    s.add_argument("--law", default="Luding", metavar="LAW",
                   help="the law by class or registry name: " + ", ".join(f"{c.__name__} ({n})" for n, c in
                                                                         law_names.items()) + " (default Luding)")
    s.add_argument("--param", "-p", action="append", metavar="NAME=VALUE",
                   help="law parameter, e.g. -p k1=100 -p kp=500 -p kc=100 -p phi_f=0.05")
    s.add_argument("--radius", type=float, default=1.1e-3, help="[m] (default 1.1e-3)")
    s.add_argument("--density", type=float, default=2000.0, help="[kg/m^3] (default 2000)")
    g = s.add_mutually_exclusive_group()
    g.add_argument("--chi", nargs=2, type=float, metavar=("MIN", "MAX"), help="range of v/v_p")
    g.add_argument("--v", nargs=2, type=float, metavar=("MIN", "MAX"), help="range of v [m/s]")
    s.add_argument("--points", type=int, default=200, help="impact velocities in the range (default 200)")
    s.add_argument("--spacing", default="log", choices=("log", "linear"), help="of the velocities (default log)")
    s.add_argument("--method", default="auto", choices=METHODS,
                   help="auto: exact where the law allows it (the piecewise-linear laws), else cvode (default auto)")
    s.add_argument("--dt", type=float, help="verlet time step [s] (default t_c/50)")
    s.add_argument("--output", "-o", help="CSV file (default sweep.csv)")
    s.add_argument("--plot", help="PNG file")
    s.add_argument("--quiet", action="store_true", help="no progress bar and no summary line")
    s.set_defaults(run=_sweep)
    r = sub.add_parser("ringshear", help="split-bottom ring shear (bulk DEM); see ringshear --help", add_help=False)
    r.add_argument("rest", nargs=argparse.REMAINDER)
    c = sub.add_parser("cg", help="coarse-grained continuum fields of a ring-shear run; see cg --help", add_help=False)
    c.add_argument("rest", nargs=argparse.REMAINDER)
    st = sub.add_parser("study", help="ring-shear runs over swept parameters, coarse-grained: study FILE.toml; see "
                                      "study --help", add_help=False)
    st.add_argument("rest", nargs=argparse.REMAINDER)
    ag = sub.add_parser("agglomerate", help="the agglomerate test of appendix 3.D: sintering, release, tension and "
                                            "compression loops; see agglomerate --help", add_help=False)
    ag.add_argument("rest", nargs=argparse.REMAINDER)
    ex = sub.add_parser("export-lammps", help="a ring-shear run folder's state as a full ring for LAMMPS with "
                                              "pair_style mesocontact; see export-lammps --help", add_help=False)
    ex.add_argument("rest", nargs=argparse.REMAINDER)
    me = sub.add_parser("measure", help="a study point's measurement of one run folder (bulk or LAMMPS ring); see "
                                        "measure --help", add_help=False)
    me.add_argument("rest", nargs=argparse.REMAINDER)
    try:
        args = ap.parse_args(argv)
        if args.command == "sweep" and not args.config and not (args.chi or args.v):
            ap.error("sweep needs a config file or a range (--chi MIN MAX or --v MIN MAX)")
    except SystemExit as e:  # --help, --version (0) or a usage error (2)
        return e.code if isinstance(e.code, int) else 2
    try:
        return args.run(args)
    except BaseException as e:  # noqa: BLE001
        return _failure(args.command, e)


def _failure(command, e):
    """The exit status of a command that raised e (module docstring: 2 usage, 1 failed run, 130
    interrupted), with the message on stderr; anything else is a bug and propagates."""
    if isinstance(e, KeyboardInterrupt):
        print(f"mesocontact {command}: interrupted", file=sys.stderr)
        return 130
    if isinstance(e, (ValueError, FileNotFoundError, IsADirectoryError, NotADirectoryError, PermissionError)):
        print(f"mesocontact {command}: error: {e}", file=sys.stderr)
        return 2
    if isinstance(e, (RuntimeError, OSError)):
        print(f"mesocontact {command}: run failed: {e}", file=sys.stderr)
        return 1
    raise e
