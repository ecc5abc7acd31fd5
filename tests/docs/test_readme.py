"""The README cannot drift from the code: its Python runs, its TOML loads."""

import re
import tomllib
from pathlib import Path

from tsm_analysis.scenario import scenario_from_dict

README = Path(__file__).resolve().parents[2] / "README.md"


def blocks(lang: str) -> list[str]:
    return re.findall(rf"```{lang}\n(.*?)```", README.read_text(), flags=re.S)


def test_python_blocks_run():
    code = blocks("python")
    assert code
    for block in code:
        exec(compile(block, "README.md", "exec"), {})


def test_getting_started_python_runs():
    text = (README.parent / "docs" / "getting-started.md").read_text()
    code = re.findall(r"```python\n(.*?)```", text, flags=re.S)
    assert code
    for block in code:
        exec(compile(block, "getting-started.md", "exec"), {})


def test_console_examples_match_the_commands(capsys):
    from tsm_analysis.cli import main

    checked = 0
    for block in blocks("console"):
        command, *expected = block.rstrip("\n").split("\n")
        args = command.removeprefix("$ ").split()
        if args[:2] != ["tsm-analysis", "simulate"]:
            continue  # other examples are excerpts of long runs
        assert main(args[1:]) == 0
        assert capsys.readouterr().out.rstrip("\n").split("\n") == expected
        checked += 1
    assert checked


def test_reproduce_example_counts_the_committed_claims():
    """The verdict counts quoted from `reproduce` are those of paper/figures/claims.json.

    tests/test_claims.py keeps that file equal to what the code computes now.
    """
    from tsm_analysis.paper.reproduce import summary

    (block,) = [b for b in blocks("console") if b.startswith("$ tsm-analysis reproduce")]
    lines = block.rstrip("\n").split("\n")
    assert lines[-1].startswith("claims table: paper/figures/claims.md; took ")
    counted = summary(README.parent / "paper" / "figures").split("\n")
    assert lines[-1 - len(counted) : -1] == counted


def test_reproduce_example_quotes_the_committed_run_record():
    """The files written and the time taken, as paper/figures/reproduce.json recorded them."""
    from tsm_analysis.paper.reproduce import run_record

    record = run_record(README.parent / "paper" / "figures")
    (block,) = [b for b in blocks("console") if b.startswith("$ tsm-analysis reproduce")]
    assert record["mode"] == "full" and f"wrote {record['files']} files to paper/figures\n" in block
    assert block.rstrip("\n").endswith(f"took {record['seconds']:.1f} s")


def test_toml_example_is_a_valid_scenario():
    (example,) = blocks("toml")
    sc = scenario_from_dict(tomllib.loads(example))
    assert sc.name == "disc"
    # Every documented robot sub-table is read, not only accepted.
    rob = sc.robots[0]
    assert rob.actuator.stages == ("u_max",) and rob.disturbance.kind == "random" and rob.disturbance.seed == 7


def test_ci_runs_the_readme_test_command():
    ci = (README.parent / ".ci" / "run").read_text()
    assert "<!-- test-command -->" in ci and "<!-- test-command -->" in README.read_text()


def test_chunk_size_default_is_the_codes():
    from tsm_analysis.paper.search.run import STUDY
    from tsm_analysis.studies import DEFAULT_CHUNK_SIZE

    text = README.read_text()
    stated = re.search(r"`--chunk-size`, (\d+) cases by\s+default", text)
    assert stated is not None and int(stated.group(1)) == DEFAULT_CHUNK_SIZE
    search = re.search(r"`paper-search` cuts its chunks along the batch shapes instead, at most\s+(\d+)\s+cases", text)
    assert search is not None and int(search.group(1)) == STUDY.chunk_size


def usage_from_parser(name: str, parser) -> str:
    """A command's usage line written from its parser: positionals, then ``[--flag METAVAR]`` in order."""
    words = [f"tsm-analysis {name}"]
    for action in parser._actions:
        if not action.option_strings:
            words.insert(1, action.metavar or action.dest.upper())
            continue
        flag = next(s for s in action.option_strings if s.startswith("--"))
        if flag == "--help":
            continue
        if action.nargs == 0:
            words.append(f"[{flag}]")
        else:
            shown = action.metavar or ("|".join(map(str, action.choices)) if action.choices else action.dest.upper())
            words.append(f"[{flag} {shown}]")
    return " ".join(words)


def test_readme_usage_lines_equal_the_parsers_usage():
    import argparse

    from tsm_analysis.cli import build_parser

    text = README.read_text()
    usages = {
        m.split()[1]: " ".join(m.split()) for m in re.findall(r"\*\*`(tsm-analysis [^`]+)`\*\*", text, flags=re.S)
    }
    sub = next(a for a in build_parser()._actions if isinstance(a, argparse._SubParsersAction))
    assert set(usages) == set(sub.choices), "every command has its usage line in the README"
    for name, parser in sub.choices.items():
        assert usages[name] == usage_from_parser(name, parser), name


def test_getting_started_gives_the_readmes_test_command():
    # The site's first page repeats the README's commands; they must not drift apart.
    text = README.read_text()
    command = text.split("<!-- test-command -->\n```bash\n")[1].split("\n```")[0]
    assert command in (README.parent / "docs" / "getting-started.md").read_text()
    assert '-m "not slow"' in command and "-m slow" in text


def test_readme_names_every_notebook():
    text = " ".join(README.read_text().split())
    stems = [p.stem for p in sorted((README.parent / "notebooks").glob("*.ipynb"))]
    assert stems and [s for s in stems if f"`{s}`" not in text] == []


def test_sweep_example_is_what_sweep_prints(tmp_path, capsys):
    from tsm_analysis.cli import main

    (block,) = [b for b in blocks("console") if b.startswith("$ tsm-analysis sweep singularity --quick")]
    command, *expected = block.rstrip("\n").split("\n")
    args = command.removeprefix("$ tsm-analysis ").split()
    assert args[-2:] == ["--out", "out/sweeps"]
    assert main([*args[:-1], str(tmp_path)]) == 0
    assert capsys.readouterr().out.replace(str(tmp_path), "out/sweeps").rstrip("\n").split("\n") == expected


def test_toml_example_converges():
    # The full-feature block, copied verbatim (filtered target, actuator, disturbance), holds its capture.
    import tsm_analysis as ta

    (example,) = blocks("toml")
    sc = scenario_from_dict(tomllib.loads(example))
    metrics = ta.simulate_batch([sc])[0].metrics["robot1"]
    assert metrics["status"] == "converged", metrics
    assert metrics["convergence_time"] < sc.simulation.horizon - sc.dwell


def test_the_search_cost_block_is_the_committed_search_record():
    import json
    from importlib import resources

    from tsm_analysis.paper.search.report import cost_text

    info = json.loads((resources.files("tsm_analysis.paper.search") / "searched" / "paper-search.json").read_text())
    block = README.read_text().split("<!-- search-cost -->\n")[1].split("\n<!-- /search-cost -->")[0]
    assert block == cost_text(info)
