'''The teaching layer: exercises that check themselves, lessons, widget builders,
plots and ``dhlcs check``. Only ``widgets/`` imports ipywidgets, and matplotlib is
imported on first draw: the exercise registry, the lessons, the checker and the
gradebook load no widget or plotting library. The engine, the environments and the
experiments never import this layer.

::

    teaching/
      exercises/        the exercise kinds (core.py) and one module per notebook
        core.py         ValueExercise, RuleExercise, ChoiceExercise, FunctionExercise,
                        ExplainExercise; Result (correct / incorrect / not attempted / for review)
        __init__.py     the registry: exercise("03.2"), bind(globals())
        nb01.py ...     EXERCISES = [...] of notebooks/01_*.ipynb
      lessons/          what each lesson shows, one module per mechanism (matching,
                        auction, ...): pure functions the engine answers, and render_*
                        views (HTML, or HTML and a figure); the exercises use them
        __init__.py     table_html, text_table_html, error_html
      widgets/          ipywidgets builders, one module per lesson, wiring controls to it
        __init__.py     demo(controls, render): controls + HTML view + PNG image
      plots.py          matplotlib helpers (object-oriented API, return a Figure)
      plots_robot.py    the robot notebooks' pictures: the world, learning curves, Figs. 4-8
      plots_sweep.py    seed-sweep curves: eq. (1) and the moving window with 95% bands
      sweeps.py         seed sweeps in a notebook: progress bar, summary table,
                        shipped_experiment("goldberg_perfect")
      checking.py       dhlcs check's command line; in-kernel grading for the notebook tests
      grading/          the gradebook: export as plain data, bubblewrap sandbox, judge outside
      clean.py          strip outputs and widget state before committing a notebook

Authoring guide: adding notebook NN
===================================

1. **The exercises.** Create ``dhlcs_edu/teaching/exercises/nbNN.py`` with a
   list ``EXERCISES`` (copy ``nb01.py`` as a template). Ids are ``"NN.1"``,
   ``"NN.2"``, ... The registry finds the file by its name; do not edit
   ``exercises/__init__.py``. For each exercise give:

   - ``var``: the notebook variable holding the answer; ``starter``: the
     answer cell's starter source, with ``...`` as the placeholder;
   - the checking data of its kind: ``expected`` (a function computing the
     value *with the library*), ``target`` (what a rule set must answer),
     ``reference`` and ``cases`` (a library function and test inputs),
     ``options``/``answer``/``feedback``, or ``statements`` (claims to mark
     true, with plausible wrong ones, judged exactly), ``rubric`` (points to
     tick), ``points`` (keywords that only give hints) and ``explanation``
     (the model answer);
   - ``hints``: two or three, gentlest first, the last close to the answer;
   - ``solution_code``: source that sets ``var`` correctly;
   - ``wrong_answers``: at least two typical wrong answers (source). The
     tests check that each is graded "incorrect" and that its message does
     not contain the answer. Messages say *what* is wrong (type, length,
     factor, matches too much), never the expected value.

   Choose the kind by what the student does: ``ValueExercise`` (compute a
   number or a list of numbers; add ``mistakes`` for typical slips),
   ``RuleExercise`` (write a rule or a rule set, judged by behaviour on
   every message), ``ChoiceExercise`` (predict before running, or choose),
   ``FunctionExercise`` (implement a function; compared with the library on
   cases), ``ExplainExercise`` (in words: statements judged exactly, and the
   text "for review" with a model answer and rubric, never "correct").
   A ``ValueExercise`` states its precision (``digits``, ``decimals`` or
   ``integer``) and is judged at exactly that precision.

2. **Lessons, widgets and plots.** Put what the lesson computes and its views in
   ``dhlcs_edu/teaching/lessons/<mechanism>.py`` (e.g. ``ga.py``): pure functions
   that ask the engine, and a ``render_*(**values)`` that returns HTML, or
   ``(html, figure)``; an exercise's ``expected`` may call them, so a lesson never
   imports ipywidgets. The render only lays the result out, must take well under a
   second, and shows bad input as one line. Put the builder in
   ``dhlcs_edu/teaching/widgets/<mechanism>.py`` and build it with
   :func:`dhlcs_edu.teaching.widgets.demo`: a dict of controls and the lesson's render.
   Plot helpers go in ``plots.py`` (or ``plots_<topic>.py``) and return a
   ``Figure``; use ``widgets.link``, not ``jslink``, where Python sets a value.

3. **The notebook** ``notebooks/NN_topic.ipynb``. Commit it without outputs,
   execution counts or widget state: ``uv run python -m dhlcs_edu.teaching.clean
   notebooks/NN_*.ipynb`` strips them and keeps the cell tags (a test checks it).

   - first a markdown cell: title, learning objectives, prerequisites, time;
   - a code cell tagged ``parameters`` with the sizes of long runs, each marked
     with the value the tests use: ``STEPS = 2000  # tests: 50 (what it is)``
     (one token after ``tests:``); the notebook tests substitute it;
   - a setup cell: ``from dhlcs_edu.teaching.exercises import bind, exercise``
     and ``bind(globals())``;
   - per exercise: a markdown cell with the task, the **answer cell** tagged
     ``exercise`` and the id (``NN.2``) holding exactly ``starter``, then a
     cell ``exercise("NN.2").check()`` and commented hint/solution lines;
   - last a markdown cell: summary and the course note that goes deeper
     (``course_notes/nbNN_topic.md``).

4. **Tests.** Nothing to add for the basics, all generic over
   ``notebooks/[0-9][0-9]_*.ipynb`` and the registry:

   - ``tests/teaching/test_notebooks.py``: no outputs or widget state committed; the
     first cell has title, objectives, prerequisites, time; a ``parameters``
     cell; the last cell has a summary and points to an existing
     ``course_notes/nbNN_*.md``; every answer cell holds exactly its
     exercise's ``starter`` and the answer cells match the registered ids;
     then the notebook runs top to bottom twice in one kernel (with the
     ``# tests:`` sizes): as committed, expecting every exercise "not
     attempted", and with every ``solution_code`` injected, expecting every
     exercise "correct". Both runs must raise nowhere.
   - ``tests/teaching/test_exercises.py``: every exercise's starter is "not
     attempted", its solution "correct", each wrong answer "incorrect" with a
     one-line message free of the answer; at least two hints.

   Add a widget test to ``tests/teaching/test_teaching_widgets.py`` (build, set a
   control, assert the view changed as the engine says). Keep a notebook's
   test execution to a few seconds (the whole notebook set must stay under 3
   minutes): show long runs with small ``# tests:`` sizes. Try a notebook
   by hand with ``uv run dhlcs check notebooks/NN_topic.ipynb``; time the
   widgets with ``uv run python -m dhlcs_edu.teaching.bench``.
'''
