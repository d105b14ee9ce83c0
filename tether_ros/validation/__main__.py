"""``python -m tether_ros.validation``: build docs/validation/report.md (``make report``)."""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

from tether_ros.validation.cases import ORDER
from tether_ros.validation.report import ReportOptions, build_report, failed_cases

DEFAULT_JOBS = 2


def parse_arguments(arguments: list[str]) -> ReportOptions:
    parser = argparse.ArgumentParser(prog="python -m tether_ros.validation", description=__doc__)
    parser.add_argument("--scenarios", type=Path, default=Path("scenarios"), help="scenario directory")
    parser.add_argument("--output", type=Path, default=Path("docs/validation"), help="report directory")
    parser.add_argument("--jobs", type=int, default=DEFAULT_JOBS, help="runs in parallel (processes)")
    parser.add_argument("--cases", nargs="+", choices=ORDER, help="only these cases")
    parser.add_argument("--max-duration", type=float, help="cap every run at this many seconds (quick look)")
    parser.add_argument("--keep-bags", type=Path, help="write the bags here and keep them")
    namespace = parser.parse_args(arguments)
    if namespace.jobs < 1:
        parser.error("--jobs must be at least 1")
    if not namespace.scenarios.is_dir():
        parser.error(f"--scenarios {namespace.scenarios}: not a directory (run from the repository root)")
    return ReportOptions(
        scenario_dir=namespace.scenarios,
        output_dir=namespace.output,
        jobs=namespace.jobs,
        case_ids=tuple(namespace.cases) if namespace.cases else None,
        max_duration_s=namespace.max_duration,
        bag_dir=namespace.keep_bags,
    )


def main(arguments: list[str]) -> int:
    """Exit status 0 when the report was written (failed checks are reported in it, not as an error)."""
    options = parse_arguments(arguments)
    result = build_report(options, log=lambda line: print(line, file=sys.stderr, flush=True))
    failed = failed_cases(result.results)
    print(
        f"wrote {result.report_path} and {len(result.files) - 1} figures in {result.wall_s:.0f} s; "
        f"cases not passing: {', '.join(failed) or 'none'}"
    )
    return 0


if __name__ == "__main__":
    raise SystemExit(main(sys.argv[1:]))
