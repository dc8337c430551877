"""The ``dhlcs-tui`` command line.

    dhlcs-tui [--seed N] [--approach NAME] [--config FILE] [--fps N] [--speed N]
              [--paused] [--theme dark|light] [--frames N]

Bad input prints one line (``dhlcs-tui: error: ...``) and exits with status 2;
a crash inside the app exits with Textual's return code (1).
``--frames N`` prints N ASCII frames and exits, for pipes and machines with no
terminal; without a terminal and without ``--frames`` we say so and exit 2
rather than hang. Textual draws on stderr, so a redirected stderr
(``dhlcs-tui 2>log``) would leave a blank screen: that is refused the same way.
"""

from __future__ import annotations

import argparse
import os
import sys

from dhlcs_edu import __version__
from dhlcs_edu.cli import OneLineParser
from dhlcs_edu.cli import fail as one_line_error
from dhlcs_edu.environments.robot.world import render_ascii
from dhlcs_edu.errors import ParameterError
from dhlcs_edu.experiments.robot import load_robot_experiment

from .session import SPEEDS, Session

FRAME_WIDTH, FRAME_HEIGHT = 80, 22
"""Size of a ``--frames`` picture: with its status line it fits an 80 x 24 screen."""


def fail(message: str) -> int:
    """Print a one-line error; the exit status for bad input."""
    return one_line_error(message, "dhlcs-tui")


def parser() -> argparse.ArgumentParser:
    p = OneLineParser(prog="dhlcs-tui", description="Watch five LCSs drive the robot.")
    p.add_argument("--version", action="version", version=f"dhlcs-tui {__version__}")
    p.add_argument("--seed", type=int, help="seed of the run (default: the config's first)")
    p.add_argument("--approach", help="baseline, A..E, A-intended, B-intended, E-intended")
    p.add_argument("--config", metavar="FILE", help="a robot experiment TOML")
    p.add_argument("--fps", type=int, default=20, help="timer ticks per second (1..60)")
    p.add_argument("--speed", type=int, default=1, help=f"steps per tick, one of {SPEEDS}")
    p.add_argument("--paused", action="store_true", help="start paused (space plays)")
    p.add_argument("--theme", choices=("dark", "light"), default="dark",
                   help="light: high contrast for projectors (t switches)")
    p.add_argument("--frames", type=int, metavar="N", help="print N ASCII frames and exit")
    return p


def check_args(args: argparse.Namespace) -> None:
    """Range checks argparse does not do; raises ParameterError."""
    if not 1 <= args.fps <= 60:
        raise ParameterError("--fps", args.fps, "must lie in 1..60")
    if args.speed not in SPEEDS:
        raise ParameterError("--speed", args.speed, f"allowed: {', '.join(map(str, SPEEDS))}")
    if args.frames is not None and args.frames < 1:
        raise ParameterError("--frames", args.frames, "must be an integer >= 1")


def make_session(args: argparse.Namespace) -> Session:
    """The run the arguments describe (validates approach, seed and config)."""
    experiment = load_robot_experiment(args.config) if args.config else None
    return Session(experiment, args.approach, args.seed)


def frame_text(session: Session) -> str:
    """The status line plus the world, as plain text."""
    snap, perf = session.snapshot, session.controller.performance
    head = (f"cycle {session.cycle}  episode {snap.episode}  approach {session.approach}  "
            f"seed {session.seed}  eq.(1) {perf.proportion:.3f}  last {perf.window} "
            f"{perf.recent:.3f}" + ("  EMERGENCY" if snap.emergency else ""))
    return "\n".join([head, *render_ascii(snap, FRAME_WIDTH, FRAME_HEIGHT)])


def print_frames(session: Session, frames: int, speed: int = 1) -> None:
    """``frames`` frames, each after ``speed`` more steps, separated by a blank line."""
    for i in range(frames):
        session.step(speed)
        print(("\n" if i else "") + frame_text(session), flush=False)
    sys.stdout.flush()


def missing_terminal() -> str | None:
    """Which of stdin, stdout, stderr is not a terminal (None: all are).

    Textual reads keys from stdin and draws on stderr; stdout must be a terminal
    too, or the picture would go to a pipe.
    """
    for name, stream in (("stdin", sys.stdin), ("stdout", sys.stdout), ("stderr", sys.stderr)):
        if stream is None or not stream.isatty():
            return name
    return None


def has_terminal() -> bool:
    return missing_terminal() is None


def run(argv: list[str] | None, app_class) -> int:
    """Parse, validate, then print frames or run the app; returns the exit status.
    Ctrl-C ends it cleanly: inside the app it is the quit key (status 0); before or
    after the app (or during ``--frames``) one line and status 130, no traceback."""
    try:
        return _run(argv, app_class)
    except KeyboardInterrupt:
        print("dhlcs-tui: interrupted", file=sys.stderr)
        return 130


def _run(argv: list[str] | None, app_class) -> int:
    try:
        args = parser().parse_args(argv)
    except SystemExit as done:  # --help, or a usage error already printed
        return int(done.code or 0)
    try:
        check_args(args)
        session = make_session(args)
    except (ParameterError, ValueError) as err:
        return fail(str(err))
    if args.frames is not None:
        try:
            print_frames(session, args.frames, args.speed)
        except BrokenPipeError:  # e.g. `dhlcs-tui --frames 100 | head`
            os.dup2(os.open(os.devnull, os.O_WRONLY), sys.stdout.fileno())
        return 0
    if not has_terminal():
        stream = missing_terminal() or "stdin"
        message = (f"{stream} is not a terminal (dhlcs-tui draws on stderr: do not redirect "
                   "it); use --frames N to print N ASCII frames instead")
        if stream == "stderr" and sys.stdout.isatty():
            print(f"dhlcs-tui: error: {message}")  # stderr goes to a file: say it here too
        return fail(message)
    app = app_class(session, fps=args.fps, paused=args.paused, speed=args.speed,
                    theme=args.theme)
    app.run()
    return app.return_code or 0  # Textual sets 1 after an unhandled exception
