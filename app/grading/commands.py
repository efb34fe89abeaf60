"""`lightlab exercise list|new|solution` and `lightlab grade`, added to app/cli.py's parser.

Exit status of `grade`: 0 when every file passes, 1 when something fails
(a wrong term, a compile error, a time-out), 2 for bad input (an unknown
exercise, a file that cannot be read, a construct a submission may not
hold: in a batch those are rows of the report, and only arguments that
stop the whole batch are bad input).
"""

from __future__ import annotations

import argparse
import json
import os
import sys
from concurrent.futures import ThreadPoolExecutor
from pathlib import Path
from typing import TYPE_CHECKING

from app.files import check_folder, check_target, printable, write_file
from app.grading import catalogue
from app.grading.catalogue import DEFAULT_TIME_LIMIT, ExerciseError

if TYPE_CHECKING:
    from app.grading.grading import Grade
# The grading modules (numpy, the reference, GL) are imported by the commands
# that use them: every other `lightlab` command starts without them.

EXIT_FAIL = 1
EXIT_BAD_INPUT = 2
MAX_TIME_LIMIT = 3600.0  # an hour for one file: beyond it, the grader only waits
# What one grading child may hold (an llvmpipe context, the renders, the
# reference): 124 MB peak RSS for whole-light's solution (/usr/bin/time -v), doubled.
CHILD_MB = 250
MAX_REPORT_BYTES = 64 << 20  # a class's report is far smaller; a bigger file is not the lab's


def add_commands(sub: argparse._SubParsersAction) -> None:  # type: ignore[type-arg]
    e = sub.add_parser("exercise", help="the exercises: list them, write a template, "
                       "print a solution (docs/exercises.md)")
    esub = e.add_subparsers(title="exercise commands", metavar="ACTION", required=True)
    ls = esub.add_parser("list", help="list the exercises")
    ls.set_defaults(func=_cmd_list)
    new = esub.add_parser("new", help="write an exercise's template to a .glsl file")
    new.add_argument("name", metavar="NAME")
    new.add_argument("-o", "--output", required=True, metavar="FILE.glsl",
                     help="the template's file, or - for standard output")
    new.set_defaults(func=_cmd_new)
    sol = esub.add_parser("solution", help="print the teacher's solution")
    sol.add_argument("name", metavar="NAME")
    sol.set_defaults(func=_cmd_solution)

    g = sub.add_parser("grade", help="grade GLSL submissions against the float64 reference")
    g.add_argument("files", nargs="+", type=Path, metavar="FILE.glsl")
    g.add_argument("--exercise", metavar="NAME",
                   help="the exercise (default: the one named in the file's first line)")
    g.add_argument("--json", action="store_true", help="machine-readable output")
    g.add_argument("--report", type=Path, metavar="OUT.md|OUT.csv",
                   help="write a Markdown report (with heat maps beside it) or a CSV, one row "
                        "per file")
    g.add_argument("--time-limit", type=float, default=DEFAULT_TIME_LIMIT, metavar="SECONDS",
                   help=f"per file (default {DEFAULT_TIME_LIMIT:g})")
    g.add_argument("--jobs", type=int, default=1, metavar="N",
                   help="files graded at once, each in its own process (default 1)")
    g.add_argument("--seed", type=int, default=None,
                   help="seed of the generated scenes (default: the exercise's)")
    g.set_defaults(func=_cmd_grade)


def _cmd_list(args: argparse.Namespace) -> int:
    for ex in catalogue.all_exercises():
        print(f"{ex.name:<16} {ex.title}")
    return 0


def _cmd_new(args: argparse.Namespace) -> int:
    ex = _load(args.name)
    if ex is None:
        return EXIT_BAD_INPUT
    text = ex.template()
    if args.output == "-":  # standard output (anywhere else app.files refuses "-")
        sys.stdout.write(text)
        return 0
    out = Path(args.output)
    if out.exists():
        from app.files import read_limited

        try:  # never blocks: a FIFO or a folder in the way is simply not the same
            same = read_limited(out, len(text.encode("utf-8"))).decode("utf-8") == text
        except (OSError, UnicodeDecodeError):
            same = False
        if not same:
            return _error(f"{out}: exists; not replacing it (choose another name)")
    write_file(out, text)
    print(printable(out))
    return 0


def _cmd_solution(args: argparse.Namespace) -> int:
    ex = _load(args.name)
    if ex is None:
        return EXIT_BAD_INPUT
    sys.stdout.write(ex.solution())
    return 0


