"""paper/README.md: its rendered blocks, and the rule that every number in its prose is backed.

The report's numbers live in **blocks**, ``<!-- NAME:begin -->`` ...
``<!-- NAME:end -->``, each rendered by a function of this package from a
committed table or record (:data:`RENDERERS`; the surfaces and disturbance
blocks by their studies' own). :func:`render_report` writes them into the
file; the tests check that every block is current.

Outside the blocks, the prose may hold only the numbers of :data:`ALLOWED`:
the paper's own values, in the words it gives them ("< 6", "about 17",
``K = 1.0``, 7.1's initial conditions ...), and structural numbers (sections,
equations, figures, flaws, references, exponents of the formulas); and those
of :data:`BACKED`, each with a check a test runs against the record that
backs it (a study's constant). Any other number in the prose is a number
nothing backs, and :func:`unbacked_numbers` names it.
"""

from __future__ import annotations

import json
import re
from collections.abc import Callable
from importlib import resources
from pathlib import Path

import pandas as pd

from tsm_analysis.paper.claims import (
    ABOUT_TOLERANCE,
    DROP_RATIO,
    DROP_WINDOW,
    LENGTH_RESOLUTION,
    MOVING,
    RELATIVE_RESOLUTION,
    TIME_RESOLUTION,
    margin_text,
    sentence,
    table_cell,
)
from tsm_analysis.paper.search.space import load_space

#: A rendered block: its name and its body.
BLOCK = re.compile(r"<!-- ([a-z0-9-]+):begin -->\n(.*?)<!-- \1:end -->", re.S)
#: A number in prose: a digit not preceded by a letter, digit, underscore or point (R1, figure2 are names).
NUMBER = re.compile(r"(?<![A-Za-z0-9_.])\d+(?:\.\d+)?(?:e[-+]?\d+)?")

#: Where a number may stand in the prose, and why: (pattern, reason). A number inside a match is allowed.
ALLOWED: tuple[tuple[str, str], ...] = (
    (r"^#+ \d+\.", "a section heading's number"),
    (
        r"\b(?:[Ss]ections?|eqs?\.|[Ee]quations?|Figures?|Fig\.|flaws?|refs?\.|items?)\s+\d+(?:\.\d+)?"
        r"(?:(?:\s*(?:-|,|and|to|or)\s*)\d+(?:\.\d+)?)*",
        "a reference to a section, equation, figure, flaw or item",
    ),
    (r"#\d+-[a-z-]+", "a link's anchor to a numbered section"),
    (r"\[\d+(?:,\s*\d+)*\]", "the paper's reference numbers"),
    (r"\b7\.(?:[1-4]\b|x\b|\{1,2,3\})", "the paper's examples, section 7.1 to 7.4 (and 7.x: any of them)"),
    (r"\b2nd\b", "the conference's ordinal"),
    (r"(?:=|->|~|to|at|of|>|<)\s*0\b", "zero in a formula (S = 0, r -> 0, r'(0) > 0)"),
    (r"/ 2\b", "a half in a formula"),
    (r"Stonier & Stonier \(2004\)|\b2004\b", "the paper's year"),
    (r"lambda(?:_i)?\s*=\s*0\.1", "stated: lambda_i = 0.1"),
    (r"\bK\s*=\s*1(?:\.0)?\b", "stated: K = 1.0"),
    (
        r"\bm\s*=\s*3\b|\bn\s*=\s*5\b|m/n\s*=\s*3/5|\b2m\s*>\s*n|\(m\s*-\s*n\)/n|\(2m\s*-\s*n\)/n",
        "stated: m = 3, n = 5",
    ),
    (
        r"p = \(5\.0, -3\.5\)|v = \(0\.4, -1\.8\)|p = \(-5\.0, 3\.5\)|v = \(-1\.2, 0\.0\)",
        "stated: 7.1's initial conditions",
    ),
    (r"x, y = \+-6|width 6 units|x = \+-5", "stated: the window, and 7.1's starts"),
    (r"< 6|< 4|about 17|within 2 s|about 5 s|(?:under|within) 4 s|< 1/2|\b1/2\b", "the paper's claims"),
    (r"\^\(?-?\d+(?:/\d+)?\)?|\^\d", "an exponent of a formula"),
    (r"\brobots? [12]\b|\brobot[12]\b", "the robots' names"),
    (r"^\s*\d+\. ", "a numbered list's item"),
    (r"\b2 r' th'|\bb_r <= 1\b|exponent is 0", "a formula (the Cartesian terms, a unit direction)"),
    (r"\b2-core\b", "the machine the timings ran on"),
    (
        r"r\^\(m/n\)|n/\(n - m\)|r\^\(\(n-m\)/n\)|\b1/r\b|sqrt\(2 S\)|\|S\|\^\(1/2\)|S1\(0\)|S2\(0\)|\(0\)",
        "a formula",
    ),
    (r"\bS[12]\b|\bV_i\b|\bx\^2 \(3 - 2x\)|2 K h|O\(K h\)|O\(h\^2\)|\bq \(1 \+", "a formula's symbols"),
    (r"\beq\. 12's", "the paper's eq. 12 example"),
    (r"\b[34]-[56]\b(?= of the paper)|Figures 4-6|Figures 2-6", "figure ranges"),
    (r"\d\+", "a robot count in a formula"),
    (r"95 %", "the confidence level of every interval"),
)


