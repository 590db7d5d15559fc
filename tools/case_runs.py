"""Running one viscogas case into directories, for the tools that run a case many times
(md_ensemble.py over seeds, convergence.py over a key's values).

run_cases() runs CASE once per (--set options, RUN_DIR, label), at most `jobs` runs at a
time. A RUN_DIR that already holds a completed run of exactly that resolved case is reused;
one that holds a checkpoint of an interrupted run (md and hydro) is resumed; any other is
started anew. Ctrl-C reaches every running run (same process group), and each writes its
checkpoint; a SIGTERM sent to this script is passed on to them, with the same effect. Then
no further run is started, and the script exits with a message saying that the same command
continues. If a run fails, the others still running are stopped the same way (they keep
their checkpoints), and the script exits with the failed run's command and exit status.

With jobs > 1 each line a run writes to stderr (progress, notes) is prefixed with its label.
"""
import argparse
import json
import signal
import subprocess
import sys
import threading


def status_of(run_dir):
    """('completed', its summary), ('interrupted', None) if there is a checkpoint to resume
    from, or (None, None) if nothing there is usable."""
    path = run_dir / "summary.json"
    summary = json.loads(path.read_text()) if path.exists() else {}
    if summary.get("status") == "completed":
        return "completed", summary
    if (run_dir / "checkpoint.bin").exists():
        return "interrupted", None
    return None, None


def set_options(sets):
    """viscogas's arguments for the KEY=VALUE overrides `sets`: --set KEY=VALUE ..."""
    return [arg for kv in sets for arg in ("--set", kv)]


def add_jobs_option(parser, what):
    """The --jobs J option of the scripts that call run_cases (`what`: "seeds", "values")."""
    def at_least_one(text):
        jobs = int(text)
        if jobs < 1:
            raise argparse.ArgumentTypeError("must be at least 1")
        return jobs
    parser.add_argument("--jobs", type=at_least_one, default=1, metavar="J",
                        help=f"run up to J {what} at once, one core each (default 1)")


def plan(viscogas, case, sets, run_dir, quiet, tool):
    """(command, how) that brings run_dir to a completed run of CASE with the --set options
    `sets`: how is "run" or "resumed"; (None, "already completed") if it holds one."""
    overrides = set_options(sets)
    quiet = ["--quiet"] if quiet else []
    state, summary = status_of(run_dir)
    if state == "completed":
        # Only if it is this run of this case (viscogas checks that itself on --resume).
        wanted = subprocess.run([viscogas, "show", case] + overrides, check=True,
                                capture_output=True, text=True).stdout
        if summary["resolved_case"].strip() != wanted.strip():
            sys.exit(f"{tool}: {run_dir} holds a run of another case or other --set "
                     "options; give another OUT_DIR")
        return None, "already completed"
    if state == "interrupted":  # (--resume names the directory; it excludes --out)
        return [viscogas, "run", case, "--resume", str(run_dir)] + overrides + quiet, "resumed"
    cmd = [viscogas, "run", case, "--out", str(run_dir)] + overrides + quiet
    if run_dir.exists():
        cmd.append("--force")  # neither complete nor resumable: start it anew
    return cmd, "run"


def _prefix_lines(stream, label, lock):
    """Copies a run's stderr to ours, each line prefixed with its label."""
    for line in stream:
        if not line.strip():  # (the blank line viscogas writes to break off a terminal's ^C)
            continue
        with lock:
            sys.stderr.write(f"[{label}] {line}")
            sys.stderr.flush()
    stream.close()


