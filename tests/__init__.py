"""The kit's tests, in folders named like the package's parts.

engine/        the classifier system's mechanisms (dhlcs_edu.engine)
environments/  the robot world, sensors, trainer, controller, references, robot batch
experiments/   experiment files, compare, published results, Ctrl-C, bad input, packaging
teaching/      exercises, grading (dhlcs check), notebooks, widgets; browser/ in JupyterLab
tui/           dhlcs-tui (helpers.py: a paused app, screen and SVG text; __snapshots__/)
test_core_boundaries.py  the layers of the whole package

Every folder is a package (an empty ``__init__.py``), so test modules import their helpers
relatively (``from .helpers import paused_app``, ``from ..paths import ROOT``) and two
folders may hold modules of the same name. Slow tests carry ``@pytest.mark.slow``;
``uv run pytest -m "not slow"`` is the quick loop, ``uv run pytest`` runs everything.
"""
