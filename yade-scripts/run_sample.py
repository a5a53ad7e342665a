"""Run (or resume) the study of one row of a parameter table.  Run by yade:

    yade -n -x yade-scripts/run_sample.py TABLE LINE [--until STAGE] [--out FOLDER] [--hours H]
    yade-batch TABLE yade-scripts/run_sample.py     (one job per row; YADE_BATCH=TABLE:LINE)

The whole table is checked first: a bad row anywhere stops every job before any
simulation, and so does a branch row (Loading.branch_of) whose source sample exists
with other parameters.  Output goes to FOLDER, by default results/<table name>/<row description>/
(study.py says what is in it).  Rerunning the same command resumes after the last
finished stage, or from the last pause inside a stage (Loading.pause_interval).
Exit status 1 with a message if a stage diverges or does not reach equilibrium;
the states already saved are kept.  With --hours, the run stops at the first
pause or stage end after H hours of wall time (a batch queue's limit), exit
status 75 (EX_TEMPFAIL): rerun to go on.
"""
import argparse
import math
import os
import sys
import time
from pathlib import Path

# yade runs the script with exec: __file__ is yade's own, sys.argv[0] is this script
sys.path.insert(0, os.path.dirname(os.path.abspath(sys.argv[0])))

from pause import Paused  # noqa: E402
from study import Study, StudyError, check_branch_sources, sample_folder  # noqa: E402
from table import rows_or_exit  # noqa: E402


#: the exit status of a run stopped by --hours (sysexits.h: temporary failure, try again)
EX_TEMPFAIL = 75


def arguments(argv):
    p = argparse.ArgumentParser(prog="run_sample.py", description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("table", nargs="?", help="parameter table (yade-batch format)")
    p.add_argument("line", nargs="?", type=int, help="line of the table")
    p.add_argument("--until", help="stop after this stage")
    p.add_argument("--out", help="output folder (default results/<table>/<description>)")
    p.add_argument("--hours", type=float, default=math.inf, help="stop at the first pause or stage end after this wall time")
    a = p.parse_args(argv)
    if a.table is None and os.environ.get("YADE_BATCH"):
        table, line = os.environ["YADE_BATCH"].rsplit(":", 1)
        a.table, a.line = table, int(line)
    if a.table is None or a.line is None:
        p.error("give TABLE and LINE (or run under yade-batch)")
    if not a.hours >= 0:
        p.error(f"--hours must be >= 0, got {a.hours}")
    return a


def main(argv):
    a = arguments(argv)
    row, rows = rows_or_exit(a.table, a.line)
    out = Path(a.out) if a.out else sample_folder(a.table, row)
    try:
        check_branch_sources(a.table, rows, lambda r: out if r.description == row.description else sample_folder(a.table, r))
        Study(row, out).run(until=a.until, deadline=time.time() + 3600 * a.hours)
    except StudyError as e:
        sys.exit(f"error: {e}")
    except Paused as e:
        print(f"{row.description}: {e}", flush=True)
        sys.exit(EX_TEMPFAIL)


if __name__ == "__main__":  # yade -x runs a script as __main__; an import only defines
    main(sys.argv[1:])
