"""The published results: the README, docs/*.md and the course notes show what
docs/results/ holds, and docs/results/ is what the shipped experiments give
(python -m dhlcs_edu.experiments.published)."""

import csv
from pathlib import Path

import numpy as np
import pytest

from dhlcs_edu.experiments.published import (
    GOLDBERG,
    HEADLINE,
    MARKER,
    PUBLISHED,
    ROOT,
    SHOWN_IN,
    block_body,
    goldberg_table,
    headline,
    marked_blocks,
    splice_readme,
)
from dhlcs_edu.experiments.robot import load_robot_experiment

DOCUMENTS = ["README.md", *sorted(p.relative_to(ROOT).as_posix()
                                  for p in (ROOT / "docs").glob("*.md"))]
"""The documents a newcomer reads: every table in them is a marked block."""


@pytest.mark.parametrize("doc", SHOWN_IN)
def test_the_documents_show_docs_results_unchanged(doc):
    text = (ROOT / doc).read_text()
    blocks = marked_blocks(text)
    assert blocks, f"{doc} is in SHOWN_IN but has no marked block"
    for name, body in blocks.items():
        assert body == block_body(name), (
            f"{doc}'s block of {name} is stale: run "
            "`uv run python -m dhlcs_edu.experiments.published --readme`")
    assert splice_readme(text) == text


def test_the_readme_shows_the_headline_and_the_course_notes_the_full_summary():
    assert HEADLINE.as_posix() in marked_blocks((ROOT / "README.md").read_text())
    notes = marked_blocks((ROOT / "course_notes/05_robot_and_experiment.md").read_text())
    assert "docs/results/paper-summary.md" in notes


def test_every_document_with_a_marked_block_is_spliced_by_the_command():
    """A marked block the command does not visit would go stale unseen."""
    candidates = [*DOCUMENTS, *(p.relative_to(ROOT).as_posix()
                                for p in (ROOT / "course_notes").glob("*.md"))]
    marked = {doc for doc in candidates if "<!-- results:" in (ROOT / doc).read_text()}
    assert marked == set(SHOWN_IN)
    for doc in SHOWN_IN:  # every opening marker is closed, and names a file that exists
        text = (ROOT / doc).read_text()
        assert text.count("<!-- results:") == len(MARKER.findall(text)), doc
        for name in marked_blocks(text):
            assert (ROOT / name).is_file(), f"{doc} shows {name}, which does not exist"


def _outside_blocks(text: str) -> str:
    return MARKER.sub("", text)


def test_no_result_table_is_copied_by_hand():
    """Every summary table in the documents sits inside a marked block."""
    for doc in SHOWN_IN:
        assert "| variant | eq. (1) at the end |" not in _outside_blocks(
            (ROOT / doc).read_text()), doc


@pytest.mark.parametrize("doc", DOCUMENTS)
def test_every_table_in_the_readme_and_docs_is_generated(doc):
    """No Markdown table outside a marked block in the README or docs/*.md: each one is
    a file a shipped command writes, spliced in."""
    rows = [line for line in _outside_blocks((ROOT / doc).read_text()).splitlines()
            if line.lstrip().startswith("|")]
    assert not rows, f"{doc} has a table outside a marked block: {rows[0]}"


def test_the_readme_is_short_and_maps_every_docs_page():
    """The README is the front page (at most 150 lines); the depth is in docs/, and every
    page there is linked from it."""
    readme = (ROOT / "README.md").read_text()
    assert len(readme.splitlines()) <= 150
    for doc in DOCUMENTS[1:]:
        assert f"]({doc})" in readme, f"the README's map of docs/ misses {doc}"


def test_splicing_replaces_a_stale_block_and_keeps_the_rest(tmp_path):
    (tmp_path / "t.md").write_text("| a |\n")
    (tmp_path / "t.txt").write_text("out\n")
    stale = ("x\n<!-- results: t.md -->\nold\n<!-- /results -->\n"
             "<!-- results: t.txt -->\n<!-- /results -->\ny\n")
    assert splice_readme(stale, tmp_path) == (
        "x\n<!-- results: t.md -->\n| a |\n<!-- /results -->\n"
        "<!-- results: t.txt -->\n```\nout\n```\n<!-- /results -->\ny\n")


