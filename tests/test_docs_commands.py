"""Every ``bevelrotor`` command in README.md, CONTRIBUTING.md and docs/*.md is accepted by the
argument parser (parse only, nothing runs): a renamed or removed option, subcommand or choice
fails here. The full run of the same commands is ``scripts/check_docs.py`` (minutes)."""

import importlib.util
import sys
from pathlib import Path

import pytest

from bevelrotor.cli.parser import build_parser

ROOT = Path(__file__).resolve().parent.parent
_spec = importlib.util.spec_from_file_location("check_docs", ROOT / "scripts" / "check_docs.py")
check_docs = importlib.util.module_from_spec(_spec)
sys.modules["check_docs"] = check_docs  # dataclasses look their module up
_spec.loader.exec_module(check_docs)

COMMANDS = check_docs.all_commands()


def test_the_docs_have_commands_to_check():
    # the extractor must find the worked examples (a broken extractor would make every test vacuous)
    docs = {c.doc for c in COMMANDS}
    assert len(COMMANDS) >= 50
    assert {"README.md", "docs/runup.md", "docs/ssp.md"} <= docs


def test_extractor_joins_continuations_and_strips_comments(tmp_path):
    (tmp_path / "x.md").write_text(
        "text\n\n    bevelrotor export a.toml --speed 1 \\\n        --fmu r.fmu   # a comment\n"
        "bevelrotor not code\n```\nbevelrotor info b.toml [--json]\n```\n"
    )
    cmds, _ = check_docs.extract("x.md", tmp_path)
    assert [c.argv for c in cmds] == [["export", "a.toml", "--speed", "1", "--fmu", "r.fmu"], ["info", "b.toml"]]
    assert cmds[1].argv_full == ["info", "b.toml", "--json"]


@pytest.mark.parametrize("cmd", COMMANDS, ids=[f"{c.doc}:{c.line}" for c in COMMANDS])
def test_documented_command_parses(cmd, capsys):
    parser = build_parser()
    if cmd.argv_full == ["--help"]:
        with pytest.raises(SystemExit) as e:
            parser.parse_args(cmd.argv_full)
        assert e.value.code == 0
        return
    for argv in (cmd.argv, cmd.argv_full):
        args = parser.parse_args(argv)
        assert callable(args.func), cmd.text