def _surfaces():
    from tsm_analysis.studies import surfaces

    return surfaces


def _disturbance():
    from tsm_analysis.studies import disturbance

    return disturbance


#: Numbers a test holds to a record: (pattern, what backs it, check). The check is True when the
#: record says what the prose says; ``tests/paper/test_report.py`` runs each.
BACKED: tuple[tuple[str, str, Callable[[], bool]], ...] = (
    (
        r"\b1024 seeded random scenes",
        "tsm_analysis.studies.surfaces.FULL_SCENES",
        lambda: _surfaces().FULL_SCENES == 1024,
    ),
    (
        r"h = 1e-3, 12 s",
        "the surfaces and disturbance studies' H and HORIZON",
        lambda: (
            (_surfaces().H, _surfaces().HORIZON, _disturbance().H, _disturbance().HORIZON) == (1e-3, 12.0, 1e-3, 12.0)
        ),
    ),
    (
        r"over 0\.25 s|every 0\.25 s",
        "tsm_analysis.studies.disturbance.HOLD",
        lambda: _disturbance().HOLD == 0.25,
    ),
)


def blocks(text: str) -> dict[str, str]:
    """The rendered blocks of a report: name -> body.

    Parameters
    ----------
    text : str
        The report.

    Returns
    -------
    dict
        In the order they appear.
    """
    return {m.group(1): m.group(2) for m in BLOCK.finditer(text)}


def prose(text: str) -> str:
    """The report without its blocks, code blocks, HTML comments and link targets: what a reader reads as prose.

    Parameters
    ----------
    text : str
        The report.

    Returns
    -------
    str
        Each block and each code block (fenced, or indented after a blank
        line: the commands) replaced by an empty line; ``](target)`` by ``]``.
    """
    text = BLOCK.sub("\n", text)
    text = re.sub(r"^```.*?^```[^\n]*$", "", text, flags=re.S | re.M)
    text = re.sub(r"(?:(?<=\n\n)|^)(?: {4}[^\n]*\n?)+", "\n", text)
    text = re.sub(r"<!--.*?-->", "", text, flags=re.S)
    text = re.sub(r"\]\([^)]*\)", "]", text)
    return text


def unbacked_numbers(text: str) -> list[tuple[int, str, str]]:
    """Numbers of the prose that no block renders and neither :data:`ALLOWED` nor :data:`BACKED` allows.

    Parameters
    ----------
    text : str
        The report.

    Returns
    -------
    list of tuple
        ``(line number in the prose, the number, its line)``, in order.
    """
    out = []
    patterns = [p for p, _ in ALLOWED] + [p for p, _, _ in BACKED]
    for i, line in enumerate(prose(text).splitlines(), start=1):
        spans = [m.span() for pattern in patterns for m in re.finditer(pattern, line)]
        for m in NUMBER.finditer(line):
            a, b = m.span()
            if not any(x <= a and b <= y for x, y in spans):
                out.append((i, m.group(0), line.strip()))
    return out


