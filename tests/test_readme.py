"""The README is the front door: its commands are the ones CI runs, its links and examples real."""

import re
from pathlib import Path

from wheelchair_sim.cli import build_parser

ROOT = Path(__file__).resolve().parent.parent
README = (ROOT / "README.md").read_text(encoding="utf-8")


def bash_blocks(text):
    return re.findall(r"```bash\n(.*?)```", text, flags=re.DOTALL)


def test_the_two_quickstart_commands_are_exactly_what_ci_runs():
    quickstart = README.split("## Quickstart", 1)[1].split("\n## ", 1)[0]
    install, tests = (block.strip() for block in bash_blocks(quickstart))
    ci = (ROOT / ".ci" / "run").read_text(encoding="utf-8")
    assert install in ci
    assert tests in ci


def test_every_command_the_readme_shows_exists():
    sub = next(a for a in build_parser()._actions if a.dest == "command")
    shown = set()
    for block in bash_blocks(README):
        shown |= set(re.findall(r"wheelchair-sim ([a-z][a-z-]*)", block))
    assert shown, "the README shows no command"
    assert shown <= set(sub.choices), shown - set(sub.choices)


def test_relative_links_point_at_files_that_exist():
    links = re.findall(r"\]\(((?!https?://)[^)#]+)\)", README)
    assert links
    missing = [link for link in links if not (ROOT / link).exists()]
    assert not missing


def test_the_gymnasium_example_is_the_one_the_env_tests_run():
    # tests/envs runs the example of wheelchair_sim/envs/README.md; the front page shows the same.
    env_readme = (ROOT / "wheelchair_sim" / "envs" / "README.md").read_text(encoding="utf-8")
    (front,) = re.findall(r"```python\n(.*?)```", README, flags=re.DOTALL)
    (tested,) = re.findall(r"```python\n(.*?)```", env_readme, flags=re.DOTALL)
    assert front == tested