def run_cases(viscogas, case, runs, quiet, tool, jobs=1, on_done=None):
    """runs: a list of (sets, run_dir, label). Runs them in that order, at most `jobs` at
    once. on_done(index, how), if given, is called as each one completes (in the order they
    complete), with how it was brought to completion: "already completed", "resumed" or
    "run". tool names the caller in messages."""
    if jobs < 1:
        sys.exit(f"{tool}: --jobs must be at least 1")
    # Every run's command first, so that a directory of another case stops the script
    # before anything runs.
    plans = [plan(viscogas, case, sets, run_dir, quiet, tool) for sets, run_dir, _ in runs]
    hows = [how for _, how in plans]
    waiting = list(range(len(runs)))
    running = {}  # index -> (process, command, stderr copier or None)
    asked = set()  # the processes asked to stop: a second request would quit them at once
    lock = threading.Lock()
    interrupted, failed = [], []  # labels; messages
    user_stop = False

    # viscogas stops at its next resumable point at the first SIGINT or SIGTERM, and quits at
    # once, without writing, at a second one (docs/outputs.md): each run is asked once.
    def ask_to_stop(signum):
        for proc, _, _ in running.values():
            if proc.pid not in asked and proc.poll() is None:
                proc.send_signal(signum)
                asked.add(proc.pid)

    def on_sigint(signum, frame):  # Ctrl-C: the runs, in our process group, have it too
        nonlocal user_stop
        user_stop = True
        asked.update(proc.pid for proc, _, _ in running.values())

    def on_sigterm(signum, frame):  # passed on, as the user sent it (a second one too)
        nonlocal user_stop
        user_stop = True
        for proc, _, _ in running.values():
            if proc.poll() is None:
                proc.send_signal(signum)
                asked.add(proc.pid)

    # (Python's default SIGINT handling would raise KeyboardInterrupt and leave the runs.)
    old_int = signal.signal(signal.SIGINT, on_sigint)
    old_term = signal.signal(signal.SIGTERM, on_sigterm)
    try:
        while True:
            while waiting and len(running) < jobs and not (user_stop or interrupted or failed):
                k = waiting.pop(0)
                cmd, label = plans[k][0], runs[k][2]
                if cmd is None:
                    if on_done:
                        on_done(k, hows[k])
                elif jobs == 1:
                    running[k] = (subprocess.Popen(cmd), cmd, None)
                else:
                    proc = subprocess.Popen(cmd, stderr=subprocess.PIPE, text=True, bufsize=1)
                    copier = threading.Thread(target=_prefix_lines,
                                              args=(proc.stderr, label, lock), daemon=True)
                    copier.start()
                    running[k] = (proc, cmd, copier)
            if not running:
                break
            done = next((k for k, (proc, _, _) in running.items() if proc.poll() is not None),
                        None)
            if done is None:
                try:  # (a short wait on one: os.wait would also reap `viscogas show`)
                    next(iter(running.values()))[0].wait(timeout=0.2)
                except subprocess.TimeoutExpired:
                    pass
                continue
            proc, cmd, copier = running.pop(done)
            if copier:
                copier.join()
            _, run_dir, label = runs[done]
            if proc.returncode == 0:
                if on_done:
                    on_done(done, hows[done])
                continue
            if proc.returncode == 130:
                interrupted.append(f"{label} (checkpoint in {run_dir})")
            else:
                failed.append(f"{label}: `{' '.join(cmd)}` exited with {proc.returncode}")
            ask_to_stop(signal.SIGINT)  # the others keep their checkpoints
    finally:
        if running:  # left by an exception (of on_done, say): stopped, with their checkpoints
            ask_to_stop(signal.SIGINT)
            for proc, _, _ in running.values():
                proc.wait()
        signal.signal(signal.SIGINT, old_int)
        signal.signal(signal.SIGTERM, old_term)
    unstarted = [runs[k][2] for k in waiting if plans[k][0] is not None]
    if failed or interrupted or unstarted:
        lines = [f"{tool}: {m}" for m in failed]
        if interrupted:
            lines.append(f"{tool}: interrupted: {', '.join(interrupted)}")
        if unstarted:
            lines.append(f"{tool}: not started: {', '.join(unstarted)}")
        if not failed:
            lines.append(f"{tool}: the same command continues")
        sys.exit("\n".join(lines))

