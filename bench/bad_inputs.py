"""The bad-input table of issue 7: every case of tests/bad_inputs.py through the CLI,
processing.run and scripts/qgis_process, with the message each gives and what was left.

    .venv/bin/python -P bench/bad_inputs.py [--interfaces cli,processing,qgis_process]
        [--markdown bench/bad_inputs.md]

Outcome per run: "error" (a one-line message, exit code 2 / QgsProcessingException /
qgis_process exit 1, no traceback, no file left, inputs untouched), "ok" (classified:
the documented fallbacks), or what went wrong instead.
"""
import argparse
import os
import re
import sys
import tempfile

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
sys.path.insert(0, os.path.join(ROOT, "tests"))

from bad_inputs import CASES, RUNNERS, judge, make_base_scan, snapshot  # noqa: E402

_APP = None


def _init_qgis():
    global _APP
    os.environ.setdefault("QT_QPA_PLATFORM", "offscreen")
    from qgis.core import QgsApplication

    _APP = QgsApplication([], False)
    _APP.initQgis()
    sys.path.append("/usr/share/qgis/python/plugins")
    from processing.core.Processing import Processing

    Processing.initialize()
    from urban_ground.processing.provider import UrbanGroundProvider

    _APP.provider = UrbanGroundProvider()  # kept: the registry does not own the Python object
    QgsApplication.processingRegistry().addProvider(_APP.provider)


def run_case(case, base, interface, workdir):
    folder = tempfile.mkdtemp(prefix=f"{case.name}-{interface}-", dir=workdir)
    paths = case.build(folder, base)
    before = snapshot(paths)
    res = RUNNERS[interface](paths)
    return res, judge(case, paths, before, folder, res, interface)


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--interfaces", default="cli,processing,qgis_process")
    ap.add_argument("--cases", help="comma-separated case names (default all)")
    ap.add_argument("--markdown", help="also write the table here")
    args = ap.parse_args(argv)
    interfaces = args.interfaces.split(",")
    if "processing" in interfaces:
        _init_qgis()
    cases = [c for c in CASES if not args.cases or c.name in args.cases.split(",")]
    work = tempfile.mkdtemp(prefix="bad_inputs-")
    base = make_base_scan(tempfile.mkdtemp(prefix="base-", dir=work))
    rows = ["| case | " + " | ".join(interfaces) + " | message |",
            "|---|" + "---|" * (len(interfaces) + 1)]
    bad = 0
    for case in cases:
        outcomes, message = [], ""
        for interface in interfaces:
            res, outcome = run_case(case, base, interface, work)
            outcomes.append(outcome)
            # the case's temporary folder is left out of the table
            message = message or re.sub(re.escape(work) + r"/[^/]+/", "", res["message"])
            bad += outcome not in ("ok", "error")
        rows.append(f"| {case.what} | " + " | ".join(outcomes) + f" | {message.replace('|', '/')} |")
        print(rows[-1], flush=True)
    table = "\n".join(rows)
    if args.markdown:
        with open(args.markdown, "w") as fh:
            fh.write(table + "\n")
    print(f"\n{len(cases)} cases x {len(interfaces)} interfaces, {bad} runs not as required")
    return 1 if bad else 0


if __name__ == "__main__":
    sys.exit(main())
