"""Every link, file path, module and figure the README and ``docs/*.md`` name exists, and
every figure they show is written by a shipped command."""

import ast
import importlib
import importlib.util
import re
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[2]
DOCUMENTS = ["README.md", *sorted(p.relative_to(ROOT).as_posix()
                                  for p in (ROOT / "docs").glob("*.md"))]
LINK = re.compile(r"(!?)\[[^\]]*\]\(([^)\s]+)\)")
FENCED = re.compile(r"^```(?P<info>[^\n`]*)\n(?P<body>.*?)^```", re.M | re.S)
SPAN = re.compile(r"`([^`]+)`")
PATH = re.compile(r"^[\w.-]+(/[\w.-]*)+$")
DOTTED = re.compile(r"^(dhlcs_edu|dhlcs_tui)(\.\w+)+$")
SHELL = {"bash", "sh", "console", "shell"}
READERS_OWN = {"submissions", "mine"}
"""Folders the documents' examples name for the reader's own files (not in the repository)."""


def _prose_and_commands(text: str) -> tuple[str, list[str]]:
    """The text outside fenced blocks, and the bodies of the shell blocks."""
    commands = [m["body"] for m in FENCED.finditer(text) if m["info"].strip() in SHELL]
    return FENCED.sub("", text), commands


def named_tokens(text: str) -> list[str]:
    """Every word of an inline code span or a shell block, without the punctuation
    around it."""
    prose, commands = _prose_and_commands(text)
    chunks = SPAN.findall(prose) + [line.split("#")[0] for c in commands
                                    for line in c.splitlines()]
    return [w.strip("()[],;:'\"") for chunk in chunks for w in chunk.split()]


def is_repo_path(token: str) -> bool:
    """A path into the repository: a slash, only path characters, a letter, no
    placeholder (``DIR/…``, ``FILE``, ``NN``) and nothing a run writes (``out/``)."""
    parts = [p for p in token.split("/") if p]
    return (bool(PATH.match(token)) and "://" not in token and not token.startswith("out/")
            and any(c.isalpha() for c in token)
            and not any(p.isupper() or "NN" in p for p in parts))


def slug(heading: str) -> str:
    """GitHub's anchor of a Markdown heading."""
    text = re.sub(r"[^\w\- ]", "", heading.strip().lstrip("#").strip().lower())
    return text.replace(" ", "-")


def anchors(path: Path) -> set[str]:
    prose, _ = _prose_and_commands(path.read_text())
    return {slug(line) for line in prose.splitlines() if line.startswith("#")}


def links(doc: str) -> list[tuple[bool, str]]:
    """``(is_image, target)`` of every Markdown link outside code."""
    prose, _ = _prose_and_commands((ROOT / doc).read_text())
    prose = SPAN.sub("", prose)
    return [(bang == "!", target) for bang, target in LINK.findall(prose)]


@pytest.mark.parametrize("doc", DOCUMENTS)
def test_every_relative_link_exists(doc):
    missing = []
    for _, target in links(doc):
        if re.match(r"^[a-z]+:", target):
            continue
        name, _, anchor = target.partition("#")
        path = (ROOT / doc).parent / name if name else ROOT / doc
        if not path.exists():
            missing.append(target)
        elif anchor and path.suffix == ".md" and anchor not in anchors(path):
            missing.append(f"{target} (no such heading)")
    assert not missing, f"{doc} links to what does not exist: {missing}"


@pytest.mark.parametrize("doc", DOCUMENTS)
def test_every_module_file_is_named_by_its_path(doc):
    """A bare ``trainer.py`` leaves the reader to guess its folder (and once named a file
    that did not exist): name it ``dhlcs_edu/environments/robot/trainer.py``."""
    bare = [t for t in named_tokens((ROOT / doc).read_text())
            if re.fullmatch(r"[\w.-]+\.py", t)]
    assert not bare, f"{doc} names modules without their folder: {bare}"


@pytest.mark.parametrize("doc", DOCUMENTS)
def test_every_named_repository_path_exists(doc):
    named = [t for t in named_tokens((ROOT / doc).read_text())
             if is_repo_path(t) and t.split("/")[0] not in READERS_OWN]
    missing = [t for t in named if not (ROOT / t).exists()]
    assert named or doc.startswith("docs/"), f"{doc} names no file: is the parser broken?"
    assert not missing, f"{doc} names files that do not exist: {missing}"


def _resolves(dotted: str) -> bool:
    parts = dotted.split(".")
    for cut in range(len(parts), 0, -1):
        module = ".".join(parts[:cut])
        try:
            found = importlib.util.find_spec(module) is not None
        except ModuleNotFoundError:
            found = False
        if found:
            obj = importlib.import_module(module)
            for attr in parts[cut:]:
                if not hasattr(obj, attr):
                    return False
                obj = getattr(obj, attr)
            return True
    return False


