"""The published results: the README shows what docs/results/ holds, and docs/results/
is what the shipped experiments give (python -m dhlcs_edu.experiments.published)."""

import csv
from pathlib import Path

import numpy as np
import pytest

from dhlcs_edu.experiments.published import (
    PUBLISHED,
    ROOT,
    SHOWN_IN,
    marked_blocks,
    splice_readme,
)
from dhlcs_edu.experiments.robot import load_robot_experiment


@pytest.mark.parametrize("doc", SHOWN_IN)
def test_the_documents_show_docs_results_unchanged(doc):
    text = (ROOT / doc).read_text()
    blocks = marked_blocks(text)
    assert "docs/results/paper-summary.md" in blocks
    for name, body in blocks.items():
        assert body == (ROOT / name).read_text().rstrip("\n") + "\n", (
            f"{doc}'s block of {name} is stale: run "
            "`uv run python -m dhlcs_edu.experiments.published --readme`")
    assert splice_readme(text) == text


def test_no_result_table_is_copied_by_hand():
    """Every summary table in the documents sits inside a marked block."""
    for doc in SHOWN_IN:
        text = (ROOT / doc).read_text()
        outside = text
        for body in marked_blocks(text).values():
            outside = outside.replace(body, "")
        assert "| variant | eq. (1) at the end |" not in outside, doc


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