def _cmd_grade(args: argparse.Namespace) -> int:
    from app.grading.runner import csv_report, grade_file, markdown_report, text_report

    files: list[Path] = args.files
    report: Path | None = args.report
    if report is not None and report.suffix.lower() not in (".md", ".csv"):
        return _error(f"{report}: a report is .md or .csv")
    if report is not None and report.exists() and not _written_by_lab(report):
        return _error(f"{report}: exists and was not written by the lab; not replacing it")
    if report is not None:  # its folder, before a class is graded (minutes), not after
        check_folder(report)
    name = args.exercise
    if name is None:
        from app.grading.runner import read_error, read_submission

        try:  # the exercise named in the first file's first line
            name = catalogue.named_in(read_submission(files[0]))
        except (OSError, ValueError) as e:
            return _error(f"{printable(str(files[0]))}: cannot read it ({read_error(e)})")
    if name is None:
        return _error(f"{files[0]}: no --exercise given and the file's first line does not "
                      "name one (// lightlab exercise: NAME)")
    ex = _load(name)
    if ex is None:
        return EXIT_BAD_INPUT
    heatmaps = None
    if report is not None and report.suffix.lower() == ".md":
        heatmaps = report.with_name(report.stem + "-heatmaps")
        # The heat maps' folder and any file of the user's where one would go,
        # before grading: in the child, either made the student's grade "CRASHED".
        check_folder(heatmaps / "heatmap.png")
        if heatmaps.is_dir():
            from app.grading.grading import heatmap_stem

            stems = tuple(f"{heatmap_stem(str(f))}-" for f in files)
            for old in heatmaps.iterdir():
                if old.name.startswith(stems) and old.suffix.lower() == ".png":
                    check_target(old)
    most = max_jobs()
    if not 1 <= args.jobs <= most:
        return _error(f"--jobs must be 1 ... {most} on this machine ({os.cpu_count() or 1} "
                      f"cores, about {CHILD_MB} MB for each grading process), got {args.jobs}")
    if not 0 < args.time_limit <= MAX_TIME_LIMIT:  # NaN too; nan and inf were tracebacks
        return _error(f"--time-limit must be above 0 and at most {MAX_TIME_LIMIT:g} seconds, "
                      f"got {args.time_limit:g}")

    def one(path: Path) -> Grade:
        return grade_file(path, ex, time_limit=args.time_limit, heatmaps=heatmaps, seed=args.seed)

    grades: list[Grade] = []
    with ThreadPoolExecutor(max_workers=args.jobs) as pool:  # each thread waits on a child
        for g in pool.map(one, files):  # in the order given, as each is done
            grades.append(g)
            if not args.json:
                print(text_report(g), flush=True)
    if args.json:
        data = [g.to_json() for g in grades]
        print(json.dumps(data[0] if len(data) == 1 else data, indent=1))
    if report is not None:
        body = markdown_report(grades, ex) if heatmaps else csv_report(grades)
        write_file(report, body)
        if not args.json:
            print(f"report: {printable(report)}")
    if len(files) > 1:
        passed = sum(g.passed for g in grades)
        if not args.json:
            print(f"{passed}/{len(grades)} pass")
    elif grades[0].status == "refused":
        return EXIT_BAD_INPUT
    return 0 if all(g.passed for g in grades) else EXIT_FAIL


def max_jobs() -> int:
    """Grading processes at once: two per core (each waits on its GL driver part
    of the time), and no more than the free memory holds at CHILD_MB each."""
    cores = os.cpu_count() or 1
    try:
        free_mb = os.sysconf("SC_AVPHYS_PAGES") * os.sysconf("SC_PAGE_SIZE") // (1 << 20)
    except (ValueError, OSError, AttributeError):
        free_mb = CHILD_MB * 2 * cores
    return max(1, min(2 * cores, free_mb // CHILD_MB))


def _written_by_lab(path: Path) -> bool:
    from app.files import read_limited

    try:  # a FIFO or a huge file in the report's place is not the lab's: never read it
        first = read_limited(path, MAX_REPORT_BYTES).decode("utf-8").split("\n", 1)[0]
    except (OSError, UnicodeDecodeError):
        return False
    from app.grading.runner import CSV_FIELDS, OLD_CSV_FIELDS

    return first.startswith("# Grading:") or first in (",".join(CSV_FIELDS),
                                                        ",".join(OLD_CSV_FIELDS))



def _load(name: str) -> catalogue.Exercise | None:
    try:
        return catalogue.load(name)
    except ExerciseError as e:
        _error(str(e))
        return None


def _error(message: str) -> int:
    print(f"lightlab: error: {message}", file=sys.stderr)
    return EXIT_BAD_INPUT