# ---------------------------------------------------------------------------------------------
# The renderers.


def _root(root: Path | None) -> Path:
    return Path(root) if root is not None else Path(__file__).resolve().parents[2]


def rules_markdown() -> str:
    """The verdict rules, from :mod:`tsm_analysis.paper.claims` and the space.

    Returns
    -------
    str
        A bullet list, ending in a newline.
    """
    from tsm_analysis.paper.examples import FULL

    steps = ", ".join(f"{h:g}" for h in load_space().h_values)
    return (
        f'* a bound ("< 6", "within 2 s"): margin = the bound minus the worst robot\'s value, on every signal;\n'
        f'* an approximate value ("about 5 s", "about 17"): margin = {ABOUT_TOLERANCE[0]:g} of the value minus '
        f"the worst error (`partly` within {ABOUT_TOLERANCE[1]:g});\n"
        f"* a sharp drop: margin = the smallest ratio, over robots and signals, of the mean `|control|` over the "
        f"{DROP_WINDOW:g} s before the switch to tracking mode to the mean over the {DROP_WINDOW:g} s after it, "
        f"less {DROP_RATIO:g};\n"
        f"* a time never reached fails its claim (counted as the horizon, its margin at most minus "
        f"{TIME_RESOLUTION:g} s); a collision fails every sentence of its run (margin `-inf`);\n"
        f"* resolutions: a time {TIME_RESOLUTION:g} s (one step of the largest step of the space), a length "
        f"{LENGTH_RESOLUTION:g} (a pixel of a 1200-pixel figure of the 12-unit window), a control value or a "
        f"ratio {RELATIVE_RESOLUTION:.0%} of the paper's value; robot 1 moves (7.3) if it covers more than "
        f"{MOVING:g} in the second about robot 2's closest approach;\n"
        f"* robustly: the sampled runs at each step h = {steps}; a sentence's margin is its smallest over them;\n"
        f"* the K remark: 7.1 at K = {', '.join(f'{k:g}' for k in FULL.gains)} with the paper's initial "
        f"velocities scaled by {', '.join(f'{v:g}' for v in FULL.speeds)} ({FULL.gain_horizon:g} s runs), "
        f"counting collision-free starts.\n"
    )


def _range(p) -> str:
    if p.kind == "choice":
        return " or ".join(str(v) for v in p.values)
    top = f"{p.high:g}" if not p.upto else f"min({p.high:g}, sqrt(K {p.upto.split(':')[1]}))"
    return f"{p.low:g} to {top}" + (", log-uniform" if p.kind == "log" else "")


def assumptions_markdown() -> str:
    """The values of section 7: what the paper fixes, the readings, the open values with A and their ranges.

    Returns
    -------
    str
        Two tables from ``tsm_analysis/paper/search/space.toml``, ending in a newline.
    """
    space = load_space()
    out = ["| value | the paper | status | read as |", "|---|---|---|---|"]
    for f in space.fixed:
        out.append(f"| {f.name} | {table_cell(f.paper)} | {f.status} | {table_cell(f.value)} ({table_cell(f.why)}) |")
    for a in space.alternatives:
        out.append(
            f"| {a.name} | {table_cell(a.paper)} | implied | {a.reading}; also run: {', '.join(a.values)} "
            f"({table_cell(a.why)}) |"
        )
    steps = ", ".join(f"{h:g}" for h in space.h_values)
    out.append(
        f"| step h | none | open: a robustness axis | every setting at h = {steps} (A's {space.h_reference:g} "
        f"shown) ({table_cell(space.robustness_why)}) |"
    )
    out += [
        "",
        "| parameter | examples | the paper | status | A | range searched | why |",
        "|---|---|---|---|---|---|---|",
    ]
    for p in space.parameters:
        a = p.A if isinstance(p.A, str | bool) else f"{p.A:.6g}"
        out.append(
            f"| {p.name} | {', '.join(p.examples)} | {table_cell(p.paper)} | {p.status} | {a} | {_range(p)} "
            f"| {table_cell(p.why)} |"
        )
    out += ["", "| constraint | examples | the paper's words |", "|---|---|---|"]
    for c in space.constraints:
        out.append(f"| {c.name} | {', '.join(c.examples)} | {table_cell(c.why)} |")
    return "\n".join(out) + "\n"


