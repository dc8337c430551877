"""The published results: every table and figure of the README, ``docs/*.md`` and the
course notes, from the shipped experiment files, by one command.

    uv run python -m dhlcs_edu.experiments.published            # all (about 10 minutes)
    uv run python -m dhlcs_edu.experiments.published paper      # one experiment
    uv run python -m dhlcs_edu.experiments.published goldberg   # the multiplexer table
    uv run python -m dhlcs_edu.experiments.published --readme   # only re-splice the documents

For each robot experiment of :data:`PUBLISHED` it runs ``experiments/NAME.toml`` as
shipped (what ``dhlcs run`` does), and copies ``summary.md`` and ``seeds.csv`` to
``docs/results/`` and the figures to ``docs/``; ``goldberg`` runs the multiplexer files of
:data:`GOLDBERG` on seeds 0-4 (what ``dhlcs run FILE --seeds 5`` does) into
``docs/results/goldberg-summary.md``. From ``paper-summary.md`` it derives the README's
short table, :data:`HEADLINE`. The documents of :data:`SHOWN_IN` show these files between
``<!-- results: FILE -->`` and ``<!-- /results -->`` markers; this command writes them
there (a file that is not Markdown goes in a fenced block), and the docs tests fail when a
marked block and ``docs/results/`` disagree, or when a re-run of one seed no longer gives
its row of ``seeds.csv``.
"""

from __future__ import annotations

import argparse
import re
import shutil
import sys
import tempfile
from pathlib import Path

ROOT = Path(__file__).resolve().parents[2]
RESULTS = Path("docs/results")
PUBLISHED = {
    # name: (experiment file, summary stem, {output file: figure in docs/})
    "paper": ("experiments/paper.toml", "paper",
              {"performance.png": "docs/paper-experiment.png",
               "lcs-accuracy.png": "docs/paper-experiment-lcs.png"}),
    "paper_half_reward": ("experiments/paper_half_reward.toml", "paper-half-reward",
                          {"performance.png": "docs/paper-experiment-half-reward.png"}),
    "paper_printed": ("experiments/paper_printed.toml", "paper-printed",
                      {"performance.png": "docs/paper-experiment-printed.png"}),
    "architectures": ("experiments/architectures.toml", "architectures",
                      {"performance.png": "docs/paper-experiment-architectures.png"}),
    "paper_long": ("experiments/paper_long.toml", "paper-long", {}),
}
"""The shipped experiments whose results are published."""
GOLDBERG = {
    # experiment file: what it shows
    "experiments/goldberg_perfect.toml": "the eight perfect rules + two all-`#` rules",
    "experiments/goldberg_default_hierarchy.toml":
        "default hierarchy + monkey wrenches, specificity-weighted bids (Fig. 6.20)",
    "experiments/goldberg_default_hierarchy_plain.toml":
        "the same rules with plain bids (Fig. 6.19)",
    "experiments/goldberg_random_ga.toml": "100 random rules + GA (Fig. 6.22)",
}
"""The shipped multiplexer experiments (Goldberg 1989, ch. 6) and their table's rows."""
GOLDBERG_SEEDS = (0, 1, 2, 3, 4)
HEADLINE = RESULTS / "paper-headline.md"
"""The README's table: a few columns of ``paper-summary.md`` (see :func:`headline`)."""
SHOWN_IN = ("README.md", "docs/experiments.md", "docs/paper-experiment.md", "docs/speed.md",
            "course_notes/05_robot_and_experiment.md")
"""The documents with marked blocks (paths relative to the repository)."""
MARKER = re.compile(r"(<!-- results: (?P<file>[\w./-]+) -->\n)(?P<body>.*?)(<!-- /results -->)",
                    re.S)
FENCE = "```"


def publish(name: str, root: Path = ROOT) -> list[Path]:
    """Run one shipped experiment and copy its results into ``docs/``."""
    from dhlcs_edu.experiments.jobs import compare
    from dhlcs_edu.experiments.reports import write_outputs
    from dhlcs_edu.experiments.robot import load_robot_experiment

    toml, stem, figures = PUBLISHED[name]
    exp = load_robot_experiment(root / toml)
    comparison = compare(exp, progress=True)
    written = []
    with tempfile.TemporaryDirectory() as tmp:
        paths = write_outputs(comparison, tmp)
        targets = {"summary.md": RESULTS / f"{stem}-summary.md",
                   "seeds.csv": RESULTS / f"{stem}-seeds.csv", **figures}
        for source, target in targets.items():
            dest = root / target
            dest.parent.mkdir(parents=True, exist_ok=True)
            shutil.copyfile(paths[source], dest)
            written.append(dest)
    return written


