"""Where the tests find the checkout's files, from any test folder."""

from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
"""The checkout: the folder holding pyproject.toml, dhlcs_edu/, notebooks/ and tests/."""
