"""Running a student's code under bubblewrap, with limits, and killing all of it.

Each run is one ``bwrap`` process (Debian package ``bubblewrap``): the whole file
system read-only (the kit and its environment included), a fresh ``/tmp``, the
submissions' folders hidden, one writable scratch folder, private network and pid
namespaces (``--unshare-net --unshare-pid``), ``--die-with-parent``, a new session.
Inside, ``prlimit`` caps the address space (memory), the size of files written
(output), the number of processes and core dumps; the grader caps wall time and kills
the process group, and bwrap's pid namespace takes every process started inside with
it (also one started in its own session). Run as root, the student's code runs as an
unprivileged uid of its own per parallel slot (``setpriv``), so the process limit
counts only that sandbox.

Without bwrap (``unsafe=True``): the same limits through ``prlimit``, a private copy,
a fresh process group killed at the end, but no file-system or network isolation,
and a process started in its own session can outlive grading.
"""

from __future__ import annotations

import os
import shutil
import signal
import subprocess
import sys
import threading
from dataclasses import dataclass
from functools import cache
from pathlib import Path

MAX_SLOTS = 256


def slot_uid(slot: int) -> int:
    """The uid a parallel slot runs as when grading as root: one no account uses, and
    different for each slot and each ``dhlcs check`` process, so the process limit
    counts only that sandbox."""
    return 100_000 + (os.getpid() % 10_000) * MAX_SLOTS + slot % MAX_SLOTS


DEBUG = "DHLCS_CHECK_DEBUG"
"""Set this environment variable to see the sandboxes' stderr (for debugging the kit
only: it lets a student's output reach yours)."""


@dataclass(frozen=True)
class Limits:
    """Per run: ``wall_seconds`` (then the process tree is killed), ``memory_mb``
    (RLIMIT_AS per process), ``processes`` (RLIMIT_NPROC), ``output_mb`` (RLIMIT_FSIZE:
    the largest file the run may write)."""

    wall_seconds: float = 600.0
    memory_mb: int = 4096
    processes: int = 256
    output_mb: int = 64


@cache
def bwrap_problem() -> str | None:
    """None when bubblewrap works here, else one line saying why not."""
    exe = shutil.which("bwrap")
    if exe is None:
        return "bubblewrap (bwrap) is not installed (Debian/Ubuntu: apt-get install bubblewrap)"
    try:
        done = subprocess.run([exe, "--ro-bind", "/", "/", "--dev", "/dev", "--proc", "/proc",
                               "--unshare-pid", "--unshare-net", "true"],
                              capture_output=True, timeout=20)
    except (OSError, subprocess.TimeoutExpired) as err:
        return f"bwrap could not start a sandbox here ({type(err).__name__})"
    if done.returncode != 0:
        why = done.stderr.decode(errors="replace").strip().splitlines()
        return "bwrap could not start a sandbox here: " + (why[-1] if why else
                                                            f"exit {done.returncode}")
    return None


_live: set[subprocess.Popen] = set()
_lock = threading.Lock()
_stopping = threading.Event()


class Interrupted(Exception):
    """Ctrl-C: ``args[0]`` sandboxes were killed."""


class Stopped(Exception):
    """Grading was interrupted: no new sandbox starts."""


def kill_all() -> int:
    """Kill every running sandbox (Ctrl-C); returns how many there were."""
    _stopping.set()
    with _lock:
        procs = list(_live)
    for proc in procs:
        _kill(proc)
    return len(procs)


def _kill(proc: subprocess.Popen) -> None:
    try:
        os.killpg(proc.pid, signal.SIGKILL)
    except (ProcessLookupError, PermissionError):
        pass


def _own_tasks() -> int:
    """Processes and threads of this uid (RLIMIT_NPROC counts them all)."""
    uid, n = os.getuid(), 0
    for entry in Path("/proc").iterdir():
        try:
            if entry.name.isdigit() and entry.stat().st_uid == uid:
                n += len(os.listdir(entry / "task"))
        except OSError:
            continue
    return n


def _prlimit(limits: Limits, processes: int | None) -> list[str]:
    cmd = ["prlimit", f"--as={limits.memory_mb * 2 ** 20}",
           f"--fsize={limits.output_mb * 2 ** 20}", "--core=0"]
    if processes is not None:
        cmd.append(f"--nproc={processes}")
    return cmd + ["--"]


def command(argv: list[str], scratch: Path, limits: Limits, *, slot: int = 0,
            hide: tuple[Path, ...] = (), unsafe: bool = False) -> list[str]:
    """The full command line that runs ``argv`` in ``scratch`` under the sandbox."""
    if unsafe:
        return _prlimit(limits, _own_tasks() + limits.processes) + argv
    # a fresh /tmp first, so that a kit that lives under /tmp (a CI clone) is bound on top
    cmd = [shutil.which("bwrap") or "bwrap", "--tmpfs", "/tmp", *_root(), "--dev", "/dev",
           "--proc", "/proc", "--tmpfs", "/dev/shm"]
    for folder in hide:
        cmd += ["--tmpfs", str(folder)]
    for folder in reversed(scratch.parents):  # mount points bwrap would make 0700
        if Path("/tmp") in folder.parents or any(h in folder.parents for h in hide):
            cmd += ["--perms", "0755", "--dir", str(folder)]
    cmd += ["--bind", str(scratch), str(scratch), "--unshare-net", "--unshare-pid",
            "--unshare-ipc", "--unshare-uts", "--die-with-parent", "--new-session",
            "--chdir", str(scratch), "--"]
    if os.getuid() == 0:
        uid = str(slot_uid(slot))
        cmd += ["setpriv", f"--reuid={uid}", f"--regid={uid}", "--clear-groups",
                "--inh-caps=-all", "--bounding-set=-all", "--"]
        return cmd + _prlimit(limits, limits.processes) + argv
    return cmd + _prlimit(limits, _own_tasks() + limits.processes) + argv


