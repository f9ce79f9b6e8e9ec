"""The campaign guide's sample summary line agrees with a real run: its counts of passed
and failed checks and its case count are those of the quick campaign's generated results page, and it has
the form summary_line writes."""

import re
from pathlib import Path

DOCS = Path(__file__).resolve().parents[3] / "docs"


def test_campaign_guide_summary_line_matches_the_results_page():
    guide = (DOCS / "guide" / "campaign.md").read_text()
    line = next(ln for ln in guide.splitlines() if ln.startswith("railval nightly: quick: "))
    m = re.fullmatch(r"railval nightly: quick: (\d+) cases \((\d+) ok\); checks: (\d+) passed, "
                     r"(\d+) failed; regressions: no baseline; report runs/quick/report.html; "
                     r"exit (\d): (.*)", line)
    assert m, line
    n, ok, passed, failed, code, why = m.groups()
    page = (DOCS / "results" / "index.md").read_text()
    acc = page.split("## Acceptance checks", 1)[1].split("\n## ", 1)[0]
    status = {}
    for row in acc.splitlines():
        cells = [c.strip() for c in row.strip().strip("|").split("|")]
        if len(cells) > 3 and cells[2] in ("pass", "fail"):
            status[cells[0]] = cells[2]
    assert int(passed) == sum(s == "pass" for s in status.values())
    assert int(failed) == sum(s == "fail" for s in status.values())
    assert int(code) == (1 if int(failed) else 0)
    assert why == f"{failed} acceptance checks failed"
    cases = re.search(r"^\| cases +\| ok: (\d+) +\|$", page, re.M)
    assert cases and int(n) == int(ok) == int(cases.group(1)), (n, ok, cases)
