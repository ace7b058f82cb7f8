"""``mesocontact study FILE``: ring-shear runs over swept parameters, measured and analysed
(mesocontact.study, mesocontact.study_analysis); ``--results-table`` rewrites a README's table
(mesocontact.verdicts)."""
import argparse
import shlex
import sys

from .. import study, verdicts


def main(argv=None):
    ap = argparse.ArgumentParser(prog="mesocontact study", description=study.__doc__,
                                 formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("study", nargs="+", help="the study file (TOML or JSON); with --results-table, several")
    ap.add_argument("--output", help="the output folder (default: the study's)")
    ap.add_argument("--analyse-only", action="store_true", help="skip the points not done; table and plots of the rest")
    ap.add_argument("--remeasure", action="store_true", help="measure the points done again from their stored runs")
    ap.add_argument("--retry-failed", action="store_true", help="run the points whose run failed before again")
    ap.add_argument("--force", action="store_true",
                    help="clear and rerun the point folders whose recorded configuration is not the study's (default: "
                         "such a study is refused, naming each changed key)")
    ap.add_argument("--extend", action="store_true",
                    help="continue the points whose only change is a longer run_time from the checkpoints their runs "
                         "left, and measure them again (default: refused as changed)")
    ap.add_argument("--list", action="store_true", help="print the points and their states (new, started, failed, done, "
                                                         "shorter, stale) and stop")
    ap.add_argument("--quiet", action="store_true", help="no progress lines")
    ap.add_argument("--results-table", metavar="README",
                    help="rewrite README's results table (between its marker lines) from the headline rows of the "
                         "studies' fits.csv (mesocontact.verdicts), with what the attribution-type studies among them "
                         "measured of each row; run nothing")
    a = ap.parse_args(argv)
    if a.results_table:
        folders, causes = study.results_sources(a.study)
        changed = verdicts.update_readme(a.results_table, folders, causes)
        print(f"{a.results_table}: the results table of {len(folders)} studies " + ("rewritten" if changed else "unchanged"))
        return 0
    if len(a.study) != 1:
        ap.error(f"one study file at a time (got {len(a.study)}); several only with --results-table")
    st = study.Study(a.study[0], output=a.output)
    st.command = "mesocontact study " + " ".join(shlex.quote(x) for x in (sys.argv[2:] if argv is None else argv))
    if a.list:
        print(st)
        for i, v in enumerate(st.swept):
            state, diffs = st.state(i)
            extra = ("  (" + "; ".join(f"{k}: {study._shown(x)} there, {study._shown(y)} here" for k, x, y in diffs) + ")") if diffs else ""
            print(f"  {i:2d} {state:7s} {v}{extra}")
        return 0
    rows = study.run_study(st, quiet=a.quiet, analyse_only=a.analyse_only, remeasure=a.remeasure,
                     retry_failed=a.retry_failed, force=a.force, extend=a.extend)
    if rows is None:
        return 130
    if getattr(st, "failed", None):
        print(f"study {st.name}: {len(st.failed)} point(s) failed: "
              + "; ".join(f"{i} ({label})" for i, label, _ in st.failed), file=sys.stderr)
        return 1
    return 0
