"""Running one viscogas case into a directory, for the tools that run a case many times
(md_ensemble.py over seeds, convergence.py over a key's values).

run_case() runs CASE with the given --set options into RUN_DIR, unless RUN_DIR already
holds a completed run of exactly that resolved case (then it is reused), resumes it if it
holds a checkpoint of an interrupted run (md and hydro), and starts anew otherwise. Ctrl-C
reaches the run (same process group), which checkpoints; run_case then exits this script
with a message saying that the same command continues.
"""
import json
import signal
import subprocess
import sys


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


def run_case(viscogas, case, sets, run_dir, quiet, tool, label):
    """Returns how: "already completed", "resumed" or "run". tool and label name the caller
    and this run in messages ("md_ensemble", "seed 3")."""
    overrides = []
    for kv in sets:
        overrides += ["--set", kv]
    cmd = [viscogas, "run", case, "--out", str(run_dir)] + overrides
    if quiet:
        cmd.append("--quiet")
    state, summary = status_of(run_dir)
    if state == "completed":
        # Only if it is this run of this case (viscogas checks that itself on --resume).
        wanted = subprocess.run([viscogas, "show", case] + overrides, check=True,
                                capture_output=True, text=True).stdout
        if summary["resolved_case"].strip() != wanted.strip():
            sys.exit(f"{tool}: {run_dir} holds a run of another case or other --set "
                     "options; give another OUT_DIR")
        return "already completed"
    if state == "interrupted":
        cmd += ["--resume", str(run_dir)]
    elif run_dir.exists():
        cmd.append("--force")  # neither complete nor resumable: start it anew
    # Python's own SIGINT handling would kill the run before its checkpoint is written: this
    # script only waits. A SIGTERM sent to this script is passed on to the run.
    proc = subprocess.Popen(cmd)
    old_int = signal.signal(signal.SIGINT, signal.SIG_IGN)
    old_term = signal.signal(signal.SIGTERM, lambda signum, frame: proc.send_signal(signum))
    try:
        code = proc.wait()
    finally:
        signal.signal(signal.SIGINT, old_int)
        signal.signal(signal.SIGTERM, old_term)
    if code == 130:
        sys.exit(f"{tool}: {label} interrupted (checkpoint in {run_dir}); "
                 "the same command continues it")
    if code != 0:
        sys.exit(f"{tool}: {label}: `{' '.join(cmd)}` exited with {code}")
    return "resumed" if state == "interrupted" else "run"