def sensitivity_markdown(table: pd.DataFrame) -> str:
    """Section 6: per sentence, its margin at A and its range over each parameter's sweep.

    Parameters
    ----------
    table : pandas.DataFrame
        ``paper/figures/paper-sensitivity.csv``.

    Returns
    -------
    str
        One table, ending in a newline: a cell is the smallest and largest
        margin over that parameter's values (one run each, one step: not
        judged robustly), with the verdicts seen.
    """
    params = list(dict.fromkeys(table["parameter"]))
    out = [
        "| example | sentence | potential | at A | " + " | ".join(params) + " |",
        "|---|---|---|---|" + "---|" * len(params),
    ]
    for (ex, pot, key), part in table.groupby(["example", "potential", "key"], sort=False):
        s = sentence(str(ex), str(key))
        at_a = part[part["default"].astype(bool)]
        a = margin_text(float(at_a["margin"].min()), s.unit) if len(at_a) else "-"
        cells = []
        for par in params:
            g = part[part["parameter"] == par]
            m = g["margin"].astype(float)
            verdicts = "/".join(sorted(set(g["holds"])))
            cells.append(f"{margin_text(float(m.min()), s.unit)} to {margin_text(float(m.max()), s.unit)} ({verdicts})")
        out.append(f"| {ex} | {table_cell(key)} | {pot} | {a} | " + " | ".join(cells) + " |")
    return "\n".join(out) + "\n"


def under_a_markdown(rows: list[dict], claims: pd.DataFrame) -> str:
    """Section 8: every sentence that does not hold under A, beside the ideal engine, B and the search.

    Parameters
    ----------
    rows : list of dict
        ``paper/figures/claims.json``'s rows.
    claims : pandas.DataFrame
        The committed claim table.

    Returns
    -------
    str
        One table, ending in a newline.
    """
    out = [
        "| example | sentence | potential | A (sampled, robust) | A (ideal) | B | largest margin the search found |",
        "|---|---|---|---|---|---|---|",
    ]
    for r in rows:
        if not r.get("key") or r["holds"] == "yes":
            continue
        unit = r.get("unit", "")

        def m(field: str, r=r, unit=unit) -> str:
            v = r.get(field)
            return margin_text(None if v is None else float(v), unit)

        hit = claims[
            (claims["example"].astype(str) == r["example"])
            & (claims["potential"] == r["potential"])
            & (claims["key"] == r["key"])
        ]
        found = "-"
        if len(hit):
            h = hit.iloc[0]
            found = f"{margin_text(float(h['best_margin']), unit)} ({h['verdict']})"
        out.append(
            f"| {r['example']} | {table_cell(r['key'])} | {r['potential']} | {m('margin')} ({r['holds']}) "
            f"| {m('ideal_margin')} ({r.get('ideal_holds') or '-'}) "
            f"| {m('best_margin')} ({r.get('best_holds') or '-'}) "
            f"| {found} |"
        )
    return "\n".join(out) + "\n"


def flaws_markdown(record: dict) -> str:
    """Section 9's numbers, from ``paper/figures/flaws.json`` (:func:`~tsm_analysis.paper.reproduce.flaw_numbers`).

    Parameters
    ----------
    record : dict
        Quantity -> ``{"flaw": int, "what": str, "value": float or list, "unit": str}``.

    Returns
    -------
    str
        One table, ending in a newline.
    """
    out = ["| flaw | quantity | value |", "|---|---|---|"]
    for item in record["numbers"]:
        v = item["value"]
        text = ", ".join(f"{x:.3g}" for x in v) if isinstance(v, list) else f"{v:.3g}"
        out.append(
            f"| {item['flaw']} | {table_cell(item['what'])} | {text}{(' ' + item['unit']) if item['unit'] else ''} |"
        )
    return "\n".join(out) + "\n"


