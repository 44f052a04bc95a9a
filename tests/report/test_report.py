#!/usr/bin/python3
"""report.html in a real browser (ctest label `process`): the checker catches a page with errors
and a blank page; then a hil-sim run folder's report and a campaign folder's report open in
headless Chromium with nothing logged, not blank, self-contained (no http(s) reference, images
embedded), and name the scenario, not a path of this machine.

    test_report.py --hil-sim PATH --hil-campaign PATH
"""

import argparse
import os
import re
import subprocess
import sys
import tempfile

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(os.path.dirname(HERE))
sys.path.insert(0, HERE)
import browser_check  # noqa: E402

results = []


def case(name, ok, detail=""):
    results.append(ok)
    print(f"{'ok  ' if ok else 'FAIL'} {name}" + (f": {detail}" if detail and not ok else ""))


def self_contained(page, tmp):
    text = open(page, encoding="utf-8").read()
    refs = re.findall(r'(?:src|href)="(?!data:)([^"]*)"', text)
    case(f"{os.path.basename(os.path.dirname(page))}: no external reference", not refs, str(refs))
    case(f"{os.path.basename(os.path.dirname(page))}: no path of this machine", tmp not in text)
    return text


def main(argv):
    ap = argparse.ArgumentParser()
    ap.add_argument("--hil-sim", required=True)
    ap.add_argument("--hil-campaign", required=True)
    a = ap.parse_args(argv)
    with tempfile.TemporaryDirectory(prefix="adrc-report-") as tmp:
        # The checker can fail: errors, a resource that does not load, a blank page.
        bad = os.path.join(tmp, "bad.html")
        with open(bad, "w") as f:
            f.write('<html><body><h1>x</h1><script>console.error("boom"); nosuch();</script>'
                    '<img src="missing.png"></body></html>')
        problems = browser_check.check(bad)
        case("checker: console error caught", any("console error: boom" in p for p in problems), problems)
        case("checker: exception caught", any(p.startswith("exception:") for p in problems), problems)
        case("checker: missing image caught", any("ERR_FILE_NOT_FOUND" in p for p in problems), problems)
        blank = os.path.join(tmp, "blank.html")
        with open(blank, "w") as f:
            f.write("<html><body></body></html>")
        case("checker: blank page caught", any(p.startswith("blank") for p in browser_check.check(blank)))

        # A hil-sim run folder.
        run = os.path.join(tmp, "run")
        r = subprocess.run([a.hil_sim, os.path.join(ROOT, "scenarios", "paper.yaml"), "--out", run,
                            "--quiet", "--set", "duration_s=8"], capture_output=True, text=True)
        page = os.path.join(run, "report.html")
        case("hil-sim wrote report.html", r.returncode in (0, 3) and os.path.isfile(page),
             r.stdout + r.stderr)
        if os.path.isfile(page):
            text = self_contained(page, tmp)
            case("run report: verdict table", "<h2>Verdict</h2>" in text and "run completed" in text)
            case("run report: Figs. 4-10 embedded", text.count("data:image/png;base64,") >= 7)
            case("run report: names the scenario", "scenario paper" in text)
            shot = os.path.join(tmp, "run.png")
            problems = browser_check.check(page, shot)
            case("run report: opens in Chromium, nothing logged, not blank", not problems, problems)

        # A campaign folder (plots and report written by hil-campaign).
        camp_file = os.path.join(tmp, "c.yaml")
        with open(camp_file, "w") as f:
            f.write(f"name: tiny\nscenario: {os.path.join(ROOT, 'scenarios', 'paper.yaml')}\n"
                    "set: [duration_s=1, settle_time_s=0.5]\n"
                    "parameters:\n  - {name: scale, path: 'disturbances[0].eq12.scale', "
                    "grid: [0.5, 1.0, 1.5]}\n")
        camp = os.path.join(tmp, "campaign")
        r = subprocess.run([a.hil_campaign, camp_file, "--out", camp, "--quiet"],
                           capture_output=True, text=True)
        page = os.path.join(camp, "report.html")
        case("hil-campaign wrote report.html", r.returncode in (0, 3) and os.path.isfile(page),
             r.stdout + r.stderr)
        if os.path.isfile(page):
            text = self_contained(page, tmp)
            case("campaign report: plots embedded", text.count("data:image/png;base64,") >= 2)
            case("campaign report: worst cases", "Worst case of each metric" in text)
            problems = browser_check.check(page, os.path.join(tmp, "campaign.png"))
            case("campaign report: opens in Chromium, nothing logged, not blank", not problems,
                 problems)
    failed = results.count(False)
    print(f"{len(results) - failed} passed, {failed} failed")
    return 1 if failed else 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
