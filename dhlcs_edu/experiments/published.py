"""The published results: every table and figure of ``docs/`` and the README, from the
shipped experiment files, by one command.

    uv run python -m dhlcs_edu.experiments.published            # all (about 10 minutes)
    uv run python -m dhlcs_edu.experiments.published paper      # one experiment
    uv run python -m dhlcs_edu.experiments.published --readme   # only re-splice the README

For each experiment of :data:`PUBLISHED` it runs ``experiments/NAME.toml`` as shipped
(what ``dhlcs run`` does), and copies ``summary.md`` and ``seeds.csv`` to
``docs/results/`` and the figures to ``docs/``. The README and the course notes
(:data:`SHOWN_IN`) show the summaries between ``<!-- results: FILE -->`` and
``<!-- /results -->`` markers; this command writes them there, and ``tests/test_docs.py``
fails when a marked block and ``docs/results/`` disagree, or when a re-run of one seed
no longer gives its row of ``seeds.csv``.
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
SHOWN_IN = ("README.md", "course_notes/05_robot_and_experiment.md")
"""The documents with marked blocks (paths relative to the repository)."""
MARKER = re.compile(r"(<!-- results: (?P<file>[\w./-]+) -->\n)(?P<body>.*?)(<!-- /results -->)",
                    re.S)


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


def splice_readme(text: str, root: Path = ROOT) -> str:
    """``text`` with every marked block replaced by the file it names."""
    def body(m: re.Match) -> str:
        content = (root / m["file"]).read_text().rstrip("\n") + "\n"
        return m.group(1) + content + m.group(4)
    return MARKER.sub(body, text)


def marked_blocks(text: str) -> dict[str, str]:
    """``{file: body}`` of the README's marked blocks."""
    return {m["file"]: m["body"] for m in MARKER.finditer(text)}


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(prog="python -m dhlcs_edu.experiments.published",
                                     description=__doc__.split("\n\n")[0])
    parser.add_argument("names", nargs="*", metavar="NAME",
                        help="experiments to run (default all): " + ", ".join(PUBLISHED))
    parser.add_argument("--readme", action="store_true",
                        help="only copy docs/results/ into the marked blocks of "
                             + ", ".join(SHOWN_IN))
    args = parser.parse_args(argv)
    unknown = [n for n in args.names if n not in PUBLISHED]
    if unknown:
        print(f"published: error: NAME = {unknown[0]!r}: one of {', '.join(PUBLISHED)}",
              file=sys.stderr)
        return 2
    if not args.readme:
        for name in args.names or PUBLISHED:
            for path in publish(name):
                print(f"wrote {path.relative_to(ROOT)}")
    for name in SHOWN_IN:
        doc = ROOT / name
        doc.write_text(splice_readme(doc.read_text()))
        print(f"{name}: marked blocks updated")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