def _searched(name: str) -> pd.DataFrame:
    from tsm_analysis.paper.search.analysis import committed_table

    return committed_table(name)


def _search_info() -> dict:
    return json.loads((resources.files("tsm_analysis.paper.search") / "searched" / "paper-search.json").read_text())


def render_search() -> str:
    """The search block (:func:`~tsm_analysis.paper.search.report.search_markdown` of the committed tables).

    Returns
    -------
    str
        Markdown.
    """
    from tsm_analysis.paper.search.report import search_markdown

    return search_markdown(
        _searched("best"), _searched("claims"), _searched("conflicts"), _searched("alternatives"), _searched("sobol")
    )


def render_findings() -> str:
    """The findings block (:func:`~tsm_analysis.paper.search.report.findings_markdown`).

    Returns
    -------
    str
        Markdown.
    """
    from tsm_analysis.paper.search.report import findings_markdown

    return findings_markdown(_searched("best"), _searched("claims"), _searched("conflicts"), _search_info())


def render_timings(root: Path) -> str:
    """The timings block: reproduce's record and the search's cost.

    Parameters
    ----------
    root : Path
        The repository.

    Returns
    -------
    str
        Markdown.
    """
    from tsm_analysis.paper.reproduce import run_record, run_record_markdown
    from tsm_analysis.paper.search.report import cost_text

    return run_record_markdown(run_record(root / "paper" / "figures")) + "\n" + cost_text(_search_info())


#: Block name -> ``render(root) -> str``.
RENDERERS: dict[str, Callable[[Path], str]] = {
    "assumptions": lambda root: assumptions_markdown(),
    "rules": lambda root: rules_markdown(),
    "claims": lambda root: (root / "paper" / "figures" / "claims.md").read_text(),
    "sensitivity": lambda root: sensitivity_markdown(pd.read_csv(root / "paper" / "figures" / "paper-sensitivity.csv")),
    "search": lambda root: render_search(),
    "findings": lambda root: render_findings(),
    "under-a": lambda root: under_a_markdown(
        json.loads((root / "paper" / "figures" / "claims.json").read_text())["rows"], _searched("claims")
    ),
    "flaws": lambda root: flaws_markdown(json.loads((root / "paper" / "figures" / "flaws.json").read_text())),
    "timings": render_timings,
}


def render_report(path: Path | None = None, root: Path | None = None) -> list[str]:
    """Render every block of :data:`RENDERERS` into the report, in place.

    Parameters
    ----------
    path : Path, optional
        The report (default ``paper/README.md`` of the repository).
    root : Path, optional
        The repository (default: this package's).

    Returns
    -------
    list of str
        The blocks that changed.
    """
    root = _root(root)
    path = Path(path) if path is not None else root / "paper" / "README.md"
    text = path.read_text()
    changed = []
    for name, render in RENDERERS.items():
        body = render(root)
        pattern = re.compile(rf"(<!-- {name}:begin -->\n)(.*?)(<!-- {name}:end -->)", re.S)
        found = pattern.search(text)
        if found is None:
            continue
        if found.group(2) != body:
            changed.append(name)
            text = text[: found.start(2)] + body + text[found.end(2) :]
    path.write_text(text)
    return changed


__all__ = [
    "ALLOWED",
    "BACKED",
    "BLOCK",
    "NUMBER",
    "RENDERERS",
    "assumptions_markdown",
    "blocks",
    "flaws_markdown",
    "prose",
    "render_findings",
    "render_report",
    "render_search",
    "render_timings",
    "rules_markdown",
    "sensitivity_markdown",
    "unbacked_numbers",
    "under_a_markdown",
]

if __name__ == "__main__":  # pragma: no cover - `python -m tsm_analysis.paper.report` re-renders the report
    print("re-rendered:", ", ".join(render_report()) or "nothing")
    left = unbacked_numbers((_root(None) / "paper" / "README.md").read_text())
    for line, number, text in left:
        print(f"prose line {line}: {number!r} in {text[:100]!r}")
    raise SystemExit(1 if left else 0)