def goldberg_table(root: Path = ROOT) -> str:
    """The table of :data:`GOLDBERG`: eq. (1) at the end of each run, lowest to highest
    over :data:`GOLDBERG_SEEDS` (batched; run k is the single run with seed k)."""
    from dhlcs_edu.experiments.experiment import load_experiment
    from dhlcs_edu.experiments.sweep import run_sweep

    lines = [f"| file | what it shows | cycles | eq. (1) at the end, seeds "
             f"{GOLDBERG_SEEDS[0]}–{GOLDBERG_SEEDS[-1]} |", "|---|---|---|---|"]
    for path, shows in GOLDBERG.items():
        exp = load_experiment(root / path)
        final = run_sweep(exp, GOLDBERG_SEEDS).final
        lines.append(f"| `{path}` | {shows} | {exp.steps:,} | "
                     f"{final.min():.3f}–{final.max():.3f} |")
    return "\n".join(lines) + "\n"


def _table(lines: list[str], start: int) -> list[list[str]]:
    """The rows (cells stripped) of the Markdown table that starts at ``lines[start]``."""
    rows = []
    for line in lines[start:]:
        if not line.startswith("|"):
            break
        rows.append([c.strip() for c in line.strip().strip("|").split("|")])
    return rows


def headline(summary: str) -> str:
    """The README's short table from a ``*-summary.md``: per variant, the last-window
    share of correct moves and its Δ to the baseline (with their intervals, from the
    first table) and the catches against the perfect robot's (from the second), then the
    summary's own legend."""
    lines = summary.splitlines()
    starts = [i for i, line in enumerate(lines)
              if line.startswith("| variant |") and (i == 0 or not lines[i - 1].startswith("|"))]
    first, second = _table(lines, starts[0]), _table(lines, starts[1])
    h1, h2 = first[0], second[0]
    last = next(i for i, c in enumerate(h1) if c.startswith("last "))
    delta = next(i for i, c in enumerate(h1) if c.startswith("Δ last"))
    catches = h2.index("catches per run")
    share = h2.index("of the perfect robot's")
    caught = {row[0]: (row[catches], row[share]) for row in second[2:]}
    out = [f"| variant | correct moves, {h1[last]} | 95% CI | {h1[delta]} | 95% CI of Δ | catches per run "
           "(of the perfect robot's) |", "|---|---|---|---|---|---|"]
    for row in first[2:]:
        n, pct = caught[row[0]]
        out.append(f"| {row[0]} | {row[last]} | {row[last + 1]} | {row[delta]} | "
                   f"{row[delta + 1]} | {n} ({pct}) |")
    legend = lines[starts[1] + len(second):]
    return "\n".join(out) + "\n\n" + "\n".join(x for x in legend if x).strip() + "\n"


def write_derived(root: Path = ROOT) -> list[Path]:
    """Write the files derived from published ones (:data:`HEADLINE`)."""
    dest = root / HEADLINE
    dest.write_text(headline((root / RESULTS / "paper-summary.md").read_text()))
    return [dest]


def block_body(name: str, root: Path = ROOT) -> str:
    """What the marked block of file ``name`` holds: the file (Markdown) or the file in a
    fenced block (any other text)."""
    content = (root / name).read_text().rstrip("\n") + "\n"
    return content if name.endswith(".md") else f"{FENCE}\n{content}{FENCE}\n"


def splice_readme(text: str, root: Path = ROOT) -> str:
    """``text`` with every marked block replaced by the file it names."""
    def body(m: re.Match) -> str:
        return m.group(1) + block_body(m["file"], root) + m.group(4)
    return MARKER.sub(body, text)


def marked_blocks(text: str) -> dict[str, str]:
    """``{file: body}`` of a document's marked blocks."""
    return {m["file"]: m["body"] for m in MARKER.finditer(text)}


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(prog="python -m dhlcs_edu.experiments.published",
                                     description=__doc__.split("\n\n")[0])
    parser.add_argument("names", nargs="*", metavar="NAME",
                        help="experiments to run (default all): "
                             + ", ".join([*PUBLISHED, "goldberg"]))
    parser.add_argument("--readme", action="store_true",
                        help="only copy docs/results/ into the marked blocks of "
                             + ", ".join(SHOWN_IN))
    args = parser.parse_args(argv)
    known = [*PUBLISHED, "goldberg"]
    unknown = [n for n in args.names if n not in known]
    if unknown:
        print(f"published: error: NAME = {unknown[0]!r}: one of {', '.join(known)}",
              file=sys.stderr)
        return 2
    if not args.readme:
        for name in args.names or known:
            if name == "goldberg":
                dest = ROOT / RESULTS / "goldberg-summary.md"
                dest.write_text(goldberg_table())
                written = [dest]
            else:
                written = publish(name)
            for path in written:
                print(f"wrote {path.relative_to(ROOT)}")
    for path in write_derived():
        print(f"wrote {path.relative_to(ROOT)}")
    for name in SHOWN_IN:
        doc = ROOT / name
        doc.write_text(splice_readme(doc.read_text()))
        print(f"{name}: marked blocks updated")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