SYSTEM = ("usr", "bin", "sbin", "lib", "lib32", "lib64", "libx32", "etc")
"""The top-level folders of the system the sandbox sees (read-only); everything else
(``/home``, ``/root``, ``/srv``, ``/work``, ``/mnt``...) is absent but for :func:`needed`."""


def _root() -> list[str]:
    """bwrap arguments for a read-only root made of the system folders and the kit."""
    cmd: list[str] = []
    bound: list[Path] = []
    for name in SYSTEM:
        top = Path("/") / name
        if top.is_symlink():
            cmd += ["--symlink", os.readlink(top), str(top)]
        elif top.is_dir():
            cmd += ["--ro-bind", str(top), str(top)]
            bound.append(top)
    made: set[Path] = set()
    for keep in needed():
        if any(b == keep or b in keep.parents for b in bound):
            continue
        for folder in reversed(keep.parents):  # bwrap would make them 0700
            if folder != Path("/") and folder not in made:
                made.add(folder)
                cmd += ["--perms", "0755", "--dir", str(folder)]
        cmd += ["--ro-bind", str(keep), str(keep)]
        bound.append(keep)
    return cmd


def needed() -> list[Path]:
    """What the sandbox must read: the kit, its virtual environment, the interpreter."""
    kit = Path(__file__).resolve().parents[3]
    found = [kit, Path(sys.prefix).resolve(), Path(sys.base_prefix).resolve(),
             Path(os.path.realpath(sys.executable)).parents[1]]
    return sorted(set(found))


def give_to_slot(scratch: Path, slot: int) -> None:
    """As root, hand the scratch folder to the slot's unprivileged uid."""
    if os.getuid() != 0:
        return
    uid = slot_uid(slot)
    for path in [scratch, *scratch.rglob("*")]:
        os.chown(path, uid, uid)


def environment(scratch: Path) -> dict[str, str]:
    """A minimal environment: none of the instructor's variables reach the student."""
    home = scratch / "home"
    return {"PATH": os.pathsep.join([str(Path(sys.executable).parent), "/usr/bin", "/bin"]),
            "HOME": str(home), "LANG": "C.UTF-8", "MPLBACKEND": "Agg", "TMPDIR": "/tmp",
            "JUPYTER_RUNTIME_DIR": str(home / "runtime"), "IPYTHONDIR": str(home / "ipython"),
            "MPLCONFIGDIR": str(home / "mpl"), "JUPYTER_PLATFORM_DIRS": "1",
            "PYTHONDONTWRITEBYTECODE": "1", "PYTHONNOUSERSITE": "1",
            "OPENBLAS_NUM_THREADS": "1", "OMP_NUM_THREADS": "1", "MKL_NUM_THREADS": "1",
            "PYDEVD_DISABLE_FILE_VALIDATION": "1"}


@dataclass
class Run:
    returncode: int | None
    timed_out: bool
    output: bytes


def run(argv: list[str], scratch: Path, limits: Limits, *,
        capture: Path | None = None, slot: int = 0, hide: tuple[Path, ...] = (),
        unsafe: bool = False) -> Run:
    """Run ``argv`` sandboxed in ``scratch``; the student's stdout goes to ``capture``
    (a file outside the sandbox, read back up to the output limit) or nowhere, its
    stderr nowhere. Always kills the whole process group at the end."""
    (scratch / "home").mkdir(exist_ok=True)
    give_to_slot(scratch, slot)
    out = open(capture, "wb") if capture else subprocess.DEVNULL  # noqa: SIM115
    try:
        with _lock:
            if _stopping.is_set():
                raise Stopped
            proc = subprocess.Popen(command(argv, scratch, limits, slot=slot, hide=hide,
                                            unsafe=unsafe),
                                    stdin=subprocess.DEVNULL, stdout=out,
                                    stderr=None if os.environ.get(DEBUG) else
                                    subprocess.DEVNULL, cwd=scratch,
                                    env=environment(scratch), start_new_session=True)
            _live.add(proc)
        timed_out = False
        try:
            proc.wait(timeout=limits.wall_seconds)
        except subprocess.TimeoutExpired:
            timed_out = True
        finally:
            _kill(proc)
            proc.wait()
            with _lock:
                _live.discard(proc)
    finally:
        if capture:
            out.close()
    data = b""
    if capture:
        with open(capture, "rb") as f:
            data = f.read(limits.output_mb * 2 ** 20)
    return Run(None if timed_out else proc.returncode, timed_out, data)
