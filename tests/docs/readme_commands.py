#!/usr/bin/env python3
"""The README's commands, run as a reader runs them after `./vs run`.

    readme_commands.py ROOT BUILD SCRATCH

ROOT is the checkout, BUILD its build folder, SCRATCH a folder this test may empty. The list
beside this file (readme_commands.list) names every command of README.md's sh blocks and the
commands its text gives, with the step each needs and what it must do. The test fails when a
sh-block line is missing from the list or a listed command is no longer in the README, and runs
every entry that is not `manual` in order, in SCRATCH (specs/, examples/, cli/ and .venv/ linked
from ROOT; spec.yaml the README's example spec), inside the project environment
(`source .venv/bin/activate`). Exit 0 when every entry did what its line says, else 1.
"""
import os
import re
import shutil
import signal
import subprocess
import sys
import time

HERE = os.path.dirname(os.path.abspath(__file__))
TIMEOUT_S = 600


def sh_block_commands(readme):
    """Each line of the README's ```sh blocks, without its trailing comment."""
    commands, inside = [], False
    for line in readme.splitlines():
        if line.startswith("```"):
            inside = line.strip() == "```sh"
            continue
        if inside:
            command = re.sub(r"\s+#.*$", "", line).strip()
            if command and not command.startswith("#"):
                commands.append(command)
    return commands


def example_spec(readme):
    """The README's example spec: its first yaml block."""
    match = re.search(r"```yaml\n(.*?)```", readme, re.S)
    if not match:
        raise SystemExit("readme_commands: README.md has no ```yaml block (the example spec)")
    return match.group(1)


def read_list(path):
    entries = []
    with open(path) as f:
        for number, line in enumerate(f, 1):
            line = line.rstrip("\n")
            if not line.strip() or line.startswith("#"):
                continue
            fields = [x.strip() for x in line.split("|")]
            if len(fields) == 3:
                fields.append("")
            if len(fields) != 4 or fields[0] not in ("run", "setup", "manual"):
                raise SystemExit(f"{path}:{number}: expected 'needs | expect | command | as run'")
            needs, expect, command, as_run = fields
            entries.append({"line": number, "needs": needs, "expect": expect,
                            "command": command, "as_run": as_run or command})
    return entries


def run_entry(entry, root, build, scratch, env):
    """None when the entry did what its line says, else what went wrong."""
    command = entry["as_run"].replace("$S", scratch)
    expect = entry["expect"]
    cwd = root if command.startswith("./vs") else scratch
    activate = os.path.join(root, ".venv", "bin", "activate")
    script = f"source {shlex_quote(activate)} && {command}"
    proc = subprocess.Popen(["bash", "-c", script], cwd=cwd, env=env, stdout=subprocess.PIPE,
                            stderr=subprocess.STDOUT, start_new_session=True)
    if expect.startswith("running"):
        wait_s = float(expect.split()[1])
        try:
            out, _ = proc.communicate(timeout=wait_s)
            return f"ended (exit {proc.returncode}) within {wait_s} s:\n{out.decode(errors='replace')}"
        except subprocess.TimeoutExpired:
            os.killpg(proc.pid, signal.SIGINT)
            try:
                proc.communicate(timeout=5)
            except subprocess.TimeoutExpired:
                os.killpg(proc.pid, signal.SIGKILL)
                proc.communicate()
                return "still running 5 s after SIGINT"
            return None
    try:
        out, _ = proc.communicate(timeout=TIMEOUT_S)
    except subprocess.TimeoutExpired:
        os.killpg(proc.pid, signal.SIGKILL)
        proc.communicate()
        return f"still running after {TIMEOUT_S} s"
    if proc.returncode != int(expect):
        return f"exit {proc.returncode}, expected {expect}:\n{out.decode(errors='replace')[-3000:]}"
    if command == "./vs run":
        return quiet_second_run(script, cwd, env)
    return None


def quiet_second_run(script, cwd, env):
    """A second `./vs run` with nothing to build says nothing of the build."""
    out = subprocess.run(["bash", "-c", script], cwd=cwd, env=env, stdout=subprocess.PIPE,
                         stderr=subprocess.STDOUT, timeout=TIMEOUT_S).stdout.decode(errors="replace")
    noisy = [x for x in out.splitlines()
             if re.search(r"Built target|Building (CXX|C) object|Linking|Scanning dependencies", x)]
    return f"the second ./vs run printed build lines: {noisy[:3]}" if noisy else None


def check_setup(entry, build):
    """What a manual entry needs, checked without running it."""
    command = entry["command"]
    needed = []
    if command.startswith("cli/vs-lcm-spy"):
        needed = [os.path.join(build, "core", "telemetry", "vsbench_lcmtypes.jar"),
                  "/usr/share/java/lcm.jar", "/usr/share/java/jchart2d.jar"]
        if not shutil.which("java"):
            return "no java on PATH"
    elif "--submit" in command:
        if not shutil.which("sbatch"):
            return "no sbatch on PATH (./vs setup installs Slurm)"
    missing = [p for p in needed if not os.path.isfile(p)]
    return f"missing {missing}" if missing else None


def shlex_quote(s):
    return "'" + s.replace("'", "'\\''") + "'"


def main():
    if len(sys.argv) != 4:
        raise SystemExit(__doc__)
    root, build, scratch = (os.path.abspath(x) for x in sys.argv[1:])
    with open(os.path.join(root, "README.md")) as f:
        readme = f.read()
    entries = read_list(os.path.join(HERE, "readme_commands.list"))
    failures = []
    listed = {e["command"] for e in entries}
    for command in sh_block_commands(readme):
        if command not in listed:
            failures.append(f"README.md's sh block has `{command}`, not in readme_commands.list")
    prose = re.sub(r"\s+", " ", readme)  # a command in the text may wrap across lines
    for e in entries:
        if e["command"] not in prose:
            failures.append(f"readme_commands.list:{e['line']}: `{e['command']}` is not in README.md")
    if failures:
        print("\n".join("FAIL: " + x for x in failures))
        return 1
    shutil.rmtree(scratch, ignore_errors=True)
    os.makedirs(scratch)
    for name in ("specs", "examples", "cli", ".venv"):
        os.symlink(os.path.join(root, name), os.path.join(scratch, name))
    with open(os.path.join(scratch, "spec.yaml"), "w") as f:
        f.write(example_spec(readme))
    env = dict(os.environ, VS_BUILD_DIR=build)
    for e in entries:
        t0 = time.monotonic()
        problem = check_setup(e, build) if e["needs"] == "manual" else run_entry(e, root, build, scratch, env)
        took = time.monotonic() - t0
        if problem:
            failures.append(f"`{e['command']}` (readme_commands.list:{e['line']}): {problem}")
            print(f"FAIL: {e['command']} ({took:.1f} s): {problem}", flush=True)
        else:
            print(f"ok: {e['command']} ({e['needs']}, {took:.1f} s)", flush=True)
    print(f"readme_commands: {len(entries) - len(failures)} of {len(entries)} as the README says")
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())
