"""``mesocontact agglomerate``: run (or resume) the agglomerate test of appendix 3.D from a preset
or a config (mesocontact.agglomerate), then draw its loops."""
import argparse

from .. import agglomerate as ag


def main(argv=None):
    ap = argparse.ArgumentParser(prog="mesocontact agglomerate", description=(
        "The agglomerate test of appendix 3.D: sinter, release, tension and compression cycles; writes the run folder "
        "(setup.json, stages.csv, loops/*.csv, vtk/) and loops_tension.png, loops_compression.png, monotonic.png. "
        "Run again to resume what is left."))
    ap.add_argument("--preset", choices=ag.preset_names(), help="the set-up to start from (default thesis, or the config's)")
    ap.add_argument("--config", help="a TOML/JSON file: preset and changed fields (module docstring)")
    ap.add_argument("--set", action="append", default=[], metavar="KEY=VALUE", help="change a field (dotted for [law])")
    ap.add_argument("--out", help="the run folder (default agglomerate-<name>)")
    ap.add_argument("--threads", type=int, default=1, help=">= 0 (0: all cores; default 1)")
    ap.add_argument("--only", action="append", default=[], metavar="TEST", help="run just this test (see --tests)")
    ap.add_argument("--overwrite", action="store_true", help="clear a folder of another set-up")
    ap.add_argument("--no-vtk", action="store_true", help="no VTK files (the states and the monotonic test's snapshots)")
    ap.add_argument("--quiet", action="store_true", help="no progress lines on the terminal (run.log still is written)")
    ap.add_argument("--tests", action="store_true", help="list the set-up's tests and stop")
    ap.add_argument("--keys", action="store_true", help="list the set-up's fields (config keys) and stop")
    ap.add_argument("--plot-only", action="store_true", help="draw the figures of an existing run folder and stop")
    a = ap.parse_args(argv)
    if a.keys:
        for f in ag.fields():
            unit = f" [{f['unit']}]" if f["unit"] else ""
            print(f"{f['name']}{unit}: {f['meaning']} ({f['range']})")
        return 0
    if a.threads < 0:
        raise ValueError(f"--threads must be >= 0 (0: all cores), got {a.threads}")
    s = ag.resolve(a.config, a.set, a.preset)
    if a.tests:
        print("\n".join(s.tests))
        return 0
    out = a.out or f"agglomerate-{s.name}"
    if not a.plot_only:
        ag.run(s, out, threads=a.threads, vtk=not a.no_vtk, quiet=a.quiet, overwrite=a.overwrite, only=a.only)
    result = ag.read(out)
    for st in result.stages.values():
        print(f"{st.stage}: nu = {st.solid_fraction:.4f}, C = {st.coordination:.3f}, box "
              f"{' x '.join(f'{x:.3f}' for x in st.length)} d0" + ("" if st.converged else " (NOT converged)"))
    for p in ag.write_figures(result) + ([ag.write_measures(result)] if result.loops else []):
        print(f"wrote {p}")
    if result.pending:
        print(f"{len(result.pending)} test(s) pending: {', '.join(result.pending)}")
    return 0
