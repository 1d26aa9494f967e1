"""The README's command-line examples run (each exits 0), and the list here is the README's.

Reference: README.md, section "Command line" (its indented ``softridge ...`` lines).  The two FEM examples
run on the coarse mesh at a small load (``--refinement 1`` / ``--fem-refinement 1``, ``--gamma-l 6mN/m``
and one stretch for the theta column appended: a few seconds instead of minutes, the same code path);
every other example runs as written, in a temporary directory (figures are checked to be PNG files).
"""

import re
from pathlib import Path

import pytest

from cli_helpers import run

README = Path(__file__).resolve().parents[1] / "README.md"

COMMANDS = [
    "softridge theta --stretch 1:1.5:11",
    "softridge theta --stretch 1 1.5 --at 1um --at 10um",
    "softridge theta --stretch 1 1.2 --model approx,linear,neumann,height --csv",
    "softridge theta --gamma-l 41mN/m --gamma-s 24mN/m --plot theta.png",
    "softridge invert --theta 91.2deg --gamma-l 41mN/m",
    "softridge invert --theta 91.2deg --gamma-l 41mN/m --model nonlinear --at 1um",
    "softridge invert --height 12.3um",
    "softridge invert --height 13.2um --model nonlinear",
    "softridge profile --stretch 1.5 --plot ridge.png",
    "softridge explain --tolerance 0.5deg",
    "softridge fem --stretch 1.2 --plot fem.png",
    "softridge theta --model fem",
]
COARSE = {"softridge fem --stretch 1.2 --plot fem.png": ["--refinement", "1", "--gamma-l", "6mN/m"],
          "softridge theta --model fem": ["--fem-refinement", "1", "--stretch", "1", "--gamma-l", "6mN/m"]}


def readme_commands():
    """The ``softridge ...`` example lines of the README's "Command line" section, comments stripped."""
    text = README.read_text(encoding="utf-8")
    section = text.split("## Command line", 1)[1].split("\n## ", 1)[0]
    return [re.sub(r"\s+#.*$", "", line).strip() for line in section.splitlines()
            if line.startswith("    softridge ")]


@pytest.mark.skipif(not README.exists(), reason="README.md not next to tests/")
def test_the_list_is_the_readme_one():
    assert readme_commands() == COMMANDS


@pytest.mark.parametrize("command", COMMANDS)
def test_readme_command_exits_0(command, tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    args = command.split()[1:] + COARSE.get(command, [])
    result = run(*args)
    assert result.exit_code == 0, (command, result.output)
    assert result.stdout.strip()
    for png in re.findall(r"--plot (\S+)", command):
        assert (tmp_path / png).read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