@pytest.mark.parametrize("doc", DOCUMENTS)
def test_every_named_module_and_object_exists(doc):
    """``python -m NAME`` and ``dhlcs_edu.x.y`` in code: the module (and the object in it)."""
    tokens = named_tokens((ROOT / doc).read_text())
    run = {tokens[i + 1] for i, t in enumerate(tokens[:-1]) if t == "-m"}
    dotted = {t.split("(")[0] for t in tokens if DOTTED.match(t.split("(")[0])}
    missing = sorted(name for name in run | dotted if not _resolves(name))
    assert not missing, f"{doc} names modules or objects that do not exist: {missing}"


def test_every_shown_figure_is_written_by_a_shipped_command():
    """A picture in the README or docs/ is one that `python -m dhlcs_edu.experiments.published`
    or `python -m dhlcs_tui.screenshot --readme` writes."""
    from dhlcs_tui.screenshot import README_PICTURES

    from dhlcs_edu.experiments.published import PUBLISHED

    made = {f for *_, figures in PUBLISHED.values() for f in figures.values()}
    made |= set(README_PICTURES)
    shown = {((ROOT / doc).parent / target).resolve().relative_to(ROOT).as_posix()
             for doc in DOCUMENTS for image, target in links(doc) if image}
    assert "docs/paper-experiment.png" in shown and "docs/dhlcs-tui.svg" in shown
    assert not shown - made, f"pictures no shipped command writes: {sorted(shown - made)}"


RESULT = re.compile(r"#\s+(?P<shown>[A-Z]\w*\(.*|None\b.*)$")


def _shown_results(code: str) -> dict[int, tuple[str, bool]]:
    """``{line: (shown, complete)}`` for each statement ``expr  # Record(...)`` of a block;
    ``complete`` when the comment is the whole repr (no ``...``, not continued below)."""
    lines = code.splitlines()
    out = {}
    for stmt in ast.parse(code).body:
        m = RESULT.search(lines[stmt.end_lineno - 1])
        if isinstance(stmt, ast.Expr) and m:
            below = lines[stmt.end_lineno] if stmt.end_lineno < len(lines) else ""
            complete = "..." not in m["shown"] and not below.lstrip().startswith("#")
            out[stmt.lineno] = (m["shown"].strip(), complete)
    return out


@pytest.mark.parametrize("doc", DOCUMENTS)
def test_every_python_block_runs_and_shows_what_it_returns(doc):
    """The documents' Python examples, each document's blocks in order in one namespace;
    a line commented with a record (``cs.match()  # Match(...)``) returns a record of that
    name, and the comment is its repr (spaces aside) when it is shown whole (``None: ...`` is
    None)."""
    blocks = [m["body"] for m in FENCED.finditer((ROOT / doc).read_text())
              if m["info"].strip() == "python"]
    namespace: dict = {}
    for k, code in enumerate(blocks):
        where = f"{doc}, python block {k + 1}"
        shown = _shown_results(code)
        for stmt in ast.parse(code).body:
            if stmt.lineno not in shown:
                exec(compile(ast.Module([stmt], []), where, "exec"), namespace)
                continue
            value = eval(compile(ast.Expression(stmt.value), where, "eval"), namespace)
            text, complete = shown[stmt.lineno]
            at = f"{where}, line {stmt.lineno}"
            if text.startswith("None"):
                assert value is None, f"{at}: {value!r}"
            elif complete:  # numpy pads its arrays: compare without the spaces
                assert "".join(repr(value).split()) == "".join(text.split()), at
            else:
                assert type(value).__name__ == text.split("(")[0], f"{at}: {value!r}"


def test_the_checks_catch_a_missing_file_a_placeholder_and_a_stale_module():
    """The parsers on a made-up document: what they must flag and what they must skip."""
    text = ("Run `uv run dhlcs run experiments/no_such.toml --out DIR/x.csv` and see "
            "`out/paper/summary.md`, `course_notes/nbNN_*.md`, [x](docs/none.md).\n"
            "```bash\nuv run python -m dhlcs_edu.no_such_module  # a comment/with slash\n```\n")
    tokens = named_tokens(text)
    assert [t for t in tokens if is_repo_path(t)] == ["experiments/no_such.toml"]
    assert "dhlcs_edu.no_such_module" in tokens and not _resolves("dhlcs_edu.no_such_module")
    assert _resolves("dhlcs_edu.experiments.published.splice_readme")
    assert not _resolves("dhlcs_edu.experiments.published.no_such_function")
    assert LINK.findall("[x](docs/none.md)") == [("", "docs/none.md")]
    assert slug("## Grading: `dhlcs check`") == "grading-dhlcs-check"