def test_the_headline_is_derived_from_the_published_summary():
    summary = (ROOT / "docs/results/paper-summary.md").read_text()
    assert (ROOT / HEADLINE).read_text() == headline(summary), (
        f"{HEADLINE} is stale: run `uv run python -m dhlcs_edu.experiments.published --readme`")
    lines = summary.splitlines()
    first = {r.split(" | ")[0].strip("| "): [c.strip() for c in r.strip("|").split("|")]
             for r in lines[2:lines.index("")]}
    second_start = lines.index("") + 1
    second = {r.split(" | ")[0].strip("| "): [c.strip() for c in r.strip("|").split("|")]
              for r in lines[second_start + 2:] if r.startswith("|")}
    rows = [r for r in headline(summary).splitlines()[2:] if r.startswith("|")]
    assert len(rows) == len(first) == len(second) >= 10
    for row in rows:
        cells = [c.strip() for c in row.strip("|").split("|")]
        full, more = first[cells[0]], second[cells[0]]
        # variant, last 1,000 steps and its CI, Δ and its CI; catches (share)
        assert cells == [full[0], full[3], full[4], full[6], full[7],
                         f"{more[4]} ({more[5]})"], cells[0]
    assert "A catch:" in headline(summary) and "10 seeds x 20,000 steps" in headline(summary)


@pytest.mark.slow
def test_the_goldberg_table_is_what_the_shipped_files_give():
    """Re-runs the four multiplexer files on seeds 0-4 (about 10 s)."""
    published = (ROOT / "docs/results/goldberg-summary.md").read_text()
    assert published == goldberg_table(), (
        "docs/results/goldberg-summary.md is stale: run "
        "`uv run python -m dhlcs_edu.experiments.published goldberg`")
    for path in GOLDBERG:
        assert f"`{path}`" in published and (ROOT / path).is_file()


def _seed_rows(stem):
    with (ROOT / "docs/results" / f"{stem}-seeds.csv").open() as f:
        return list(csv.DictReader(f))


@pytest.mark.slow
@pytest.mark.parametrize("name", ["paper", "paper_half_reward", "paper_printed"])
def test_one_published_run_is_what_the_shipped_file_gives(name):
    """Re-run seed 0 of the baseline for the file's full length: its row must match."""
    toml, stem, _ = PUBLISHED[name]
    exp = load_robot_experiment(ROOT / toml)
    rows = [r for r in _seed_rows(stem) if r["variant"] == "baseline" and r["seed"] == "0"]
    assert len(rows) == 1
    out = exp.controller("baseline", 0).run(exp.steps)
    n = exp.final_window
    assert float(rows[0]["eq1_end"]) == pytest.approx(out["final"].mean(), abs=1e-6)
    assert float(rows[0][f"last_{n}"]) == pytest.approx(out["final"][-n:].mean(), abs=1e-6)
    assert float(rows[0][f"exact_last_{n}"]) == pytest.approx(
        (out["heading_error"][-n:] == 0).mean(), abs=1e-6)
    assert int(rows[0]["catches"]) == int(out["caught"].sum())


def test_the_summary_is_the_mean_of_the_published_seeds():
    rows = _seed_rows("paper")
    base = np.array([float(r["exact_last_1000"]) for r in rows if r["variant"] == "baseline"])
    md = (ROOT / "docs/results/paper-summary.md").read_text()
    line = [x for x in md.splitlines() if x.startswith("| baseline |")][1]  # 2nd table
    assert line.startswith(f"| baseline | {base.mean():.3f} |")


def test_every_published_file_exists():
    for _, (toml, stem, figures) in PUBLISHED.items():
        assert (ROOT / toml).is_file()
        assert (ROOT / "docs/results" / f"{stem}-summary.md").is_file()
        for target in figures.values():
            assert Path(ROOT / target).read_bytes()[:4] == b"\x89PNG"


def test_every_summary_says_what_a_catch_and_a_correct_move_are():
    from dhlcs_edu.experiments.compare import LEGEND, judged_text

    for _, (toml, stem, _) in PUBLISHED.items():
        text = (ROOT / "docs/results" / f"{stem}-summary.md").read_text()
        assert LEGEND in text, stem
        assert judged_text(load_robot_experiment(ROOT / toml)) in text, stem
